"""The path following's command line: its refusals (one line, exit 2) and its branch table and JSON."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from railhunt.cli import main
from railhunt.errors import RailhuntError
from railhunt.io.nonlinear import BRANCH_COLUMNS, write_critical
from railhunt.nonlinear.bifurcation import CyclePoint, NonlinearCriticalSpeed


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--vmin", "10", "--vmax", "20"], "does not contain the Hopf point"),  # coach17's Hopf point: 24.2 m/s
        (["--step", "0"], "--step"),
        (["--step", "-1"], "--step"),
        (["--vmin", "10", "--vmax", "40", "--step", "31"], "--step 31 m/s leaves fewer than three speeds"),
        (["--floor", "10mm"], "above the flange clearance 9.1 mm"),
        (["--floor", "5mm", "--flange-clearance", "4mm"], "--floor 5 mm"),
    ],
)
def test_bad_path_input_is_one_line(argv, words, capsys):
    for command in (["critical-speed", "--method", "path"], ["bifurcation"]):
        assert main(["nonlinear", *command, "--model", "coach17", *argv]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("railhunt: error:") and words in err[0], err


def test_a_starting_cycle_lifts_the_hopf_range_refusal(capsys, monkeypatch):
    # with --start simulation the range need not hold the Hopf point: the refusal is not raised
    # (the path following itself is replaced here, only the check is tested)
    import railhunt.nonlinear.critical as critical

    calls = []
    monkeypatch.setattr(critical, "path", lambda *a, **k: calls.append(k) or _result())
    assert main(["nonlinear", "critical-speed", "--method", "path", "--model", "coach17", "--vmin", "10",
                 "--vmax", "20", "--start", "simulation", "--json"]) == 0  # fmt: skip
    assert calls and calls[0]["simulate_start"] is True


def _result():
    pts = (
        CyclePoint(20.0, 0.002, 0.4, False, "hopf", (0.002,), True, 1.01),
        CyclePoint(19.5, 0.007, 0.41, True, "hopf", (0.007,), True, 0.99),
        CyclePoint(19.0, 0.0, None, True, "centred"),
    )
    events = ({"kind": "fold", "speed": 19.4, "amplitude": 0.006, "branch": "hopf", "extra": {}},)
    return NonlinearCriticalSpeed("path", 20.5, 19.4, pts, {}, {}, (19.4,), "subcritical", events, 0.006)


def test_branch_table_and_json_keys(tmp_path):
    written = write_critical(_result(), tmp_path / "out", title="test")
    assert {p.name for p in written} == {"critical.json", "branches.csv", "bifurcation.png", "bifurcation.svg"}
    rows = list(csv.DictReader((tmp_path / "out" / "branches.csv").open()))
    assert tuple(rows[0]) == BRANCH_COLUMNS
    assert [r["branch"] for r in rows] == ["hopf", "hopf", "centred"]
    assert float(rows[1]["largest_multiplier"]) == pytest.approx(0.99) and rows[1]["stable"] == "1"
    assert rows[2]["period"] == "" and rows[2]["largest_multiplier"] == ""
    d = json.loads((tmp_path / "out" / "critical.json").read_text())
    assert {"linear_critical_speed", "nonlinear_critical_speed", "method", "branches"} <= set(d)
    assert d["folds"] == [19.4] and d["hopf_criticality"] == "subcritical"
    assert all({"speed", "amplitude", "period", "stable", "branch"} <= set(b) for b in d["branches"])
    assert np.isclose(d["critical_amplitude"], 0.006)


def test_path_is_the_default_method():
    from railhunt.cli import build_parser

    args = build_parser().parse_args(["nonlinear", "critical-speed"])
    assert args.method == "path" and args.against_path is False


def test_a_cross_check_reports_against_the_path_following(capsys, monkeypatch):
    """--method ramp --against-path: the ramp's speed, the path's, their difference in m/s and %, the side."""
    import railhunt.nonlinear.critical as critical

    reference = _result()  # path: 19.4 m/s
    ramped = NonlinearCriticalSpeed("ramp", 20.5, 18.8, (), {"rate": 0.05}, {})
    monkeypatch.setattr(critical, "path", lambda *a, **k: reference)
    monkeypatch.setattr(critical, "ramp", lambda *a, **k: ramped)
    assert main(["nonlinear", "critical-speed", "--method", "ramp", "--against-path", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    c = d["against"]
    assert c["method"] == "ramp" and c["reference_method"] == "path"
    assert c["speed"] == 18.8 and c["reference_speed"] == 19.4
    assert c["difference"] == pytest.approx(-0.6) and c["percent"] == pytest.approx(-100 * 0.6 / 19.4)
    assert c["side"] == "below" and c["reference_folds"] == [19.4]
    assert main(["nonlinear", "critical-speed", "--method", "ramp", "--against-path"]) == 0
    out = capsys.readouterr().out
    assert "against the path following" in out and "-0.600 m/s (-3.09 %) below the path's 19.400 m/s" in out


def test_comparison_sides():
    ref = _result()
    above = NonlinearCriticalSpeed("continuation", 20.5, 19.9)
    assert above.comparison(ref)["side"] == "above" and above.against(ref).startswith(
        "continuation: 19.900 m/s, +0.500"
    )
    assert NonlinearCriticalSpeed("ramp", 20.5, 19.4).comparison(ref)["side"] == "equal"
    assert NonlinearCriticalSpeed("ramp", 20.5, None).comparison(ref) is None


def _quasi_periodic_run(monkeypatch, lowest, restart=None):
    """path() on coach17 (conical) with the simulation, the diagram and the walk replaced by fakes: a
    quasi-periodic hunting motion at vmax; a branch from the Hopf point that is a small cycle (0.1 mm),
    stable from its fold at 19.4 m/s up to a Neimark-Sacker point at 19.6 m/s; a walk of constant-speed
    runs that hunts down to ``lowest`` (1.4 mm, quasi-periodic there); the branch started there fails,
    or is the diagram ``restart``."""
    import sys

    import railhunt
    import railhunt.nonlinear.critical as critical
    from railhunt.nonlinear.diagram import Diagram
    from railhunt.nonlinear.folds import Event
    from railhunt.nonlinear.hunting import Walk
    from railhunt.nonlinear.limitcycle import Section
    from railhunt.nonlinear.orbit import Orbit
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters())
    x = np.zeros(2 * veh.n)
    peaks = np.array([1.2e-3, 1.5e-3, 1.3e-3])  # maxima spread over 20 % of the amplitude: not periodic
    section = Section(30.0, np.array([x, x]), np.array([0.0, 0.22]), 1.5e-3, peaks)
    low = Section(lowest, np.array([x, x]), np.array([0.0, 0.22]), 1.4e-3, peaks)
    events = (Event("Neimark-Sacker", 19.6, 1.2e-4, "hopf"), Event("fold", 19.4, 1.0e-4, "hopf"))
    small = tuple(Orbit(v, 0.2, x, np.array([1e-4]), np.array([0.5]), 0.0, branch="hopf") for v in (19.45, 19.55))
    fake = Diagram(24.2, 0.4, "subcritical", -1.0, small, events, 19.4, 1.0e-4)
    calls = []
    points = tuple(CyclePoint(v, 1.4e-3, None, True, "hunting") for v in (30.0, 25.0, lowest))
    walked = Walk(points, lowest, lowest - 0.1, low, x, {})
    monkeypatch.setattr(critical, "_simulated_cycle", lambda *a: section)

    def fake_diagram(*a, follow_hopf=True, **k):
        if not follow_hopf:  # the branch from the motion at the lowest hunting speed
            calls.append("restart")
            if restart is None:
                raise RailhuntError("the starting cycle does not converge to a periodic orbit")
            return restart
        return fake

    monkeypatch.setattr(sys.modules["railhunt.nonlinear.diagram"], "diagram", fake_diagram)
    monkeypatch.setattr(critical, "walk", lambda *a, **k: calls.append(k) or walked)
    return critical.path(veh, 10.0, 30.0, 2.5, hunting={"floor": 2e-4}), calls


def test_quasi_periodic_hunting_below_the_small_cycle_is_the_critical_speed(monkeypatch):
    """The definition: the lowest speed with sustained hunting. A quasi-periodic motion that the walk
    keeps down to 17 m/s gives that speed, with its kind and amplitude; the small cycle of the branch
    from the Hopf point is reported beside it, and the Neimark-Sacker point and the fold stay listed."""
    r, calls = _quasi_periodic_run(monkeypatch, 17.0)
    assert calls == [{"disturbance": None, "floor": 2e-4, "ghost": False}, "restart"]
    assert r.nonlinear_critical_speed == 17.0 and r.critical_kind == "quasi-periodic"
    assert r.critical_amplitude == 1.4e-3
    assert r.small_cycle_speed == 19.4 and r.small_cycle_amplitude == 1.0e-4
    assert r.periodic_critical_speed == 19.4 and r.neimark_sacker == (19.6,) and r.folds == (19.4,)
    assert r.settings["hunting_motion"]["kind"] == "quasi-periodic"
    assert "hunting persists down to 17.000" in r.settings["note"] and "small cycle" in r.settings["note"]
    quasi = [b for b in r.branches if b.branch == "quasi-periodic"]
    assert sorted(b.speed for b in quasi) == [17.0, 25.0, 30.0]
    d = r.to_dict()
    assert d["critical_kind"] == "quasi-periodic" and d["periodic_critical_speed"] == 19.4
    assert d["neimark_sacker"] == [19.6] and d["linear_critical_speed"] == 24.2
    assert d["small_cycle_speed"] == 19.4 and d["settings"]["hunting_walk"]["lowest"] == 17.0


def test_the_small_cycle_below_the_hunting_does_not_replace_it(monkeypatch):
    """The hunting is lost at 21 m/s while the small cycle (0.1 mm) lives down to 19.4 m/s: the
    nonlinear critical speed is the hunting's 21 m/s, the small cycle beside it."""
    r, _ = _quasi_periodic_run(monkeypatch, 21.0)
    assert r.nonlinear_critical_speed == 21.0 and r.critical_kind == "quasi-periodic"
    assert r.small_cycle_speed == 19.4 and r.periodic_critical_speed == 19.4


