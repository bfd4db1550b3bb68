"""Emission of derived equations as plain NumPy modules (jinja2 template, then ``ruff format``)."""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derivation import curving, suspension, wheelrail
from derivation.errors import ModelError
from derivation.lagrange import EquationsOfMotion
from derivation.latex import equation_lines, latex_names
from derivation.numpyprint import MappingPrinter, RhsPrinter, SubtractingPrinter, common_subexpressions
from derivation.printing import (
    equation_form,
    equations_text,
    format_python,
    jinja_env,
    matrix_table,
    plain_note,
    speed_terms,
    versions_text,
)
from derivation.spec import Model
from derivation.validate import check_labels, preset_values

__all__ = [
    "EXPORTS",
    "render_module",
    "render_package_init",
    "strokes",
    "metadata",
    "suspension_code",
]

#: The public names of every generated module.
EXPORTS = (
    "NAME",
    "TITLE",
    "SOURCE_FILE",
    "SOURCE_SHA256",
    "COORDINATES",
    "COORDINATES_LATEX",
    "COORDINATE_UNITS",
    "COORDINATE_BODIES",
    "COORDINATE_MOTIONS",
    "FIRST_ORDER",
    "STATES",
    "INPUTS",
    "BODIES",
    "WHEELSETS",
    "POINTS",
    "STROKES",
    "EQUATIONS_TEXT",
    "EQUATIONS_LATEX",
    "NOTES",
    "PARAMETERS",
    "DEFAULTS",
    "PRESETS",
    "PRESET_VALUES",
    "CONSTANTS",
    "MATRIX_TABLE",
    "SPEED_TERMS",
    "Matrices",
    "derived_defaults",
    "input_positions",
    "matrices",
    "point_matrix",
    "stroke_matrix",
    "SUSPENSION_LAWS",
    "suspension_forces",
    "CONTACT_ROLES",
    "WHEELRAIL_DEPENDS",
    "contact_parameters",
    "wheelrail_creepages",
    "wheelrail_normal_forces",
    "wheelrail_normal_force",
    "wheelrail_forces",
    "CURVING_ROWS",
    "curving_matrix",
    "curving_wheel_load",
)


@dataclass(frozen=True)
class _Entry:
    matrix: str
    row: int
    col: int
    rhs: str
    where: str = ""  # "(row name, column name)", the trailing comment of the entry


def _unpack(names: list[str], width: int = 96) -> list[str]:
    """Lines unpacking ``values`` into the local ``names``, a few names a line (``a, b = values[0:2]``)."""
    chunks: list[list[str]] = [[]]
    for name in names:
        if chunks[-1] and len(", ".join([*chunks[-1], name])) > width:
            chunks.append([])
        chunks[-1].append(name)
    if len(chunks) == 1:
        return [f"{names[0]}, = values" if len(names) == 1 else f"{', '.join(names)} = values"]
    out, start = [], 0
    for chunk in chunks:
        target = f"{chunk[0]}," if len(chunk) == 1 else ", ".join(chunk)
        out.append(f"{target} = values[{start}:{start + len(chunk)}]")
        start += len(chunk)
    return out


def _names(eom: EquationsOfMotion, short: str) -> tuple[list[str], list[str]]:
    """Names of the rows and the columns of matrix ``short`` of MATRIX_TABLE."""
    q = [c.name for c in eom.coordinates]
    return (q, [i[0] for i in eom.model.inputs]) if short == "B" else (q, q)


def _numpy_body(eom: EquationsOfMotion) -> tuple[list[tuple[str, str]], list[_Entry]]:
    """Common subexpressions and matrix entries, printed, in a reproducible order."""
    entries: list[tuple[str, int, int, sp.Expr]] = []
    for short, mat, _ in matrix_table(eom):
        for i in range(mat.rows):
            for j in range(mat.cols):
                if mat[i, j] != 0:
                    entries.append((short, i, j, mat[i, j]))
    replacements, reduced = common_subexpressions([e[3] for e in entries], "cse")
    printer = RhsPrinter()
    subs = [(str(s), printer.doprint(r)) for s, r in replacements]
    out = []
    for (m, i, j, _), r in zip(entries, reduced):
        rows, cols = _names(eom, m)
        out.append(_Entry(m, i, j, printer.doprint(r), f"({rows[i]}, {cols[j]})"))
    return subs, out


