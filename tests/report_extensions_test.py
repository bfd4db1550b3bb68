"""The report's nonlinear hunting shows what its computation returns, and computes what ``nonlinear`` asks.

The computation (Hopf point, continuation, ramp, EN 14363 runs) is replaced by fakes that return
sentinel numbers no real run gives; the report's tables must show exactly those, the assessment
speeds must be the stated factors of the sentinel critical speeds, and ``"fast"`` must leave the
S1002/60E1 continuation out.
"""

from __future__ import annotations

import dataclasses
import json
import types

import numpy as np
import pytest

import railhunt
from railhunt.errors import RailhuntError
from railhunt.nonlinear.assessment import StabilityAssessment
from railhunt.nonlinear.bifurcation import CyclePoint, NonlinearCriticalSpeed
from railhunt.nonlinear.deceleration import against_definition
from railhunt.reproduction import hunting, hunting_tables
from railhunt.reproduction.claims import Claim, judge_nonlinear
from railhunt.reproduction.hunting_tables import hunting_sections

HOPF = {"conical": 24.1111, "S1002/60E1": 35.2222}
FOLD = {"conical": 23.4567, "S1002/60E1": 27.7771}
RAMP = {"conical": 19.8765, "S1002/60E1": 26.5432}
#: sum Y rms (N) of the fake runs: below the limit at 0.9 x, above it at 1.1 x.
SUM_Y = {0.9: 1234.0, 1.1: 30000.0}


@pytest.fixture(scope="module")
def coach():
    m = railhunt.load_model("coach17")
    return m, m.parameters()


@pytest.fixture
def fake(monkeypatch):
    """Fakes of every computation :mod:`railhunt.reproduction.hunting` calls; returns the calls made."""
    calls = {"continuation": [], "ramp": [], "simulate": []}

    def vehicle(model, params, *, contact, flange, creep, friction):
        name = "conical" if contact == "conical" else "S1002/60E1"
        assert (flange, creep, friction) == ({"conical": "spring"}.get(name, "geometry"), "she", 0.3)
        iy = np.array([model.coordinates.index(c) for c in ("y1", "y2", "y3", "y4")])
        return types.SimpleNamespace(name=name, wheelrail=types.SimpleNamespace(iy=iy))

    def continuation(veh, **settings):
        calls["continuation"].append((veh.name, settings))
        settled = veh.name == "conical"  # the S1002 fold point ran out of windows
        cycles = tuple(
            CyclePoint(v, a, 0.3, True, "limit cycle", (a, 0.0045, 1e-4, 1e-4), ok)
            for v, a, ok in ((FOLD[veh.name], 0.00123, settled), (30.0, 0.0031, True))
        )
        centred = (CyclePoint(20.0, 0.0, None, True, "centred"), CyclePoint(40.0, 0.0, None, False, "centred"))
        return NonlinearCriticalSpeed("continuation", HOPF[veh.name], FOLD[veh.name], cycles + centred, {}, settings)

    def ramp(veh, vstart, vend, rate, *, settle, disturbance, method):
        assert sorted(disturbance) == ["y1", "y2"]  # started on the hunting cycle of the leading bogie
        calls["ramp"].append((veh.name, vstart, vend, rate))
        data = {"speed": np.array([vstart, RAMP[veh.name], vend]), "amplitude": np.array([3e-3, 1e-3, 1e-4])}
        settings = {"vstart": vstart, "vend": vend, "rate": rate}
        return NonlinearCriticalSpeed("ramp", HOPF[veh.name], RAMP[veh.name], (), data, settings)

    def simulate(veh, speed, *, duration, dt, disturb, method):
        calls["simulate"].append((veh.name, speed, disturb))
        return types.SimpleNamespace(speed=speed, name=veh.name)

    def assess(response, model, params):
        factor = 0.9 if len(calls["simulate"]) % 2 else 1.1  # each contact runs 0.9 x, then 1.1 x
        return StabilityAssessment(response.speed, 3.21, (SUM_Y[factor], 1000.0), 22083.0, (0.5, 0.4), 5.77)

    monkeypatch.setattr(hunting, "vehicle", vehicle)
    monkeypatch.setattr(hunting, "hopf_speed", lambda veh, vmin, vmax: HOPF[veh.name])
    monkeypatch.setattr(hunting, "continuation", continuation)
    monkeypatch.setattr(hunting, "ramp", ramp)
    monkeypatch.setattr(hunting, "simulate", simulate)
    monkeypatch.setattr(hunting, "assess", assess)
    from railhunt.reproduction import bifurcation

    monkeypatch.setattr(bifurcation, "BIFURCATION", {})  # the path following's diagrams: report_bifurcation_test
    return calls


def _section(sections, word):
    return next(s for s in sections if word in s["title"])


