"""railhunt curving: the JSON the issue names, sweeps, bad input, flange climb; the designed track."""

from __future__ import annotations

import csv
import json
from types import SimpleNamespace

import numpy as np
import pytest

import railhunt
from railhunt.cli import main
from railhunt.curving import FlangeClimb, designed_track, read_track_csv, steady_curving
from railhunt.curving.assessment import assess_curving, nadal_limit, track_shift_limit
from railhunt.errors import RailhuntError

KEYS = {
    "name", "lateral_shift", "angle_of_attack", "Y_left", "Y_right", "Q_left", "Q_right", "sum_Y", "Y_Q_left",
    "Y_Q_right", "T_gamma_left", "T_gamma_right", "flange_contact_left", "flange_contact_right",
}  # fmt: skip


def _run(capsys, *argv):
    code = main(["curving", "--model", "coach17", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_has_the_issue_keys(capsys, tmp_path):
    code, out, err = _run(
        capsys, "--radius", "600m", "--cant", "150mm", "--cant-deficiency", "100mm", "--method", "linear",
        "--json", "--out", str(tmp_path / "c"),
    )  # fmt: skip
    assert code == 0, err
    data = json.loads(out)
    for key in ("radius", "cant", "speed", "cant_deficiency", "lateral_acceleration", "wheelsets"):
        assert key in data
    assert data["radius"] == 600.0 and data["cant"] == pytest.approx(0.15)
    assert data["cant_deficiency"] == pytest.approx(0.1, rel=1e-12)
    assert [w["name"] for w in data["wheelsets"]] == [f"wheelset {k}" for k in range(1, 5)]
    for w in data["wheelsets"]:
        assert KEYS <= set(w)
        assert w["Y_Q_right"] == pytest.approx(w["Y_right"] / w["Q_right"])
    assert data["assessment"]["alpha"] == 1.0
    # the speed that gives 100 mm: v^2 = g R (D + I) / 1.5
    assert data["speed"] == pytest.approx((9.80665 * 600 * 0.25 / 1.5) ** 0.5)


def test_a_sweep_writes_one_row_per_case_and_a_figure(capsys, tmp_path):
    out_dir = tmp_path / "sweep"
    code, out, err = _run(
        capsys, "--radius", "600m", "--cant", "150mm", "--cant-deficiencies", "0", "50mm", "100mm",
        "--method", "linear", "--out", str(out_dir),
    )  # fmt: skip
    assert code == 0, err
    rows = list(csv.DictReader(open(out_dir / "curving.csv", encoding="utf-8")))
    assert [round(float(r["cant_deficiency"]), 6) for r in rows] == [0.0, 0.05, 0.1]
    # sum Y grows with the cant deficiency on every wheelset
    for k in range(1, 5):
        s = [float(r[f"wheelset {k}:sum_Y"]) for r in rows]
        assert s[0] < s[1] < s[2]
    assert (out_dir / "curving.png").exists() and (out_dir / "curving.svg").exists()


@pytest.mark.parametrize(
    "argv, culprit",
    [
        (["--radius", "40m", "--cant", "0", "--speed", "10"], "--radius 40 m is outside [50"),
        (["--radius", "600m", "--cant", "250mm", "--speed", "10"], "--cant 0.25 m is outside [-0.2, 0.2]"),
        (["--radius", "600m", "--speed", "10", "--cant-deficiency", "0.1"], "give one of --speed"),
        (["--cant", "0.1", "--speed", "10"], "give --radius"),
        (["--radius", "600m", "--speed", "10", "--disturb", "y1=0.001"], "--disturb"),
        (["--radius", "600m", "--speed", "10", "--method", "linear", "--contact", "S1002/60E1"], "--method linear"),
        (["--radius", "600m", "--cant", "50mm", "--cant-deficiency=-60mm"], "--cant-deficiency -60 mm"),
    ],
)
def test_bad_input_is_one_line_and_status_2(capsys, tmp_path, argv, culprit):
    code, out, err = _run(capsys, *argv, "--out", str(tmp_path / "bad"))
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("railhunt: error: ") and culprit in err, err
    assert not (tmp_path / "bad" / "curving.json").exists()


def _truncated_table(half_width):
    from railhunt.contact.geometry import contact_table

    t = contact_table("S1002", "60E1", radius=0.46)
    keep = np.abs(t.y) <= half_width
    names = ("y", "rolling_radius_left", "rolling_radius_right", "contact_angle_left", "contact_angle_right")
    return SimpleNamespace(name="S1002/60E1 tread only", **{k: np.asarray(getattr(t, k))[keep] for k in names})


def test_more_guiding_force_than_the_contact_gives_ends_as_flange_climb():
    # a table that stops before the flange (+-4 mm): a 150 m curve at 300 mm deficiency needs the flange
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    p = m.parameters()
    veh = vehicle(m, p, contact=_truncated_table(0.004), creep="she", flange="geometry")
    with pytest.raises(FlangeClimb) as info:
        steady_curving(m, p, 150.0, 0.0, 17.15, vehicle=veh)
    message = str(info.value)
    assert message.startswith("flange climb / derailment") and "Y/Q" in message and "sum Y" in message
    assert len(info.value.quantities) == 4
    assert isinstance(info.value, RailhuntError)  # one line, status 2 on the command line


def test_designed_track_and_its_checks(tmp_path):
    t = designed_track(600.0, 0.15, 60.0, curve_length=100.0, straight=20.0)
    assert t.curvature_at(10.0) == 0.0 and t.curvature_at(50.0) == pytest.approx(0.5 / 600)  # clothoid
    assert t.cant_at(50.0) == pytest.approx(0.075)  # cant linear along it
    assert t.curvature_at(120.0) == pytest.approx(1 / 600) and t.cant_at(120.0) == pytest.approx(0.15)
    right = designed_track(-600.0, 0.15, 60.0)
    assert right.curvature_at(150.0) == pytest.approx(-1 / 600)
    with pytest.raises(RailhuntError, match="--transition -5 m is outside"):
        designed_track(600.0, 0.1, -5.0)
    path = tmp_path / "track.csv"
    path.write_text("s,curvature,cant\n0,0,0\n50,0.002,0.1\n40,0.002,0.1\n", encoding="utf-8")
    with pytest.raises(RailhuntError, match="row 4, column s"):
        read_track_csv(path)
    path.write_text("s,curvature,cant\n0,0,0\n50,0.05,0.1\n", encoding="utf-8")
    with pytest.raises(RailhuntError, match="row 3, column curvature"):
        read_track_csv(path)
    path.write_text("s,curvature,cant\n0,0,0\n50,0.002,0.1\n", encoding="utf-8")
    assert read_track_csv(path).cant_at(25.0) == pytest.approx(0.05)


def test_limits_of_the_assessment():
    # EN 14363: alpha (10 + 2 Q0 / 3) kN; the 2005 edition's alpha (10 + P0 / 3) with P0 = 2 Q0
    assert track_shift_limit(60e3) == pytest.approx(50e3)
    assert track_shift_limit(60e3, 0.85) == pytest.approx(42.5e3)
    # Nadal: at tan beta = mu the quotient is 0; a vertical flange (90 degrees) holds up to 1 / mu
    assert nadal_limit(np.arctan(0.3), 0.3) == pytest.approx(0.0, abs=1e-12)
    assert nadal_limit(np.radians(89.9999), 0.3) == pytest.approx(1 / 0.3, rel=1e-5)
    m = railhunt.load_model("coach17")
    r = steady_curving(m, m.parameters(), 300.0, 0.15, 25.0, method="linear")
    a = assess_curving(r, 51.25e3)
    assert a.zone == "zone 4" and a.passed
    with pytest.raises(RailhuntError, match="alpha"):
        assess_curving(r, 51.25e3, alpha=0.9)


@pytest.mark.slow
def test_transition_runs_a_curve_entry_and_exit(capsys, tmp_path):
    out_dir = tmp_path / "entry"
    code, out, err = _run(
        capsys, "--radius", "600m", "--cant", "50mm", "--cant-deficiency", "50mm", "--transition", "40m",
        "--curve-length", "150m", "--dt", "0.05", "--json", "--out", str(out_dir),
    )  # fmt: skip
    assert code == 0, err
    data = json.loads(out)
    assert data["transition"] == 40.0 and data["max_sum_Y"] > 0
    rows = list(csv.DictReader(open(out_dir / "curving_track.csv", encoding="utf-8")))
    s = np.array([float(r["s"]) for r in rows])
    y = np.array([float(r["wheelset 1:lateral_shift"]) for r in rows])
    assert s[0] == 0.0 and np.all(np.diff(s) > 0)
    assert y[0] == 0.0 and y.min() < -3e-3  # outwards in the curve (its rolling line is 3.9 mm out)
    assert abs(y[-1]) < 1e-3  # back near the centre on the straight after the exit
    assert (out_dir / "curving_track.png").exists()


def test_negative_transition_is_refused(capsys, tmp_path):
    code, out, err = _run(
        capsys, "--radius", "600m", "--speed", "20", "--transition=-5m", "--out", str(tmp_path / "neg")
    )
    assert code == 2 and "--transition -5 m is outside [0, 10000] m" in err and err.count("\n") == 1


def test_vary_sweeps_a_design_parameter(capsys, tmp_path):
    # each case is the steady curving of the model with that value (the parameter reaches the solution)
    out_dir = tmp_path / "vary"
    code, out, err = _run(
        capsys, "--radius", "500m", "--cant", "100mm", "--cant-deficiency", "50mm", "--method", "linear",
        "--vary", "kox", "64kN/m", "256kN/m", "1MN/m", "--json", "--out", str(out_dir),
    )  # fmt: skip
    assert code == 0, err
    data = json.loads(out)
    assert [d["kox"] for d in data] == [64e3, 256e3, 1e6]
    m = railhunt.load_model("coach17")
    for d in data:
        p = m.parameters().replace(kox=d["kox"])
        r = steady_curving(m, p, 500.0, 0.1, d["speed"], method="linear")
        assert d["wheelsets"][0]["angle_of_attack"] == pytest.approx(r.wheelsets[0].angle_of_attack, rel=1e-9)
    assert len({d["wheelsets"][0]["angle_of_attack"] for d in data}) == 3
    rows = list(csv.DictReader(open(out_dir / "curving.csv", encoding="utf-8")))
    assert [float(r["kox"]) for r in rows] == [64e3, 256e3, 1e6]
    code, out, err = _run(capsys, "--radius", "500m", "--speed", "20", "--vary", "kxx", "1", "--out", str(out_dir))
    assert code == 2 and "--vary: model 'coach17' has no parameter 'kxx'" in err
    # the study machinery's checks: a value 256 times below the preset is warned about, in the output's notes too
    code, out, err = _run(capsys, "--radius", "500m", "--cant", "100mm", "--cant-deficiency", "50mm", "--method",
                          "linear", "--vary", "kox", "1kN/m", "--out", str(tmp_path / "far"))  # fmt: skip
    warning = "--vary of kox = 1000 is 0.00391 times its preset value 256000"
    assert code == 0 and f"railhunt: warning: {warning}" in err
    assert any(warning in n for n in json.loads((tmp_path / "far" / "curving.json").read_text())["notes"])
    code, out, err = _run(capsys, "--radius", "500m", "--speed", "20", "--vary", "kox", "1e-3kN/m", "--out",
                          str(tmp_path / "refused"))  # fmt: skip
    assert code == 2 and err.startswith("railhunt: error: ") and "kox" in err and err.count("\n") == 1
