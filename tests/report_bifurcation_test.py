"""The report's bifurcation diagrams by path following: what each mode computes and what the table shows.

The path following is replaced by a fake returning sentinel numbers no real run gives; the table must
show exactly those and the figure must be drawn (the real diagrams: tests/nonlinear_path_coach17_test.py
and tests/nonlinear_path_s1002_test.py). On S1002/60E1 the report's call must be the command's
(``railhunt nonlinear critical-speed --wheel S1002 --rail 60E1``, defaults): the same vehicle, range,
step and start, checked here on the recorded calls and, in the long test, on the numbers both compute.
"""

from __future__ import annotations

import pytest

import railhunt
from railhunt.nonlinear import critical
from railhunt.nonlinear.bifurcation import CyclePoint, NonlinearCriticalSpeed
from railhunt.reproduction import bifurcation as diagrams_module


def _fake(veh, vmin, vmax, step, *, simulate_start):
    name = veh.wheelrail.geometry.name
    pts = (
        CyclePoint(21.5, 0.004, 0.4, False, "hopf", (0.004,), True, 1.2),
        CyclePoint(21.0, 0.007, 0.41, True, "hopf", (0.007,), True, 0.9),
        CyclePoint(20.0, 0.0, None, True, "centred"),
        CyclePoint(23.0, 0.0, None, False, "centred"),
    )
    ev = ({"kind": "fold", "speed": 20.9876, "amplitude": 0.0065, "branch": "hopf", "extra": {}},)
    settings = {"args": (name, vmin, vmax, step, simulate_start)}
    return NonlinearCriticalSpeed("path", 22.1234, 20.9876, pts, {}, settings, (20.9876,), "subcritical", ev, 0.0065)


@pytest.fixture
def coach(monkeypatch):
    monkeypatch.setattr(critical, "path", _fake)
    m = railhunt.load_model("coach17")
    from railhunt.contact.geometry import contact_table

    return m, m.parameters(), contact_table("S1002", "60E1", inclination=1 / 40, y_max=0.01, step=5e-4)


def test_each_mode_computes_its_contacts_from_the_hopf_point(coach):
    m, p, table = coach
    assert diagrams_module.gather_bifurcation(m, p, table, "off") == {}
    fast = diagrams_module.gather_bifurcation(m, p, table, "fast")
    assert list(fast) == ["conical"] and fast["conical"].settings["args"] == ("conical", 20.0, 26.0, 1.0, False)
    full = diagrams_module.gather_bifurcation(m, p, table, "full")
    assert list(full) == ["conical", "S1002/60E1"]
    assert full["S1002/60E1"].settings["args"][1:] == (10.0, 40.0, 2.5, True)  # both branches, as the command


def test_the_table_shows_the_result_and_the_figure_is_drawn(coach, tmp_path):
    m, p, table = coach
    diagrams = diagrams_module.gather_bifurcation(m, p, table, "fast")
    s = diagrams_module.bifurcation_section(diagrams)
    assert s["rows"] == [["conical", "22.123", "subcritical", "20.988", "20.988", "", "6.500", "", "", ""]]
    from railhunt.io.plots_bifurcation import plot_path_diagram

    written = plot_path_diagram(diagrams["conical"], tmp_path / "path_conical")
    assert all(w.stat().st_size > 5000 for w in written)


def _s1002_table(params):
    from railhunt.contact.geometry import contact_table
    from railhunt.reproduction.extensions import CONTACT

    return contact_table(**CONTACT, radius=float(params["r0"]))  # the report's table (gather_extras)


COMMAND = ["nonlinear", "critical-speed", "--wheel", "S1002", "--rail", "60E1", "--json"]


def test_the_report_calls_the_path_following_as_the_command_does(monkeypatch, capsys):
    """The same vehicle (its right-hand side at random states), range, step and start; the command's walk
    and simulation options are the library's defaults, which the report takes."""
    import inspect

    import numpy as np

    from railhunt.cli import build_parser, main
    from railhunt.nonlinear.hunting import walk
    from railhunt.nonlinear.periodic import VehicleSystem
    from railhunt.nonlinear.simulate import integrate

    calls = []

    def record(veh, vmin, vmax, step, **kw):
        calls.append((veh, (vmin, vmax, step), kw))
        return _fake(veh, vmin, vmax, step, simulate_start=kw.get("simulate_start", True))

    monkeypatch.setattr(critical, "path", record)
    assert main(COMMAND) == 0
    capsys.readouterr()
    m = railhunt.load_model("coach17")
    p = m.parameters()
    monkeypatch.setattr(diagrams_module, "BIFURCATION", {"S1002/60E1": diagrams_module.BIFURCATION["S1002/60E1"]})
    diagrams_module.gather_bifurcation(m, p, _s1002_table(p), "full")
    (cmd_veh, cmd_args, cmd_kw), (rep_veh, rep_args, rep_kw) = calls
    assert rep_args == cmd_args
    assert rep_kw.get("simulate_start", True) == cmd_kw["simulate_start"] is True
    assert cmd_kw["disturbance"] is None and "disturbance" not in rep_kw
    args = build_parser().parse_args(COMMAND)
    assert cmd_kw["hunting"]["floor"] == args.floor == inspect.signature(walk).parameters["floor"].default
    assert cmd_kw["hunting"]["method"] == inspect.signature(walk).parameters["method"].default
    assert cmd_kw["simulation"]["method"] == inspect.signature(integrate).parameters["method"].default
    assert set(rep_kw) <= {"simulate_start"}
    a, b = VehicleSystem(cmd_veh), VehicleSystem(rep_veh)
    assert a.dim == b.dim
    rng = np.random.default_rng(0)
    for v in (25.0, 35.0):
        for _ in range(3):
            x = rng.normal(scale=2e-3, size=a.dim)
            np.testing.assert_array_equal(a.f(x, v), b.f(x, v))