def _rows(sections, word):
    return _section(sections, word)["rows"]


def test_the_tables_show_the_computed_numbers(coach, fake):
    m, p = coach
    results = hunting.gather_hunting(m, p, table=None, mode="full")
    assert [h.contact for h in results] == ["conical", "S1002/60E1"]
    assert [c[0] for c in fake["continuation"]] == ["conical", "S1002/60E1"]
    assert [c[1] for c in fake["continuation"]] == [hunting.CONTINUATION[c] for c in HOPF]
    sections = hunting_sections(results)
    summary = {r[0]: r for r in _rows(sections, "linear against the nonlinear")}
    for contact in HOPF:  # no path following (the fake report's BIFURCATION is empty): the continuation's fold
        row = summary[contact]
        assert row[1].startswith(f"{HOPF[contact]:.2f} m/s")
        assert row[2].startswith("not computed") and row[4] == "-" and row[6] == "-"
        assert row[3].startswith(f"{FOLD[contact]:.2f} m/s") and "its lowest cycle 1.23 mm" in row[3]
        assert row[5].startswith(f"{RAMP[contact]:.2f} m/s")
        assert row[7] == f"{FOLD[contact] / HOPF[contact]:.3f} (continuation)"
    assert summary["conical"][3].endswith("its lowest cycle 1.23 mm")
    assert summary["S1002/60E1"][3].endswith(
        "not settled within the windows (a slow decay or a small cycle); lowest settled cycle: 3.10 mm at 30.00 m/s"
    )
    cycles = _rows(sections, "stable limit cycles")
    assert ("S1002/60E1", f"{FOLD['S1002/60E1']:.2f}", "1.23, 4.50, 0.10, 0.10", "0.300", "no") in cycles
    assert ("conical", "30.00", "3.10, 4.50, 0.10, 0.10", "0.300", "yes") in cycles
    # the EN 14363 runs are at 0.9 and 1.1 x the fold, from 6 mm of the leading wheelset
    speeds = {(name, round(v, 6)) for name, v, _ in fake["simulate"]}
    assert speeds == {(c, round(f * FOLD[c], 6)) for c in FOLD for f in (0.9, 1.1)}
    assert all(d == {"y1": 0.006} for _, _, d in fake["simulate"])
    verdicts = [(r[0], r[1].split(" m/s")[0], r[3], r[-1]) for r in _rows(sections, "EN 14363")]
    assert ("S1002/60E1", f"{1.1 * FOLD['S1002/60E1']:.2f}", "30.00", "UNSTABLE") in verdicts
    assert ("conical", f"{0.9 * FOLD['conical']:.2f}", "1.23", "stable") in verdicts
    data = json.loads(json.dumps([h.to_dict() for h in results]))  # JSON-ready as it is
    assert data[1]["nonlinear_critical_speed"] == FOLD["S1002/60E1"] and data[1]["basis"] == "continuation"
    assert [a["factor"] for a in data[1]["assessments"]] == [0.9, 1.1]


#: Sentinel path-following speeds: on conical wheels a fold (the ramp at the fold's amplitude and by its own
#: reading 1.6 % below it, the continuation 3.26 m/s above, beyond its 0.31 m/s); on S1002/60E1 a
#: quasi-periodic walk (the continuation within its 0.16 m/s, the ramp 4.2 % below by its own reading and
#: 9.7 % at the walk's floor).
PATH = {"conical": 20.2, "S1002/60E1": 27.7}


def _paths():
    settings = {"floor": 2e-4}
    walk = types.SimpleNamespace(settings=settings, lost=27.6, to_dict=lambda: {"settings": settings, "lost": 27.6})
    return {
        "conical": NonlinearCriticalSpeed(
            "path", HOPF["conical"], PATH["conical"], folds=(PATH["conical"],), hopf_criticality="subcritical",
            critical_amplitude=1.1e-3, critical_kind="periodic",
        ),
        "S1002/60E1": NonlinearCriticalSpeed(
            "path", HOPF["S1002/60E1"], PATH["S1002/60E1"], settings={"hunting_walk": walk}, folds=(30.5,),
            hopf_criticality="supercritical", critical_amplitude=3.5e-4, critical_kind="quasi-periodic",
        ),
    }  # fmt: skip