def test_a_periodic_hunting_branch_near_the_lowest_hunting_speed_gives_the_periodic_fold(monkeypatch):
    """The walk hunts down to 17.0 m/s; the branch started from the motion there is periodic and stable
    down to its fold at 17.02 m/s (within the walk's resolution, 2.5 / 16 m/s, above its lowest speed):
    that fold is the critical speed, kind periodic."""
    from railhunt.nonlinear.diagram import Diagram
    from railhunt.nonlinear.folds import Event
    from railhunt.nonlinear.orbit import Orbit

    x = np.zeros(4)
    orbits = tuple(Orbit(v, 0.2, x, np.array([1e-3]), np.array([0.5]), 0.0, branch="hunting") for v in (17.05, 18.0))
    found = Diagram(None, None, None, None, orbits, (Event("fold", 17.02, 0.9e-3, "hunting"),), 17.02, 0.9e-3)
    r, calls = _quasi_periodic_run(monkeypatch, 17.0, restart=found)
    assert calls[-1] == "restart"
    assert r.critical_kind == "periodic" and r.nonlinear_critical_speed == pytest.approx(17.02)
    assert r.periodic_critical_speed == pytest.approx(17.02) and r.critical_amplitude == pytest.approx(0.9e-3)
    assert sorted(r.folds) == [17.02, 19.4] and r.small_cycle_speed == 19.4
    assert {b.branch for b in r.branches} >= {"hunting", "quasi-periodic", "centred"}


