"""The curvature and cant terms of a model in a track-following frame, derived from its description.

In a curve of curvature kappa = 1/R (positive: curving to the left, towards +y) and cant angle theta
(the outer rail raised; sin theta = cant / 1.5 m, EN 13803:2017, 3.1), every body's coordinates are
measured from the track at its own longitudinal position x (the track-following frame of Garg &
Dukkipati, *Dynamics of Railway Vehicle Systems*, 1984, sec. 8.2; Iwnicki (ed.), *Handbook of Railway
Vehicle Dynamics*, 2006, ch. 9). To first order in kappa the frame at x is the frame at the vehicle
centre displaced by the track offsets::

    y_ref(x) = kappa x^2 / 2,   psi_ref(x) = kappa x,   phi_ref = 0 (constant cant)

so a suspension element between two bodies, written in the model in coordinates relative to one
straight frame, sees the stroke ``s(q) + kappa s(q_ref)`` and adds the generalized force
``-count k kappa s(q_ref) ds/dq`` (the curving force of the suspension, one vector per unit
curvature). An element on one body only (a spring to a frame that follows the track) has no such
term. The longitudinal position x of each body is derived, not declared: a rigid yaw of the whole
vehicle by an angle (every yaw coordinate 1, every lateral coordinate x of its body, no roll)
leaves the stroke of every element between two bodies at zero; the wheelsets' x are their inputs'
positions, and the linear equations give the other bodies' (0 for a body no element ties to them).

The frame's acceleration: each body is accelerated towards the centre by v^2 kappa and gravity has
the component g sin theta along +y in the canted track plane, so every mass point feels the
uncompensated lateral acceleration a = v^2 kappa cos theta - g sin theta outwards (EN 14363:2016,
3.1.32, the quantity written a_q). Its generalized force is ``-a M u`` with u the rigid lateral
translation (every lateral coordinate 1): exact for any mass elements the model declares.

The creepages see the frame's yaw rate v kappa: a wheelset's yaw rate relative to the rails is its
coordinate's rate plus v kappa, so the runtime passes ``psi' + v kappa`` to the generated
``wheelrail_creepages`` (which then gives the longitudinal creepage -sigma e kappa that a rolling
radius difference 2 e r0 kappa cancels, and the yaw-rate spin). The vertical wheel load of each wheel
is the formulation's Z_i = N_i cos delta_i + sigma_i F_y,i sin delta_i (:mod:`derivation.wheelrail`),
printed as ``curving_wheel_load``.

Railhunt departs from a full curving formulation in: constant cant along the vehicle (the twist
of a transition, and the roll references it gives, are left out); the gyroscopic couple of a
wheelset's spin and the frame's yaw rate is left out; second order terms in kappa are left out.
"""

from __future__ import annotations

import sympy as sp

from derivation import wheelrail
from derivation.errors import ModelError

__all__ = ["ROWS", "body_positions", "curving_rows", "curving_code"]

#: The rows of the generated ``curving_matrix``: per unit curvature (N/(1/m)), per unit lateral
#: acceleration (kg), and the track offsets per unit curvature (m^2 for lateral, m for yaw).
ROWS = ("suspension force per curvature", "lateral inertia", "track offset per curvature")


def _multibody_elements(model):
    """The springs and dampers whose stroke has coordinates of two or more bodies."""
    body = {c.symbol: c.body for c in model.coordinates}
    out = []
    for el in model.elements:
        if el.kind not in ("spring", "damper"):
            continue
        bodies = {body[s] for s in el.stroke.free_symbols if s in body}
        if len(bodies) >= 2:
            out.append(el)
    return out