def test_with_the_path_following_the_cross_checks_report_against_it(coach, fake):
    """The path following's speed is the report's: the assessment speeds are its factors, and each
    cross-check is reported against it (percentages by hand from the sentinels)."""
    m, p = coach
    results = hunting.gather_hunting(m, p, table=None, mode="full", path=_paths())
    assert [h.basis for h in results] == ["path", "path"]
    assert [h.nonlinear_critical_speed for h in results] == [PATH["conical"], PATH["S1002/60E1"]]
    speeds = {(name, round(v, 6)) for name, v, _ in fake["simulate"]}
    assert speeds == {(c, round(f * PATH[c], 6)) for c in PATH for f in (0.9, 1.1)}
    summary = {r[0]: r for r in _rows(hunting_sections(results), "linear against the nonlinear")}
    # the fake ramp's envelope: (vstart, 3 mm), (RAMP, 1 mm), (vend, 0.1 mm); the loss is the first peak below
    at_definition = {"conical": RAMP["conical"], "S1002/60E1": hunting.RAMPS["S1002/60E1"]["vend"]}
    thresholds = {"conical": "the fold's amplitude, 1.10 mm", "S1002/60E1": "the walk's floor, 0.20 mm"}
    for c in PATH:
        row = summary[c]
        assert row[2].startswith(f"{PATH[c]:.2f} m/s") and results[0].path.critical_kind in summary["conical"][2]
        assert row[4] == f"{(FOLD[c] / PATH[c] - 1) * 100:+.1f} %"
        pct = (at_definition[c] / PATH[c] - 1) * 100
        assert row[6] == (
            f"{(RAMP[c] / PATH[c] - 1) * 100:+.1f} % (half the settled amplitude); {at_definition[c]:.2f} m/s, "
            f"{pct:+.1f} % (below {thresholds[c]})"
        )
        assert row[7] == f"{PATH[c] / HOPF[c]:.3f} (path)"
    odd = hunting_tables.disagreements(results)
    assert len(odd) == 3  # conical: the ramp 1.6 % below, both readings; S1002: the continuation within 0.16 m/s
    assert odd[0].startswith("conical: the stepped continuation lies +3.257 m/s from 20.200 m/s")
    own = (RAMP["S1002/60E1"] / 27.7 - 1) * 100
    assert odd[1] == f"S1002/60E1: the ramp's own reading (half its settled amplitude) lies {own:+.2f} % from it"
    at = (25.0 / 27.7 - 1) * 100
    assert odd[2] == f"S1002/60E1: the ramp at the definition's loss amplitude lies {at:+.2f} % from it"
    intro = _section(hunting_sections(results), "linear against the nonlinear")["intro"]
    assert "Where they disagree: " + "; ".join(odd) + "." in intro
    data = json.loads(json.dumps([h.to_dict() for h in results]))
    assert data[1]["against_path"]["ramp_at_definition"]["criterion"] == "walk floor"
    assert data[0]["against_path"]["ramp_at_definition"]["criterion"] == "fold amplitude"
    claim = Claim("sec7-nonlinear", "section 7", "text", "linear > non-linear", "-", "-", "cannot be checked", "x")
    judged = judge_nonlinear([claim], results)[0]
    assert judged.verdict == "agrees" and f"{PATH['S1002/60E1']:.2f} m/s (path)" in judged.railhunt


def test_the_ramp_is_read_at_the_definitions_loss_only_where_it_has_one():
    """A fold's amplitude, or a walk's floor; a supercritical periodic result has neither: None."""
    env = {"speed": np.array([30.0, 28.0, 26.0, 24.0]), "amplitude": np.array([3e-3, 1e-3, 3e-4, 1e-4])}
    rmp = NonlinearCriticalSpeed("ramp", 30.0, 28.0, (), env)
    paths = _paths()
    assert against_definition(rmp, paths["conical"])["speed"] == 28.0  # the first peak below 1.1 mm
    assert against_definition(rmp, paths["S1002/60E1"])["speed"] == 24.0  # the first below 0.2 mm
    supercritical = NonlinearCriticalSpeed("path", 30.0, 30.0, critical_amplitude=0.0, critical_kind="periodic")
    assert against_definition(rmp, supercritical) is None
    no_envelope = NonlinearCriticalSpeed("ramp", 30.0, 28.0)
    assert against_definition(no_envelope, paths["S1002/60E1"]) is None


def test_fast_leaves_the_s1002_continuation_out(coach, fake):
    m, p = coach
    results = hunting.gather_hunting(m, p, table=None, mode="fast")
    assert [c[0] for c in fake["continuation"]] == ["conical"]
    s1002 = results[1]
    assert s1002.continuation is None and s1002.basis == "ramp"
    assert s1002.nonlinear_critical_speed == RAMP["S1002/60E1"]
    speeds = sorted(v for name, v, _ in fake["simulate"] if name == "S1002/60E1")
    assert speeds == pytest.approx([0.9 * RAMP["S1002/60E1"], 1.1 * RAMP["S1002/60E1"]])
    row = {r[0]: r for r in _rows(hunting_sections(results), "linear against the nonlinear")}["S1002/60E1"]
    assert row[3].startswith("not computed") and row[7].endswith("(ramp)")
    assert [c[0] for c in fake["ramp"]] == ["conical", "S1002/60E1"]