def test_a_run_that_leaves_the_track_at_vmax_leaves_the_branch_from_the_hopf_point(monkeypatch):
    """With linear creep the motion above the Hopf point grows until the vehicle leaves the track: no
    bounded hunting at vmax. The path following then reports the branch from the Hopf point alone, with
    a note, instead of failing."""
    import sys

    import railhunt
    import railhunt.nonlinear.critical as critical
    from railhunt.nonlinear.diagram import Diagram
    from railhunt.nonlinear.orbit import Orbit
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters())
    x = np.zeros(2 * veh.n)
    orbits = tuple(Orbit(v, 0.2, x, np.array([1e-3]), np.array([0.5]), 0.0, branch="hopf") for v in (23.9, 24.1))
    fake = Diagram(24.2, 0.4, "subcritical", -1.0, orbits, (), 23.9, 1e-3)

    def leaves(*a, **k):
        raise RailhuntError("the nonlinear run diverged at t = 0.6 s (30 m/s): psi2 = -1.27 rad is beyond 1 rad")

    monkeypatch.setattr(critical, "limit_cycle", leaves)
    monkeypatch.setattr(sys.modules["railhunt.nonlinear.diagram"], "diagram", lambda *a, **k: fake)
    r = critical.path(veh, 10.0, 30.0, 2.5)
    assert r.nonlinear_critical_speed == 23.9 and r.critical_kind == "periodic" and r.small_cycle_speed is None
    assert "no bounded hunting at 30 m/s" in r.settings["note"] and "hunting_walk" not in r.settings