def body_positions(model) -> dict[str, sp.Expr]:
    """The longitudinal position (m ahead of the vehicle centre) of every body, from a rigid yaw.

    Parameters
    ----------
    model : derivation.spec.Model
        The model description.

    Returns
    -------
    dict
        Body name -> expression of the parameters.
    """
    bodies = list(dict.fromkeys(c.body for c in model.coordinates))
    known = {}
    inputs = {name: x for (name, _, _), x in zip(model.inputs, model.input_positions)}
    for w in model.wheelsets:
        known[w.body] = sp.sympify(inputs[w.input])
    unknown = {b: sp.Symbol(f"_x_{k}", real=True) for k, b in enumerate(bodies) if b not in known}
    x = {**known, **unknown}
    rigid = {}
    for c in model.coordinates:
        rigid[c.symbol] = {"lateral": x[c.body], "yaw": sp.Integer(1)}.get(c.motion, sp.Integer(0))
    equations = [sp.expand(el.stroke.xreplace(rigid)) for el in _multibody_elements(model)]
    equations = [e for e in equations if e != 0]
    if unknown and equations:
        solutions = sp.linsolve(equations, list(unknown.values()))
        if not solutions:
            raise ModelError(
                f"model {model.name!r}: no longitudinal body positions make a rigid yaw of the vehicle leave "
                "its suspension strokes at zero (curving needs them)"
            )
        (solution,) = solutions
        values = dict(zip(unknown.values(), solution))
        # a body no element ties to (free parameter of the solution) is put at the centre
        free = {s: 0 for v in values.values() for s in v.free_symbols if s in set(unknown.values())}
        for b, s in unknown.items():
            x[b] = sp.cancel(values[s].xreplace(free))
    else:
        for b in unknown:
            x[b] = sp.Integer(0)
    return {b: x[b] for b in bodies}


def curving_rows(eom) -> list[sp.Expr]:
    """The three rows of :data:`ROWS` as expressions linear in the coordinates (coefficient = entry).

    Parameters
    ----------
    eom : derivation.lagrange.EquationsOfMotion
        The derived equations of the model.

    Returns
    -------
    list of sympy.Expr
        sum_j G[r, j] q_j for each row r.
    """
    model = eom.model
    x = body_positions(model)
    specs = {c.symbol: c for c in eom.coordinate_specs}
    offset = {}
    for q in eom.coordinates:
        c = specs[q]
        offset[q] = {"lateral": x[c.body] ** 2 / 2, "yaw": x[c.body]}.get(c.motion, sp.Integer(0))
    force = [sp.Integer(0)] * len(eom.coordinates)
    for el in _multibody_elements(model):
        if el.kind != "spring":
            continue
        s_ref = sp.expand(el.stroke.xreplace(offset))
        if s_ref == 0:
            continue
        for j, q in enumerate(eom.coordinates):
            force[j] -= el.count * el.coefficient * s_ref * sp.diff(el.stroke, q)
    u = sp.Matrix([1 if specs[q].motion == "lateral" else 0 for q in eom.coordinates])
    inertia = eom.mass_matrix * u
    q = eom.coordinates
    return [
        sp.Add(*[sp.factor(f) * qj for f, qj in zip(force, q)]),
        sp.Add(*[sp.factor(m) * qj for m, qj in zip(inertia, q)]),
        sp.Add(*[offset[qj] * qj for qj in q]),
    ]


def curving_code(eom, linear_rows, printed) -> dict:
    """What the template's curving block prints: the matrix entries and the wheel-load function.

    Parameters
    ----------
    eom : derivation.lagrange.EquationsOfMotion
        The derived equations.
    linear_rows : callable
        ``(eom, exprs, letter, row_names) -> (entries, constants)`` of :mod:`derivation.codegen`.
    printed : callable
        ``exprs -> (subexpressions, printed)`` of :mod:`derivation.codegen`.

    Returns
    -------
    dict
        ``rows``, ``entries``, ``constants``, ``wheel_load``.
    """
    entries, constants = linear_rows(eom, curving_rows(eom), "G", list(ROWS))
    return {
        "rows": ROWS,
        "entries": entries,
        "constants": constants,
        "wheel_load": printed([wheelrail.formulation().vertical]),
    }
