"""Every subcommand that takes a wheel-rail contact takes a contact table too (issue 22, item 5)."""

from __future__ import annotations

import argparse

import pytest

from railhunt.cli import build_parser


def _subcommands(parser, path=()):
    """(path, parser) of every leaf subcommand of the CLI."""
    groups = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not groups:
        yield path, parser
    for group in groups:
        for name, sub in group.choices.items():
            yield from _subcommands(sub, (*path, name))


def _options(parser) -> set[str]:
    return {o for a in parser._actions for o in a.option_strings}


LEAVES = dict(_subcommands(build_parser()))
WITH_CONTACT = sorted(" ".join(k) for k, p in LEAVES.items() if {"--wheel", "--contact"} & _options(p))


def test_the_walk_finds_the_contact_commands():
    """The walk reaches nested subcommands and the commands known to take a contact."""
    assert {"critical-speed", "quasi-linear", "conicity", "nonlinear simulate", "nonlinear critical-speed",
            "nonlinear bifurcation", "curving", "contact"} <= set(WITH_CONTACT)  # fmt: skip
    assert "modes" not in WITH_CONTACT  # a command without a contact has no --wheel


@pytest.mark.parametrize("command", WITH_CONTACT)
def test_every_command_with_wheel_takes_a_contact_table(command):
    """A subcommand with ``--wheel`` (or the deprecated ``--contact``) also has ``--contact-table FILE.csv``."""
    assert "--contact-table" in _options(LEAVES[tuple(command.split())])


@pytest.mark.slow
def test_quasi_linear_takes_a_contact_table(tmp_path, capsys):
    """quasi-linear on the table `railhunt contact --out` wrote: each amplitude's conicity is EN 15302's of the
    table's Delta r, equal to the profiles' (the same Delta r), and its critical speed is coach17's linear one
    with that conicity set by hand (the table without G keeps the model's creep coefficients)."""
    import json

    import railhunt
    from railhunt.cli import main

    assert main(["contact", "--wheel", "S1002", "--rail", "60E1", "--out", str(tmp_path / "c")]) == 0
    table = tmp_path / "c" / "contact_table.csv"
    capsys.readouterr()
    amplitudes = ["--amplitudes", "2mm:4mm:1mm"]
    assert main(["quasi-linear", "--contact-table", str(table), *amplitudes, "--json"]) == 0
    from_table = json.loads(capsys.readouterr().out)
    assert main(["quasi-linear", "--wheel", "S1002", "--rail", "60E1", *amplitudes, "--json"]) == 0
    from_profiles = json.loads(capsys.readouterr().out)
    assert from_table["contact_table"] == str(table)
    assert from_table["conicity"] == pytest.approx(from_profiles["conicity"], rel=1e-6)
    model = railhunt.load_model("coach17")
    for gamma, speed in zip(from_table["conicity"], from_table["critical_speed"]):
        system = model.system(model.parameters(overrides={"gamma": gamma}))
        assert speed == pytest.approx(railhunt.critical_speed(system, "exact", 1.0, 150.0).speed, rel=1e-9)