def _conical_run(monkeypatch, lowest, lost, restart=None):
    """path() on coach17 (conical) with fakes as the default conical run has them: the motion simulated at
    vmax is a periodic flange-contact cycle whose shooting does not converge; the branch from the Hopf point
    (24.2 m/s, subcritical) turns at its fold at 23.85 m/s (7.05 mm) into the stable hunting cycle; the walk
    keeps the hunting (7.3 mm, periodic) down to ``lowest`` and loses it at ``lost``; the branch started from
    the walk's motion is ``restart`` (or fails)."""
    import sys

    import railhunt
    import railhunt.nonlinear.critical as critical
    from railhunt.nonlinear.diagram import Diagram
    from railhunt.nonlinear.folds import Event
    from railhunt.nonlinear.hunting import Walk
    from railhunt.nonlinear.limitcycle import Section
    from railhunt.nonlinear.orbit import Orbit
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters())
    x = np.zeros(2 * veh.n)
    peaks = np.array([9.0e-3, 9.01e-3, 9.0e-3])  # maxima within 1 %: periodic
    section = Section(30.0, np.array([x, x]), np.array([0.0, 0.5]), 9.0e-3, peaks)
    low = Section(lowest, np.array([x, x]), np.array([0.0, 0.5]), 7.3e-3, peaks * 7.3 / 9.0)
    hopf_orbits = (
        Orbit(24.0, 0.5, x, np.array([3.0e-3]), np.array([1.5]), 0.0, branch="hopf"),  # unstable part
        Orbit(23.9, 0.5, x, np.array([7.2e-3]), np.array([0.9]), 0.0, branch="hopf"),  # stable part
        Orbit(25.0, 0.5, x, np.array([8.3e-3]), np.array([0.8]), 0.0, branch="hopf"),
    )
    fake = Diagram(24.2, 0.5, "subcritical", -1.0, hopf_orbits, (Event("fold", 23.85, 7.05e-3, "hopf"),), 23.85,
                   7.05e-3, ("the starting cycle at 30 (period 0.5) does not converge to a periodic orbit: only the "
                             "branch from the Hopf point is followed",))  # fmt: skip
    calls = []
    points = tuple(CyclePoint(v, 7.3e-3, None, True, "hunting") for v in (30.0, 25.0, lowest))
    walked = Walk(points, lowest, lost, low, x, {})
    monkeypatch.setattr(critical, "_simulated_cycle", lambda *a: section)

    def fake_diagram(*a, follow_hopf=True, **k):
        if not follow_hopf:
            calls.append("restart")
            if restart is None:
                raise RailhuntError("the starting cycle does not converge to a periodic orbit")
            return restart
        return fake

    monkeypatch.setattr(sys.modules["railhunt.nonlinear.diagram"], "diagram", fake_diagram)
    monkeypatch.setattr(critical, "walk", lambda *a, **k: calls.append(k) or walked)
    return critical.path(veh, 10.0, 30.0, 2.5), calls