def test_off_computes_nothing_and_an_unknown_mode_is_refused(coach, fake, tmp_path):
    m, p = coach
    assert hunting.gather_hunting(m, p, table=None, mode="off") == ()
    assert hunting_sections(()) == []
    assert not any(fake.values())
    with pytest.raises(RailhuntError, match="'fll' is not one of full, fast, off"):
        hunting.gather_hunting(m, p, table=None, mode="fll")
    from railhunt.reproduction.report import build_report

    with pytest.raises(RailhuntError, match="nonlinear: 'fll'"):
        build_report(m, p, tmp_path / "r", quick=True, nonlinear="fll")
    assert not (tmp_path / "r").exists()


def test_section_7_is_judged_on_the_computed_speeds(coach, fake):
    m, p = coach
    claim = Claim("sec7-nonlinear", "section 7", "text", "linear > non-linear", "-", "-", "cannot be checked", "x")
    other = Claim("sec1", "section 1", "text", "f ~ v", "-", "-", "agrees", "y")
    assert judge_nonlinear([claim, other], ()) == [claim, other]
    results = hunting.gather_hunting(m, p, table=None, mode="full")
    judged = judge_nonlinear([claim, other], results)
    assert judged[1] == other
    assert judged[0].verdict == "agrees" and f"{FOLD['S1002/60E1']:.2f} m/s (continuation)" in judged[0].railhunt
    above = [dataclasses.replace(h, hopf_speed=20.0) for h in results]  # a Hopf point below the fold
    assert judge_nonlinear([claim], above)[0].verdict == "differs"


@pytest.mark.slow
@pytest.mark.long
def test_the_report_shows_the_computed_nonlinear_hunting(coach, fake, tmp_path):
    """The whole report (quick grids, nonlinear="full" with the fakes): tables, figures and the section 7 claim."""
    from railhunt.reproduction.report import build_report

    m, p = coach
    report = build_report(m, p, tmp_path / "r", quick=True, nonlinear="full")
    md = report.markdown.read_text(encoding="utf-8")
    html = report.html.read_text(encoding="utf-8")
    for text in ("## Nonlinear hunting: the linear against the nonlinear critical speed", "## Nonlinear hunting: EN"):
        assert text in md
    assert f"{FOLD['S1002/60E1']:.2f} m/s" in md and f"{FOLD['S1002/60E1']:.2f} m/s" in html
    for stem in ("bifurcation_conical", "bifurcation_s1002", "ramp_conical", "ramp_s1002", "creep_laws"):
        assert (report.folder / "figures" / f"{stem}.png").stat().st_size > 5000
    assert next(c for c in report.claims if c.id == "sec7-nonlinear").verdict == "agrees"


@pytest.mark.slow
@pytest.mark.long
def test_the_real_computation_at_small_settings(coach, monkeypatch):
    """No fakes: the calls the report makes reach the nonlinear API as it is (tiny settings, about a minute)."""
    from railhunt.contact.geometry import contact_table
    from railhunt.reproduction.extensions import CONTACT

    m, p = coach
    small = {**hunting.CONTINUATION["conical"], "vmin": 20.0, "vmax": 25.0, "step": 2.5, "refine": 1, "window": 1.0}
    monkeypatch.setattr(hunting, "CONTINUATION", {c: {**small, "max_windows": 3} for c in hunting.CONTACTS})
    ramps = {c: {"vstart": 25.0, "vend": 22.0, "rate": 1.0, "settle": 2.0} for c in hunting.CONTACTS}
    monkeypatch.setattr(hunting, "RAMPS", ramps)
    monkeypatch.setattr(hunting, "ASSESSMENT", {**hunting.ASSESSMENT, "duration": 6.0})
    table = contact_table(**CONTACT, radius=float(p["r0"]))
    conical, s1002 = hunting.gather_hunting(m, p, table, "full")
    # the conical Hopf point is the linear model's critical speed (an independent method)
    assert conical.hopf_speed == pytest.approx(railhunt.critical_speed(m.system(p), vmax=60).speed, rel=1e-3)
    assert s1002.hopf_speed > conical.hopf_speed  # S1002/60E1's local slope around the centre is below 0.14
    for h in (conical, s1002):
        assert h.continuation is not None and h.continuation.settings["contact"]
        v_nl = h.nonlinear_critical_speed
        if v_nl is None:
            assert h.assessments == ()
            continue
        assert [round(a.speed / v_nl, 9) for _, a in h.assessments] == [0.9, 1.1]
        for _, a in h.assessments:  # (10 kN + P0/3) / 2 with P0 = 2 Q
            assert a.track_shift_force_limit == pytest.approx(0.5 * (10e3 + 2 * p["Q"] / 3))
    assert hunting_sections((conical, s1002))[0]["rows"][0][0] == "conical"