@pytest.mark.long
def test_the_report_s1002_section_carries_the_commands_critical_speed_and_the_small_cycle(
    monkeypatch, capsys, tmp_path
):
    """Both computed: the report's S1002/60E1 diagram and the command with its defaults. The hunting's
    lowest speed (quasi-periodic, found by the walk) is the command's; the small cycle from the Hopf point
    is beside it, smaller and at higher speed (inside the contact point's jump, above the hunting's end)."""
    import json

    from railhunt.cli import main

    m = railhunt.load_model("coach17")
    p = m.parameters()
    monkeypatch.setattr(diagrams_module, "BIFURCATION", {"S1002/60E1": diagrams_module.BIFURCATION["S1002/60E1"]})
    r = diagrams_module.gather_bifurcation(m, p, _s1002_table(p), "full")["S1002/60E1"]
    assert main(COMMAND) == 0
    cmd = json.loads(capsys.readouterr().out)
    assert cmd["nonlinear_critical_speed"] is not None
    assert r.nonlinear_critical_speed == pytest.approx(cmd["nonlinear_critical_speed"], abs=1e-9)
    assert r.critical_kind == cmd["critical_kind"] == "quasi-periodic"
    assert r.small_cycle_speed == pytest.approx(cmd["small_cycle_speed"], abs=1e-9)
    assert r.small_cycle_speed > r.nonlinear_critical_speed
    assert r.small_cycle_amplitude < r.critical_amplitude
    walked = [b for b in r.branches if b.branch == "quasi-periodic"]
    assert walked and min(b.speed for b in walked) == pytest.approx(r.nonlinear_critical_speed)
    (row,) = diagrams_module.bifurcation_section({"S1002/60E1": r})["rows"]
    assert row[4] == f"{cmd['nonlinear_critical_speed']:.3f}" and row[5] == "quasi-periodic"
    assert row[8] == f"{cmd['small_cycle_speed']:.3f}"
    assert float(row[7]) < r.nonlinear_critical_speed  # the walk lost it below the reported speed
    captions = diagrams_module.draw_bifurcation({"S1002/60E1": r}, tmp_path)
    assert list(captions) == ["path_s1002_60e1"] and "small cycle" in captions["path_s1002_60e1"]
    assert (tmp_path / "path_s1002_60e1.png").stat().st_size > 5000


def test_the_figure_labels_both_branches_and_zooms_on_the_small_cycle(monkeypatch, tmp_path):
    """S1002-like result: a small cycle from the Hopf point, a hunting orbit (down and up), the walk's
    quasi-periodic points and its lost speed. Each branch is in the legend once per stability, stable
    solid, unstable dashed; the small cycle, 1/50 of the hunting, gets a second panel zoomed on it."""
    from types import SimpleNamespace

    from railhunt.io import plots_bifurcation

    drawn = {}

    def finish(fig, stem, title, ax, **kw):
        drawn["fig"], drawn["ax"] = fig, ax
        return []

    monkeypatch.setattr(plots_bifurcation, "finish", finish)
    pts = [CyclePoint(30.2 + 0.05 * k, 1e-5 * k, 0.4, k > 1, "hopf", (0.0,), True, 1.0) for k in range(8)]
    pts += [CyclePoint(27.5 - 0.3 * k, 3.5e-4, 0.4, k < 3, "hunting", (0.0,), True, 1.0) for k in range(5)]
    pts += [CyclePoint(27.5 + 0.3 * k, 3.4e-4, 0.4, False, "hunting up", (0.0,), True, 1.0) for k in range(5)]
    pts += [CyclePoint(40 - 2.5 * k, 3e-3 - 2e-4 * k, None, True, "quasi-periodic", (0.0,), True) for k in range(6)]
    pts += [CyclePoint(float(v), 0.0, None, v < 30, "centred") for v in range(10, 41, 3)]
    ev = ({"kind": "fold", "speed": 30.57, "amplitude": 8e-5, "branch": "hopf", "extra": {}},)
    walk = SimpleNamespace(lost=26.56)
    r = NonlinearCriticalSpeed(
        "path", 30.17, 26.7, tuple(pts), {}, {"hunting_walk": walk}, (30.57,), "supercritical", ev, 3.5e-4
    )
    plots_bifurcation.plot_path_diagram(r, tmp_path / "d", names={"hopf": "small cycle"})
    fig, ax = drawn["fig"], drawn["ax"]
    assert len(fig.axes) == 2
    zoom = next(a for a in fig.axes if a is not ax)
    assert zoom.get_xlim()[0] < 30.17 and zoom.get_xlim()[1] > 30.57 and zoom.get_ylim()[1] < 0.1  # mm
    lines = {ln.get_label(): ln for ln in ax.get_lines() if not ln.get_label().startswith("_")}
    for name in ("small cycle", "hunting orbit (from the walk's lowest speed)"):
        assert lines[f"{name}, stable"].get_linestyle() == "-"
        assert lines[f"{name}, unstable"].get_linestyle() == "--"
    labels = [ln.get_label() for ln in ax.get_lines() if not ln.get_label().startswith("_")]
    assert len(labels) == len(set(labels))  # the hunting's up part and later runs are not listed twice
    assert "quasi-periodic hunting (simulated)" in lines and "hunting lost (simulated)" in lines
    assert list(lines["hunting lost (simulated)"].get_xdata()) == [26.56]