def test_a_walk_that_ends_at_the_hopf_branchs_fold_starts_no_hunting_branch(monkeypatch):
    """The rule of the default conical run: the walk keeps the hunting at 23.906 m/s and loses it at 23.750;
    the branch from the Hopf point has its fold at 23.85 m/s (7.05 mm) inside that bracket, at the walk's
    amplitude (7.3 mm): the walk's hunting is that branch's stable part, so no hunting branch is followed
    (it would retrace the fold at about 20 s an orbit). The critical speed is that fold, periodic, and the
    branch from the Hopf point is the hunting, not a small cycle beside it."""
    r, calls = _conical_run(monkeypatch, 23.906, 23.750)
    assert "restart" not in calls and len(calls) == 1  # the walk, and no branch from its motion
    assert r.nonlinear_critical_speed == 23.85 and r.critical_kind == "periodic"
    assert r.critical_amplitude == 7.05e-3
    assert r.small_cycle_speed is None and r.small_cycle_amplitude is None
    assert "no hunting branch is started" in r.settings["note"] and "small cycle" not in r.settings["note"]
    d = r.to_dict()
    assert d["small_cycle_speed"] is None and d["small_cycle_amplitude"] is None


def test_a_walk_that_ends_apart_from_the_hopf_branchs_fold_starts_the_hunting_branch(monkeypatch):
    """The rule's other side: lost 0.3 m/s above the Hopf branch's fold (beyond the walk's resolution
    2.5/16 m/s), the walk's motion starts its own branch. That branch finds the same fold again (23.856 m/s,
    7.06 mm, within the resolution and the amplitude of the Hopf branch's 23.85): the lower of the two is
    reported, and the branch from the Hopf point, being the hunting, is no small cycle."""
    from railhunt.nonlinear.diagram import Diagram
    from railhunt.nonlinear.folds import Event
    from railhunt.nonlinear.orbit import Orbit

    x = np.zeros(4)
    orbits = tuple(Orbit(v, 0.5, x, np.array([7.3e-3]), np.array([0.9]), 0.0, branch="hunting") for v in (23.9, 24.2))
    found = Diagram(None, None, None, None, orbits, (Event("fold", 23.856, 7.06e-3, "hunting"),), 23.856, 7.06e-3)
    r, calls = _conical_run(monkeypatch, 24.3, 24.15, restart=found)
    assert calls[-1] == "restart"
    assert r.nonlinear_critical_speed == 23.85 and r.critical_kind == "periodic"
    assert r.small_cycle_speed is None and sorted(r.folds) == [23.85, 23.856]