def _write_table(path, names, columns):
    import numpy as np

    rows = np.column_stack(columns)
    path.write_text(",".join(names) + "\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in rows) + "\n")
    return path


def _read_csv(path):
    import numpy as np

    lines = path.read_text().splitlines()
    return lines[0].split(","), np.array([[float(x) for x in line.split(",")] for line in lines[1:]])


def _cone(tmp_path, gamma=0.15, r0=0.46, delta0=0.05, slope=4.0):
    """Cones of conicity gamma on knife edges: Delta r = 2 gamma y, the contact angles delta0 +- slope y."""
    import numpy as np

    y = np.linspace(-0.008, 0.008, 33)
    cols = [y, r0 + gamma * y, r0 - gamma * y, delta0 + slope * y, delta0 - slope * y]
    return _write_table(tmp_path / "cone.csv", ["y", "r_left", "r_right", "delta_left", "delta_right"], cols), cols


def _run(capsys, *argv):
    from railhunt.cli import main

    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_contact_reads_a_table_completes_it_and_reads_its_own_output_back(tmp_path, capsys):
    """A table of cones: the centred radii and angles are the cones', the EN 15302 conicity is gamma at every
    amplitude (Delta r = 2 gamma y), the roll is (r_l - r_r) / 2e; each column says where it came from;
    --out writes the five columns back (to the 10 digits of the file) with e_* and roll and no ellipse, and
    reading that output gives the same summary and the same file."""
    import json
    import math

    import numpy as np

    gamma, r0, e = 0.15, 0.46, 0.75
    path, cols = _cone(tmp_path, gamma, r0)
    code, out, err = _run(capsys, "contact", "--contact-table", path, "--half-gauge", f"{e}m", "--out", tmp_path / "a")
    assert code == 0, err
    assert "y, r_left, r_right, delta_left, delta_right (file)" in out
    assert "e_left, e_right (option: --half-gauge 0.75 m)" in out
    assert "roll (computed: (r_left - r_right) / (e_left + e_right))" in out
    assert f"r_left {r0:.6f} m, r_right {r0:.6f} m, delta_left {math.degrees(0.05):.3f} deg" in out
    assert out.count(f" {gamma:.4f}") == 6  # 1 to 6 mm
    names, written = _read_csv(tmp_path / "a" / "contact_table.csv")
    assert names == ["y", "r_left", "r_right", "delta_left", "delta_right", "e_left", "e_right", "roll"]
    np.testing.assert_allclose(written[:, :5], np.column_stack(cols), rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(written[:, 5:7], e, rtol=1e-12)
    np.testing.assert_allclose(written[:, 7], 2 * gamma * cols[0] / (2 * e), rtol=1e-9, atol=1e-15)
    code, again, err = _run(capsys, "contact", "--contact-table", tmp_path / "a" / "contact_table.csv",
                            "--out", tmp_path / "b")  # fmt: skip
    assert code == 0, err
    assert "y, r_left, r_right, delta_left, delta_right, e_left, e_right, roll (file)" in again
    summary = [line for line in out.splitlines() if not line.startswith(("contact table", "  ", "wrote"))]
    assert summary == [line for line in again.splitlines() if not line.startswith(("contact table", "  ", "wrote"))]
    assert (tmp_path / "b" / "contact_table.csv").read_text() == (tmp_path / "a" / "contact_table.csv").read_text()
    assert {p.name for p in (tmp_path / "b").iterdir()} >= {"contact_table.csv", "contact.json", "contact.png"}
    code, out, _ = _run(capsys, "contact", "--contact-table", tmp_path / "a" / "contact_table.csv", "--json")
    d = json.loads(out)
    assert d["conicity"]["3mm"] == pytest.approx(gamma, rel=1e-9)
    assert d["provenance"]["roll"] == "file" and "a_left" not in d["columns"]


def test_the_ellipse_columns_get_their_normal_force_and_coefficients(tmp_path, capsys):
    """Ellipse and Kalker's columns without n_*: n = Q / cos(delta) from --wheel-load, written out; with
    --shear-modulus the centred f11 = G a b c11, f22 = G a b c22, f23 = G (ab)^1.5 c23 (Kalker 1967)."""
    import math

    import numpy as np

    path, cols = _cone(tmp_path)
    names = ["y", "r_left", "r_right", "delta_left", "delta_right"]
    one = np.ones_like(cols[0])
    for side in ("left", "right"):
        names += [f"a_{side}", f"b_{side}", f"c11_{side}", f"c22_{side}", f"c23_{side}"]
        cols += [6e-3 * one, 4e-3 * one, 4.12 * one, 3.67 * one, 1.47 * one]
    path = _write_table(tmp_path / "k.csv", names, cols)
    Q, G = 60e3, 8e10
    argv = ["contact", "--contact-table", path, "--half-gauge", "0.75m", "--wheel-load", "60kN"]
    code, out, err = _run(capsys, *argv, "--shear-modulus", "80GPa", "--out", tmp_path / "k")
    assert code == 0, err
    assert "n_left, n_right (computed: Q / cos(delta), --wheel-load 60 kN)" in out
    ab = 6e-3 * 4e-3
    assert f"f11 {G * ab * 4.12 / 1e6:.4g} MN, f22 {G * ab * 3.67 / 1e6:.4g} MN" in out
    assert f"f23 {G * ab**1.5 * 1.47 / 1e3:.4g} kN m" in out
    header, written = _read_csv(tmp_path / "k" / "contact_table.csv")
    for side, delta in (("left", cols[3]), ("right", cols[4])):
        np.testing.assert_allclose(written[:, header.index(f"n_{side}")], Q / np.cos(delta), rtol=1e-9)
        assert math.isclose(written[0, header.index(f"c23_{side}")], 1.47)


@pytest.mark.parametrize(
    "extra, culprit",
    [
        (["--inclination", "1/20"], "--inclination: describes a wheel/rail pair"),
        (["--rail", "60E1"], "--rail: describes a wheel/rail pair"),
        (["--mirror-wheel"], "--mirror-wheel: describes a wheel/rail pair"),
        (["--y-max", "5mm"], "--y-max: describes a wheel/rail pair"),
        (["--shear-modulus", "80GPa"], "--shear-modulus: the contact table has no ellipse"),
        (["--half-gauge=-1m"], "--half-gauge -1 m is outside (0.15, 1.5] m"),
    ],
)
def test_options_of_the_profiles_are_refused_with_a_table(tmp_path, capsys, extra, culprit):
    path, _ = _cone(tmp_path)
    code, out, err = _run(capsys, "contact", "--contact-table", path, "--half-gauge", "0.75m", *extra)
    assert code == 2 and culprit in err and err.count("\n") == 1 and not out


@pytest.mark.parametrize(
    "argv, culprit",
    [
        (["contact"], "contact: give --wheel WHEEL (S1002 or a CSV file) or --contact-table FILE.csv"),
        (["contact", "--wheel", "S1002", "--half-gauge", "0.75m"], "--half-gauge: needs --contact-table"),
        (["contact", "--wheel", "S1002", "--shear-modulus", "80GPa"], "--shear-modulus: needs --contact-table"),
        (["contact", "--contact-table", "TABLE"], "the header has no e_left, e_right (the contact positions)"),
    ],
)
def test_a_table_or_the_profiles_each_with_their_own_options(tmp_path, capsys, argv, culprit):
    path, _ = _cone(tmp_path)
    code, out, err = _run(capsys, *[str(path) if a == "TABLE" else a for a in argv], "--out", tmp_path / "x")
    assert code == 2 and culprit in err and err.count("\n") == 1 and not out
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_the_profiles_table_read_back_gives_the_profiles_summary(tmp_path, capsys):
    """S1002/60E1 written by `railhunt contact --out` and read back: the same centred contact and EN 15302
    conicity as the profiles' own (the same Delta r to 10 digits)."""
    import json

    code, out, _ = _run(capsys, "contact", "--wheel", "S1002", "--rail", "60E1", "--json", "--out", tmp_path / "c")
    profiles = json.loads(out)
    code2, out, _ = _run(capsys, "contact", "--contact-table", tmp_path / "c" / "contact_table.csv", "--json")
    table = json.loads(out)
    assert code == code2 == 0
    assert all(v == "file" for k, v in table["provenance"].items() if k not in ("f11", "f22", "f23"))
    for key, value in profiles["centred"].items():
        assert table["centred"][key] == pytest.approx(value, rel=1e-9, abs=1e-12)
    for key, value in profiles["conicity"].items():
        assert table["conicity"][key] == pytest.approx(value, rel=1e-6)


@pytest.mark.parametrize(
    "extra, culprit",
    [
        (["--coefficients", "contact"], "--contact-table: --coefficients contact and --creep polach need --wheel"),
        (["--creep", "polach"], "--contact-table: --coefficients contact and --creep polach need --wheel"),
        (["--shear-modulus", "80GPa"], "--shear-modulus: the contact table has no ellipse and Kalker's columns"),
    ],
)
def test_the_nonlinear_commands_refuse_what_a_table_cannot_give(tmp_path, capsys, extra, culprit):
    path, _ = _cone(tmp_path)
    code, out, err = _run(capsys, "nonlinear", "simulate", "--speed", "20", "--contact-table", path, *extra,
                          "--out", tmp_path / "x")  # fmt: skip
    assert code == 2 and culprit in err and err.count("\n") == 1 and not out
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
@pytest.mark.parametrize("variation", ["constant", "point"])
def test_the_command_and_the_function_build_one_vehicle_from_a_table(tmp_path, capsys, variation):
    """nonlinear_vehicle of --contact-table FILE --shear-modulus G is vehicle(contact_table=FILE, shear_modulus=G)
    (the centred coefficients of the table, constant), and with the per-point variation its rhs is the profiles'
    Hertz-Kalker vehicle's (G = E / 2(1 + nu) of the profiles' steel); the notes name the coefficients' origin."""
    import argparse

    import numpy as np

    import railhunt
    from railhunt.commands.nonlinear import add_vehicle_options, nonlinear_vehicle
    from railhunt.contact.hertz import STEEL
    from railhunt.nonlinear.vehicle import vehicle

    G = STEEL["E"] / (2 * (1 + STEEL["nu"]))
    assert _run(capsys, "contact", "--wheel", "S1002", "--rail", "60E1", "--out", tmp_path / "c")[0] == 0
    path = tmp_path / "c" / "contact_table.csv"
    m = railhunt.load_model("coach17")
    p = m.parameters()
    parser = argparse.ArgumentParser()
    add_vehicle_options(parser)
    argv = ["--contact-table", str(path), "--shear-modulus", f"{G!r}Pa", "--coefficient-variation", variation]
    command = nonlinear_vehicle(parser.parse_args([*argv, "--creep", "linear", "--flange", "off"]), m, p)
    note = capsys.readouterr().err
    assert "f11, f22, f23 computed: G a b c11" in note and ("at y = 0, constant" in note) == (variation == "constant")
    if variation == "constant":
        function = vehicle(m, p, contact_table=path, shear_modulus=G, coefficient_variation="constant")
    else:
        args = parser.parse_args(["--wheel", "S1002", "--coefficients", "contact", "--creep", "linear", "--flange",
                                  "off"])  # fmt: skip
        function = nonlinear_vehicle(args, m, p)
    x = np.zeros(2 * command.n)
    x[m.coordinates.index("y1")] = 0.0043
    x[command.n + m.coordinates.index("psi1")] = 0.01
    np.testing.assert_allclose(command.rhs(x, None, 30.0), function.rhs(x, None, 30.0), rtol=1e-6, atol=1e-6)
