"""House rules every public function keeps: numpydoc sections, unknown keywords refused, no private imports."""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
from pathlib import Path

import pytest

import railhunt

SRC = Path(railhunt.__file__).resolve().parent

#: Public functions still without a Parameters/Returns section, in modules other engineers own
#: (commands, contact, model loading, studies ...). Each is an expected failure until its owner adds
#: the sections; remove a name here once it has them (an xpass says so). After merging a branch,
#: `python tests/discipline_test.py > tests/data/docstrings_pending.txt` lists what is missing.
PENDING = set((Path(__file__).parent / "data" / "docstrings_pending.txt").read_text(encoding="utf-8").split())


def _public_functions():
    for info in pkgutil.walk_packages(railhunt.__path__, "railhunt."):
        if info.name.startswith("railhunt.generated"):
            continue
        module = importlib.import_module(info.name)
        for attr in getattr(module, "__all__", []):
            obj = getattr(module, attr, None)
            if inspect.isfunction(obj) and obj.__module__ == info.name:
                yield f"{info.name}.{attr}", obj


def _missing_sections(fn) -> list[str]:
    doc = inspect.getdoc(fn) or ""
    sig = inspect.signature(fn)
    missing = []
    if [p for p in sig.parameters.values() if p.name not in ("self", "cls")] and "Parameters\n----------" not in doc:
        missing.append("Parameters")
    returns = sig.return_annotation not in (None, "None", inspect.Signature.empty)
    if returns and "Returns\n-------" not in doc:
        missing.append("Returns")
    return missing


@pytest.mark.parametrize(
    "qualname, fn",
    [
        pytest.param(q, f, marks=pytest.mark.xfail(reason="owner to add numpydoc sections", strict=False))
        if q in PENDING
        else (q, f)
        for q, f in _public_functions()
    ],
    ids=lambda x: x if isinstance(x, str) else "",
)
def test_public_functions_have_numpydoc_sections(qualname, fn):
    assert not _missing_sections(fn), f"{qualname}: no {' / '.join(_missing_sections(fn))} section"


def test_public_classes_have_a_docstring_of_their_own():
    """A dataclass without one shows only its generated signature (``Sensitivity(parameter, ...)``)."""
    for info in pkgutil.walk_packages(railhunt.__path__, "railhunt."):
        if info.name.startswith("railhunt.generated"):
            continue
        module = importlib.import_module(info.name)
        for attr in getattr(module, "__all__", []):
            cls = getattr(module, attr, None)
            if inspect.isclass(cls) and cls.__module__ == info.name:
                doc = (cls.__doc__ or "").strip()
                assert doc and not doc.startswith(f"{cls.__name__}("), f"{info.name}.{attr} has no docstring"


def test_the_docstring_rule_can_fail():
    def undocumented(x: float) -> float:
        """Nothing about x."""
        return x

    assert _missing_sections(undocumented) == ["Parameters", "Returns"]


#: The only public functions that take **kwargs: each forwards them to a function with an explicit
#: signature, so a misspelt keyword is still a TypeError (checked below).
FORWARDERS = {
    "railhunt.studies.study.study",
    "railhunt.studies.study.evaluate",
    "railhunt.reproduction.claims.paper_studies",
    "railhunt.contact.linear.model_overrides",  # -> contact_parameters(E=..., nu=...), explicit
    "railhunt.response.spectra.simulated_rms",  # -> simulated_outputs(duration=..., ...), explicit
    "railhunt.studies.batch.critical_rows",
    # the nonlinear front ends forward the creep law's or the integrator's options to explicit signatures
    "railhunt.io.nonlinear.plot_creep_laws",
    "railhunt.nonlinear.deceleration.ramp",
    "railhunt.nonlinear.stepping.continuation",
    "railhunt.nonlinear.limitcycle.limit_cycle",
    "railhunt.nonlinear.simulate.simulate",
    "railhunt.nonlinear.creep.creep_forces",  # -> critical_speed(vmin=..., vmax=..., step=..., tol=...), explicit
}


def test_no_public_function_swallows_keywords():
    takes_kwargs = {
        q
        for q, f in _public_functions()
        if any(p.kind is p.VAR_KEYWORD for p in inspect.signature(f).parameters.values())
    }
    assert takes_kwargs <= FORWARDERS


def test_misspelt_keywords_are_type_errors(coach17):
    from railhunt.reproduction.claims import paper_studies
    from railhunt.response.timeresp import simulate
    from railhunt.response.track import SineTrack
    from railhunt.studies.study import study, study_map

    p = coach17.parameters()
    with pytest.raises(TypeError):
        study(coach17, p, "kox", [256e3], serial=True, sreial=True)
    with pytest.raises(TypeError):
        study_map(coach17, p, "kox", [256e3], "koy", [885e3], setp=1.0)
    with pytest.raises(TypeError):
        paper_studies(coach17, p, serial=True, vmx=100.0)
    with pytest.raises(TypeError):
        simulate(coach17, p, 20.0, SineTrack(), 1.0, 1e-3, scipy_methd="RK45")


#: Modules that still import a private helper from another module, and from where (owners to fix).
KNOWN_PRIVATE_IMPORTS: dict[str, str] = {}


@pytest.mark.parametrize("path", sorted(SRC.rglob("*.py")), ids=lambda p: str(p.relative_to(SRC)))
def test_no_private_name_is_imported_from_another_module(path):
    rel = path.relative_to(SRC).as_posix()
    if rel in KNOWN_PRIVATE_IMPORTS:
        pytest.xfail(KNOWN_PRIVATE_IMPORTS[rel])
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("railhunt"):
            private = [a.name for a in node.names if a.name.startswith("_") and a.name != "__version__"]
            assert not private, f"{path.name}:{node.lineno} imports {private} from {node.module}"


if __name__ == "__main__":  # python tests/discipline_test.py > tests/data/docstrings_pending.txt
    for qualname, fn in _public_functions():
        if _missing_sections(fn):
            print(qualname)