@pytest.mark.parametrize(
    "message",
    [
        "the nonlinear run diverged at t = 0.6 s (40 m/s): psi2 = -1.27 rad is beyond 1 rad",
        "contact table 'table': wheelset 2 reached y - eta = -690 mm at t = 1.9 s (38.6 m/s), outside the column "
        "y's range [-10, 10] mm: widen the table",  # beyond the flange: the wheelset has left the track too
    ],
)
def test_no_bounded_hunting_and_no_orbit_at_the_hopf_point_is_said_in_one_line(message, capsys, monkeypatch):
    """S1002/60E1 with Kalker's linear law: the motion at vmax leaves the track (no saturation) and Newton's
    method finds no first orbit at the Hopf point. The command answers (exit 0): the Hopf point, no nonlinear
    critical speed, and one line that says why; the JSON carries it as ``settings["no_hunting"]``."""
    import sys

    import railhunt.nonlinear.critical as critical

    def leaves(*a, **k):
        raise RailhuntError(message)

    def no_orbit(*a, **k):
        raise RailhuntError("no periodic orbit of amplitude 5e-05 near the Hopf point at 24.18")

    monkeypatch.setattr(critical, "limit_cycle", leaves)
    monkeypatch.setattr(sys.modules["railhunt.nonlinear.diagram"], "diagram", no_orbit)
    assert main(["nonlinear", "critical-speed", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["nonlinear_critical_speed"] is None and d["linear_critical_speed"] == pytest.approx(24.18, abs=0.01)
    assert d["settings"]["no_hunting"].startswith("no bounded hunting: the motion disturbed at 40 m/s leaves")
    assert main(["nonlinear", "critical-speed"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [line for line in out if "no bounded hunting" in line] == [f"  {d['settings']['no_hunting']}"]
    assert "  nonlinear: none" in out


def _leaves_above(monkeypatch, limit, motion):
    """path()'s simulated hunting replaced: above ``limit`` m/s the disturbed motion leaves the track, below
    it the motion is ``motion`` (None: it falls below the floor); no first orbit at the Hopf point."""
    import sys

    import railhunt.nonlinear.critical as critical

    tried = []

    def simulated(vehicle, v, *a):
        tried.append(v)
        return f"the nonlinear run diverged at t = 0.6 s ({v:g} m/s)" if v > limit else motion

    def no_orbit(*a, follow_hopf=True, **k):
        if follow_hopf:
            raise RailhuntError("no periodic orbit of amplitude 5e-05 near the Hopf point at 24.18")
        raise RailhuntError("the starting cycle does not converge to a periodic orbit")

    monkeypatch.setattr(critical, "_simulated_cycle", simulated)
    monkeypatch.setattr(sys.modules["railhunt.nonlinear.diagram"], "diagram", no_orbit)
    return critical, tried


def test_a_motion_that_keeps_the_track_below_vmax_is_looked_for_and_said(monkeypatch):
    """Leaving the track at 40 m/s, the disturbed motion is tried at three bisections between the Hopf point
    (24.18 m/s) and vmax: 32.09 and 28.14 m/s leave, 26.16 m/s keeps the track and falls below the floor
    (Kalker's linear law on S1002/60E1: the small cycle, 0.03-0.08 mm). No hunting: the one line says where."""
    import railhunt
    from railhunt.nonlinear.vehicle import vehicle

    critical, tried = _leaves_above(monkeypatch, 27.0, None)
    m = railhunt.load_model("coach17")
    r = critical.path(vehicle(m, m.parameters()), 10.0, 40.0, 2.5)
    hopf = r.linear_critical_speed
    assert tried[0] == 40.0 and tried[1] == pytest.approx(0.5 * (hopf + 40.0))
    assert tried[2] == pytest.approx(0.5 * (hopf + tried[1])) and tried[3] == pytest.approx(0.5 * (hopf + tried[2]))
    assert [what for _, what in r.settings["on_track"]] == ["leaves the track"] * 2 + ["below the floor"]
    assert r.nonlinear_critical_speed is None and r.hopf_criticality is None
    assert (
        f"falls below the floor up to {tried[3]:.3f} m/s (the highest of 3 speeds tried that keeps the track"
        in (r.settings["no_hunting"])
    )


def test_a_hunting_motion_below_the_speed_that_leaves_the_track_is_walked_from_there(monkeypatch):
    """Where the highest speed that keeps the track has a hunting motion (quasi-periodic, 1.5 mm), the walk
    starts there, not at vmax, and its lowest speed is the nonlinear critical speed."""
    import railhunt
    from railhunt.nonlinear.hunting import Walk
    from railhunt.nonlinear.limitcycle import Section
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters())
    x = np.zeros(2 * veh.n)
    peaks = np.array([1.2e-3, 1.5e-3, 1.3e-3])
    motion = Section(26.0, np.array([x, x]), np.array([0.0, 0.22]), 1.5e-3, peaks)
    critical, tried = _leaves_above(monkeypatch, 27.0, motion)
    walks = []
    low = Section(25.0, np.array([x, x]), np.array([0.0, 0.22]), 1.4e-3, peaks)
    walked = Walk((CyclePoint(25.0, 1.4e-3, None, True, "hunting"),), 25.0, 24.9, low, x, {})
    monkeypatch.setattr(critical, "walk", lambda *a, **k: walks.append(a) or walked)
    r = critical.path(veh, 10.0, 40.0, 2.5)
    assert len(walks) == 1 and walks[0][2] == pytest.approx(tried[3]) and tried[3] < 27.0
    assert r.nonlinear_critical_speed == 25.0 and r.critical_kind == "quasi-periodic"
    assert "no_hunting" not in r.settings and f"simulated at {tried[3]:.3f} m/s" in r.settings["note"]


def test_a_branch_that_stops_is_no_failed_start_of_a_periodic_hunting(monkeypatch):
    """A periodic hunting motion at vmax whose cycle starts a branch, and a branch from the Hopf point that stops
    short of vmax with a note that says "does not converge": the hunting is periodic, so no walk runs; only the
    starting cycle's own failure to converge sends a periodic motion to the walk."""
    import sys

    import railhunt
    import railhunt.nonlinear.critical as critical
    from railhunt.nonlinear.diagram import Diagram
    from railhunt.nonlinear.folds import Event
    from railhunt.nonlinear.limitcycle import Section
    from railhunt.nonlinear.orbit import Orbit
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters())
    x = np.zeros(2 * veh.n)
    section = Section(30.0, np.array([x, x]), np.array([0.0, 0.5]), 9.0e-3, np.array([9.0e-3, 9.01e-3, 9.0e-3]))
    orbits = (
        Orbit(24.0, 0.5, x, np.array([3.0e-3]), np.array([1.5]), 0.0, branch="hopf"),
        Orbit(25.0, 0.5, x, np.array([8.3e-3]), np.array([0.8]), 0.0, branch="hopf"),
        Orbit(30.0, 0.5, x, np.array([9.0e-3]), np.array([0.8]), 0.0, branch="cycle"),
    )
    events = (Event("fold", 23.85, 7.05e-3, "hopf"), Event("end", 27.3, 8.9e-3, "hopf", {"reason": "..."}))
    stopped = (
        "the hopf branch stopped at 27.3, amplitude 0.0089: Newton's method does not converge however short the step"
    )
    fake = Diagram(24.2, 0.5, "subcritical", -1.0, orbits, events, 23.85, 7.05e-3, (stopped,))
    walks = []
    monkeypatch.setattr(critical, "_simulated_cycle", lambda *a: section)
    monkeypatch.setattr(sys.modules["railhunt.nonlinear.diagram"], "diagram", lambda *a, **k: fake)
    monkeypatch.setattr(critical, "walk", lambda *a, **k: walks.append(k))
    r = critical.path(veh, 10.0, 30.0, 2.5)
    assert not walks and r.settings["hunting_not_periodic"] is False
    assert r.nonlinear_critical_speed == 30.0 and r.critical_kind == "periodic"  # the hunting's own branch
    assert stopped in r.settings["note"] and "not a periodic orbit the shooting converges to" not in r.settings["note"]