def strokes(model: Model) -> list[tuple[str, sp.Expr]]:
    """The distinct suspension strokes (label, expression in q), springs first, in declaration order."""
    labelled = check_labels(model)
    seen: dict[str, sp.Expr] = {}
    for el in sorted(model.elements, key=lambda e: e.kind != "spring"):
        if el.label in seen:
            continue
        seen[el.label or f"stroke {len(seen) + 1}"] = labelled.get(el.label, el.stroke)
    order = {el.label: k for k, el in reversed(list(enumerate(model.elements)))}
    return sorted(seen.items(), key=lambda kv: order.get(kv[0], 0))


def _linear_rows(
    eom: EquationsOfMotion, exprs: list[sp.Expr], matrix: str, rows: list[str]
) -> tuple[list[_Entry], list[str]]:
    """Printed non-zero coefficients of expressions linear in q (rows, named ``rows``) by coordinate
    (columns), and the parameters they use, sorted."""
    printer = RhsPrinter()
    entries, used = [], set()
    for r, expr in enumerate(exprs):
        expanded = sp.expand(expr)
        for c, q in enumerate(eom.coordinates):
            coef = expanded.coeff(q)
            if coef != 0:
                entries.append(_Entry(matrix, r, c, printer.doprint(coef), f"({rows[r]}; {q.name})"))
                used |= {s.name for s in coef.free_symbols}
    return entries, sorted(used)


def _stroke_entries(eom: EquationsOfMotion) -> tuple[list[str], list[_Entry], list[str]]:
    """Names, printed non-zero entries and the parameters used of the stroke matrix S."""
    pairs = strokes(eom.model)
    entries, used = _linear_rows(eom, [expr for _, expr in pairs], "S", [label for label, _ in pairs])
    return [label for label, _ in pairs], entries, used


def metadata(model: Model) -> dict:
    """BODIES, WHEELSETS and POINTS of the generated module, as plain Python data."""
    return {
        "bodies": model.bodies(),
        "wheelsets": [w.as_dict() for w in model.wheelsets],
        "points": [{"name": p.name, "body": p.body} for p in model.points],
    }


def _parameter_rows(model: Model, printer=None) -> list[dict]:
    printer = printer or RhsPrinter()
    rows = []
    for p in sorted(model.parameters.values(), key=lambda p: p.name):
        rows.append(
            {
                "name": p.name,
                "unit": p.unit,
                "meaning": p.meaning,
                "source": p.source,
                "latex": p.latex or p.name,
                "constraint": p.constraint,
                "default": repr(float(p.default)) if p.default is not None else "None",
                "derived": printer.doprint(p.derived) if p.derived is not None else None,
            }
        )
    return rows


def _printed(exprs: list[sp.Expr]) -> tuple[list[tuple[str, str]], list[str]]:
    """Common subexpressions and the printed expressions, for the formulation's functions."""
    replacements, reduced = common_subexpressions(exprs, "w_t")
    printer = SubtractingPrinter()  # bit for bit RhsPrinter's values, fewer negations
    return [(str(a), printer.doprint(b)) for a, b in replacements], [printer.doprint(r) for r in reduced]


def wheelrail_code(model: Model) -> dict:
    """The printed wheel-rail formulation (:mod:`derivation.wheelrail`) and each wheelset's contact parameters."""
    F = wheelrail.formulation()
    mapping = MappingPrinter()
    roles = []
    for role in wheelrail.ROLES:
        values = []
        for w in model.wheelsets:
            expr = dict(w.coefficients).get(role)
            if expr is None:
                raise ModelError(f"model {model.name!r}: wheelset {w.name!r} has no contact parameter {role!r}")
            values.append(mapping.doprint(expr))
        roles.append((role, values))
    out = {"roles": roles}
    out["creepages"] = _printed([F.xi_x, F.xi_y, F.phi])
    out["normal"] = _printed(list(F.normal))
    out["normal_wheel"] = _printed([F.normal_wheel])
    out["forces"] = _printed([F.lateral, F.yaw])
    out["depends"] = [(w.lateral, w.yaw, f"{w.lateral}_dot", f"{w.yaw}_dot", w.input) for w in model.wheelsets]
    return out


