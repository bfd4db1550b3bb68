"""railhunt contact / conicity / critical-speed --contact: JSON interfaces, ranges, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from railhunt.cli import main
from railhunt.commands.contact import parse_range
from railhunt.errors import RailhuntError

E1 = str(Path(__file__).parent / "data" / "en15302" / "E1_delta_r.csv")
PAIR = ["--wheel", "S1002", "--rail", "60E1", "--inclination", "1/40", "--gauge", "1.435m", "--flange-back", "1360mm"]


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_contact_json_and_files(capsys, tmp_path):
    code, out, _ = run(
        capsys, "contact", *PAIR, "--y-max", "3mm", "--step", "0.5mm", "--json", "--out", str(tmp_path / "c")
    )
    assert code == 0
    d = json.loads(out)
    for key in ("y", "delta_r", "contact_angle_left", "contact_angle_right", "roll", "rolling_radius_left",
                "rolling_radius_right", "two_point_contact"):  # fmt: skip
        assert key in d
    assert d["y"][0] == pytest.approx(-0.003) and len(d["y"]) == 13
    assert np.allclose(np.array(d["rolling_radius_left"]) - d["rolling_radius_right"], d["delta_r"])
    assert {p.name for p in (tmp_path / "c").iterdir()} >= {
        "contact.csv",
        "contact.json",
        "contact.png",
        "profiles.png",
    }


def test_conicity_from_a_table_and_from_profiles(capsys):
    code, out, _ = run(capsys, "conicity", "--delta-r", E1, "--amplitudes", "1mm:6mm:0.5mm", "--json")
    d = json.loads(out)
    assert code == 0 and len(d["amplitude"]) == 11 and d["amplitude"][-1] == pytest.approx(0.006)
    assert d["conicity_3mm"] == pytest.approx(0.188, abs=0.005)  # EN 15302 Annex E, case E1
    code, out, _ = run(
        capsys, "conicity", *PAIR, "--amplitudes", "0.002:0.004:0.001", "--json", "--method", "regression"
    )
    assert code == 0 and json.loads(out)["method"] == "regression"


def test_critical_speed_with_contact_equals_set_gamma(capsys):
    code, out, _ = run(capsys, "critical-speed", "--contact", "S1002/60E1", "--amplitude", "3mm", "--json")
    a = json.loads(out)
    code2, out2, _ = run(capsys, "critical-speed", "--set", f"gamma={a['parameters']['gamma']!r}", "--json")
    assert code == code2 == 0
    assert a["critical_speed"] == pytest.approx(json.loads(out2)["critical_speed"], rel=1e-12)
    assert a["parameters"]["gamma"] != 0.14


def test_ranges():
    assert np.allclose(parse_range("1mm:6mm:0.5mm"), np.arange(2, 13) * 0.5e-3)
    assert np.allclose(parse_range("0.001:0.0025:0.001"), [0.001, 0.002, 0.0025])  # STOP is always included
    with pytest.raises(RailhuntError, match="START:STOP:STEP"):
        parse_range("1mm:6mm")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["contact", "--wheel", "S1002", "--gauge", "1.6m"], "do not overlap"),
        (["contact", "--wheel", "S1002", "--flange-back", "1.1m"], "do not overlap"),
        (["contact", "--wheel", "S1001"], "unknown wheel profile 'S1001'; did you mean 'S1002'?; known: S1002"),
        (["contact", "--wheel", "S1002", "--rail", "61E1"], "unknown rail profile '61E1'"),
        (["conicity", "--delta-r", E1, "--amplitudes", "1mm:9mm:1mm"], "amplitude 7 mm is outside the Delta r table"),
        (["critical-speed", "--contact", "S1002-60E1"], "--contact: write WHEEL/RAIL"),
        (["contact", "--wheel", "S1002", "--inclination", "steep"], "inclination: cannot read 'steep'"),
    ],
)
def test_bad_input_one_line(capsys, tmp_path, argv, message):
    code, _, err = (
        run(capsys, *argv, "--out", str(tmp_path / "o")) if argv[0] != "critical-speed" else run(capsys, *argv)
    )
    assert code == 2 and message in err and err.count("\n") == 1
    assert not (tmp_path / "o").exists()  # nothing half-written


def test_bad_csv_inputs(capsys, tmp_path):
    nan = tmp_path / "nan.csv"
    nan.write_text("y,delta_r\n-0.001,-0.0002\n0,nan\n0.001,0.0002\n0.002,0.0004\n0.003,0.0006\n")
    code, _, err = run(capsys, "conicity", "--delta-r", str(nan))
    assert code == 2 and "row 3 has a NaN" in err
    flat = tmp_path / "flat.csv"
    flat.write_text("y,delta_r\n" + "".join(f"{y / 1000},{0.001 + y / 1e4}\n" for y in range(-5, 6)))
    code, _, err = run(capsys, "conicity", "--delta-r", str(flat))
    assert code == 2 and "no zero crossing" in err
    wheel = tmp_path / "w.csv"
    wheel.write_text("y,z\n" + "".join(f"{y / 100},{0.0}\n" for y in (-5, -4, -3, -4, -2, -1, 0, 1)))
    code, _, err = run(capsys, "contact", "--wheel", str(wheel))
    assert code == 2 and "not strictly monotonic" in err


def test_quasi_linear_command(capsys, tmp_path):
    code, out, _ = run(capsys, "quasi-linear", "--contact", "S1002/60E1", "--amplitudes", "2mm:3mm:1mm", "--json",
                       "--out", str(tmp_path / "q"))  # fmt: skip
    d = json.loads(out)
    assert code == 0 and d["amplitude"] == pytest.approx([0.002, 0.003]) and d["conicity"][1] < d["conicity"][0]
    code, out2, _ = run(capsys, "critical-speed", "--contact", "S1002/60E1", "--amplitude", "3mm", "--json")
    # quasi-linear takes the exact search, critical-speed the march: the same crossing to rounding, which for a
    # crossing speed is ~1e-11 relative (Re lambda to ~1e-13 |lambda|, over a slope of ~0.02 1/s per m/s)
    assert d["critical_speed"][1] == pytest.approx(json.loads(out2)["critical_speed"], rel=1e-10)
    assert (tmp_path / "q" / "quasilinear.png").exists()


def test_contact_gravity_option(capsys):
    code, out, _ = run(capsys, "critical-speed", "--contact", "S1002/60E1", "--contact-gravity", "--json")
    p = json.loads(out)["parameters"]
    assert code == 0 and p["cg"] > 20 * 2 * p["Q"] * p["gamma"] / p["e"]  # contact angles change fast on S1002/60E1
