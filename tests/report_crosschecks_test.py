"""The report's cross-checks of the nonlinear critical speed, computed as the report computes them (long).

For coach17 on conical wheels and on S1002/60E1 (Shen-Hedrick-Elkins creep) the report takes the path
following's speed (:mod:`railhunt.reproduction.bifurcation`) as the nonlinear critical speed and runs a
stepped continuation and a 0.05 m/s^2 ramp as its cross-checks (:mod:`railhunt.reproduction.hunting`).
Independent methods must agree (issue 23's "done when"): the stepped continuation within its bisection's
resolution of the path following, the ramp read at the definition's loss amplitude (the fold's
amplitude where the critical speed is a fold, the walk's floor where it is the lowest speed of a
quasi-periodic hunting) at or below it by at most 3 %. The guide's
table of the report's cross-checks carries these runs' numbers.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import railhunt
from railhunt.reproduction import bifurcation, hunting
from railhunt.reproduction.hunting_tables import disagreements

GUIDE = Path(__file__).resolve().parents[1] / "docs" / "guide" / "nonlinear.md"
README = GUIDE.parents[2] / "README.md"
#: The report's settings as imported (each parameter narrows them to its contact).
DIAGRAMS, CONTACTS = dict(bifurcation.BIFURCATION), dict(hunting.CONTACTS)


@pytest.fixture(scope="module", params=["conical", "S1002/60E1"])
def checked(request, monkeypatch_module):
    """One contact's path following (the report's call) and its cross-checks (the report's calls)."""
    from railhunt.contact.geometry import contact_table
    from railhunt.reproduction.extensions import CONTACT

    contact = request.param
    m = railhunt.load_model("coach17")
    p = m.parameters()
    table = contact_table(**CONTACT, radius=float(p["r0"]))  # the report's table (gather_extras)
    monkeypatch_module.setattr(bifurcation, "BIFURCATION", {contact: DIAGRAMS[contact]})
    path = bifurcation.gather_bifurcation(m, p, table, "full")
    monkeypatch_module.setattr(hunting, "CONTACTS", {contact: CONTACTS[contact]})
    (h,) = hunting.gather_hunting(m, p, table, "full", path=path)
    return h


@pytest.fixture(scope="module")
def monkeypatch_module():
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()


@pytest.mark.long
def test_the_continuation_agrees_with_the_path_following_within_its_resolution(checked):
    h = checked
    assert h.basis == "path" and h.nonlinear_critical_speed == h.path.nonlinear_critical_speed
    c = h.continuation.settings
    resolution = c["step"] / 2 ** c["refine"]
    assert abs(h.continuation.nonlinear_critical_speed - h.path.nonlinear_critical_speed) <= resolution + 1e-9


@pytest.mark.long
def test_the_slow_ramp_read_at_the_definitions_loss_lies_at_or_below_within_3_percent(checked):
    at = checked.against_path()["ramp_at_definition"]
    assert at is not None, "the ramp's envelope never falls below the definition's loss amplitude"
    path = checked.path
    at_fold = any(abs(f - path.nonlinear_critical_speed) < 1e-3 for f in path.folds)
    assert at["criterion"] == ("fold amplitude" if at_fold else "walk floor")
    assert at_fold or path.critical_kind == "quasi-periodic"  # a speed that is no fold is the walk's lowest
    assert -3.0 <= at["percent"] <= 0.0, at["text"]
    # what the report says: no disagreement but the ramp's own reading (half its settled amplitude)
    assert all("the ramp's own reading" in line for line in disagreements([checked]))


@pytest.mark.long
def test_the_assessment_runs_at_factors_of_the_path_followings_speed(checked):
    v = checked.path.nonlinear_critical_speed
    assert [round(a.speed / v, 9) for _, a in checked.assessments] == [0.9, 1.1]
    assert all(a.stable for _, a in checked.assessments)  # the guide: both criteria pass at both speeds


@pytest.mark.long
def test_the_guide_prints_the_reports_cross_checks(checked):
    """The row of the guide's table of the report's cross-checks is this run's (3 decimals, 2 in %), and the
    README quotes its differences."""
    h, checks = checked, checked.against_path()
    row = next(line for line in GUIDE.read_text(encoding="utf-8").splitlines() if line.startswith(f"| {h.contact} |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    numbers = [re.findall(r"[-+−]?\d+\.\d+", c) for c in cells[1:]]

    def pct(c):
        return f"{c['percent']:+.2f}".replace("-", "−")

    expected = [
        [f"{h.hopf_speed:.3f}"],
        [f"{h.path.nonlinear_critical_speed:.3f}", f"{h.path.critical_amplitude * 1e3:.2f}"],
        [f"{h.continuation.nonlinear_critical_speed:.3f}", pct(checks["continuation"])],
        [f"{h.ramp.nonlinear_critical_speed:.3f}", pct(checks["ramp"])],
        [f"{checks['ramp_at_definition']['speed']:.3f}", pct(checks["ramp_at_definition"])],
    ]
    assert numbers == expected, (row, expected)
    readme = README.read_text(encoding="utf-8")  # the README quotes the differences
    for c in (checks["continuation"], checks["ramp"], checks["ramp_at_definition"]):
        assert f"{abs(c['percent']):.2f} %" in readme