def suspension_code(eom: EquationsOfMotion) -> dict:
    """The printed nonlinear suspension laws (:mod:`derivation.suspension`) of the generated ``suspension_forces``.

    Parameters
    ----------
    eom : EquationsOfMotion
        The derived model.

    Returns
    -------
    dict
        ``laws``: per law its kind, label, count, stroke and stroke rate (in ``q``, ``qd``), force lines and
        (index, coefficient, coordinate) of its gradient; ``constants``: the parameters used, sorted;
        ``tables``: (name, strokes, forces) of the force tables.
    """
    printer = RhsPrinter()
    q_sym = {q: sp.Symbol(f"q[..., {k}]") for k, q in enumerate(eom.coordinates)}
    qd_sym = {q: sp.Symbol(f"qd[..., {k}]") for k, q in enumerate(eom.coordinates)}
    laws, used, tables = [], set(), []
    f_law = sp.Symbol("f_law")
    for k, law in enumerate(eom.model.suspension_laws):
        expanded = sp.expand(law.stroke)
        gradient = [(i, expanded.coeff(q)) for i, q in enumerate(eom.coordinates) if expanded.coeff(q) != 0]
        used |= {s.name for _, c in gradient for s in c.free_symbols}
        used |= {s.name for _, expr in law.values for s in sp.sympify(expr).free_symbols}
        if law.kind == "force table":
            tables.append((f"TABLE_{k}", [repr(x) for x in law.table[0]], [repr(x) for x in law.table[1]]))
        laws.append(
            {
                "kind": law.kind,
                "label": law.label,
                "count": law.count,
                "variable": "rate" if law.kind in suspension.ON_RATE else "stroke",
                "value": printer.doprint(expanded.xreplace(qd_sym if law.kind in suspension.ON_RATE else q_sym)),
                "force": suspension.law_force_code(law, printer.doprint, k),
                "gradient": [(i, printer.doprint(law.count * c * f_law), eom.coordinates[i].name) for i, c in gradient],
            }
        )
    summary = [(law["kind"], law["label"], law["count"]) for law in laws]
    return {"laws": laws, "constants": sorted(used), "tables": tables, "summary": summary}


def render_module(eom: EquationsOfMotion, model_file: str, source_sha: str) -> str:
    """The text of ``generated/<model>.py``: NumPy functions for the matrices."""
    model = eom.model
    subs, entries = _numpy_body(eom)
    used = [s.name for s in eom.constants]
    derived = [r for r in _parameter_rows(model, MappingPrinter()) if r["derived"] is not None]
    stroke_names, stroke_entries, stroke_constants = _stroke_entries(eom)
    point_entries, point_constants = _linear_rows(
        eom, [p.expr for p in model.points], "P", [p.name for p in model.points]
    )
    positions = [RhsPrinter().doprint(x) for x in model.input_positions]
    position_constants = sorted({s.name for x in model.input_positions for s in x.free_symbols})
    n, m = len(eom.coordinates), len(model.inputs)
    names = latex_names(model)
    states = [c.name for c in eom.coordinate_specs if c.symbol not in eom.first_order]
    states = states + [f"{c}_dot" for c in states] + [q.name for q in eom.first_order]
    text = (
        jinja_env()
        .get_template("model.py.jinja")
        .render(
            model=model,
            preset_values=preset_values(model),
            exports=EXPORTS,
            equations_text=equations_text(eom),
            equations_latex=[(e["name"], tuple(e["lhs"]), e["rhs"]) for e in equation_lines(eom, names)],
            notes=[plain_note(note) for note in model.notes],
            stroke_names=stroke_names,
            stroke_entries=stroke_entries,
            stroke_constants=stroke_constants,
            point_entries=point_entries,
            point_constants=point_constants,
            meta=metadata(model),
            positions=positions,
            position_constants=position_constants,
            model_file=model_file,
            source_sha=source_sha,
            versions_text=versions_text(),
            coordinates=eom.coordinate_specs,
            inputs=model.inputs,
            parameters=_parameter_rows(model),
            derived=derived,
            constants=used,
            subs=subs,
            entries=entries,
            matrices=[(short, n, m if short == "B" else n, meaning) for short, _, meaning in matrix_table(eom)],
            speed_terms=speed_terms(eom),
            equation_form=equation_form(eom),
            first_order=[q.name for q in eom.first_order],
            wheelrail=wheelrail_code(model),
            unpack=_unpack,
            suspension=suspension_code(eom),
            curving=curving.curving_code(eom, _linear_rows, _printed),
            states=states,
            n=n,
            m=m,
        )
    )
    return format_python(text, f"{model.name}.py")


def render_package_init(names: list[str]) -> str:
    """``generated/__init__.py``: the list of generated models."""
    text = jinja_env().get_template("init.py.jinja").render(names=sorted(names), versions_text=versions_text())
    return format_python(text, "__init__.py")
