"""Nonlinear suspension laws in model files: each linearises to its linear element, a bump stop keeps the
energy of an undamped system, and laws outside their physical range are refused when the model is derived."""

from __future__ import annotations

import importlib.util
import sys

import numpy as np
import pytest
import sympy as sp
from conftest import STOPS
from scipy.integrate import solve_ivp

from derivation.codegen import render_module
from derivation.errors import ModelError
from derivation.lagrange import derive
from derivation.spec import Model
from derivation.validate import validate_model

DEFAULTS = {
    "m1": 400.0,
    "m2": 250.0,
    "k1": 8e4,
    "k2": 5e4,
    "rho1": 2e3,
    "rho2": 1.5e3,
    "c": 0.01,
    "kb": 1e6,
    "F0": 600.0,
    "r2": 300.0,
    "Ff": 150.0,
    "vf": 0.002,
}


def _module(model: Model, tmp_path):
    """The generated module of ``model``, written into ``tmp_path`` and imported."""
    validate_model(model)
    eom = derive(model)
    path = tmp_path / f"{model.name}.py"
    path.write_text(render_module(eom, f"{model.name}_model.py", "0" * 64), encoding="utf-8")
    spec = importlib.util.spec_from_file_location(f"suspension_test_{model.name}", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return eom, module


def _two_masses(name: str, *, damped: bool = True) -> tuple[Model, dict]:
    """Mass 1 on the ground through spring k1 (and damper rho1), mass 2 on mass 1 through k2 (rho2)."""
    m = Model(name, "two masses in a row")
    s = {}
    for key in DEFAULTS:
        s[key] = m.parameter(key, "SI", key, "test", DEFAULTS[key])
    y1 = m.coordinate("y1", "y_1", "m", "mass 1", "lateral", s["m1"])
    y2 = m.coordinate("y2", "y_2", "m", "mass 2", "lateral", s["m2"])
    m.spring(s["k1"], y1, count=1, label="ground")
    m.spring(s["k2"], y2 - y1, count=1, label="coupling")
    if damped:
        m.damper(s["rho1"], y1, count=1, label="ground")
        m.damper(s["rho2"], y2 - y1, count=1, label="coupling")
    return m, s


TABLE_S = (-0.02, -0.01, 0.0, 0.01, 0.03)
TABLE_F = (-3600.0, -800.0, 0.0, 800.0, 4000.0)  # slopes at 0: 8e4 N/m, the spring k1


def _all_laws(tmp_path):
    m, s = _two_masses("all_laws")
    m.bump_stop("coupling", clearance=s["c"], stiffness=s["kb"])
    m.blowoff_damper("coupling", force=s["F0"], rate=s["r2"])
    m.dry_friction("ground", force=s["Ff"], velocity=s["vf"])
    m.force_table("ground", TABLE_S, TABLE_F)
    return _module(m, tmp_path)


def _jacobian(fun, x, h=1e-7):
    return np.column_stack([(fun(x + h * e) - fun(x - h * e)) / (2 * h) for e in np.eye(len(x))])


def test_each_law_linearises_at_the_centre_to_the_linear_element(tmp_path):
    eom, mod = _all_laws(tmp_path)
    assert [law[0] for law in mod.SUSPENSION_LAWS] == ["bump stop", "blow-off damper", "dry friction", "force table"]
    mats = mod.matrices(DEFAULTS)
    # the friction's linearisation at rest, F0 / v0, is a damper of the ground stroke in the linear model
    Cg = DEFAULTS["rho1"] + DEFAULTS["Ff"] / DEFAULTS["vf"] + DEFAULTS["rho2"]
    np.testing.assert_allclose(mats.C0, [[Cg, -DEFAULTS["rho2"]], [-DEFAULTS["rho2"], DEFAULTS["rho2"]]], rtol=1e-14)

    def total(x):  # every generalized force but inertia: the linear elements and the laws
        q, qd = x[:2], x[2:]
        return -(mats.K @ q) - (mats.C0 @ qd) + mod.suspension_forces(DEFAULTS, q, qd)

    J = _jacobian(total, np.zeros(4), h=1e-8)
    np.testing.assert_allclose(J[:, :2], -mats.K, rtol=1e-6, atol=1e-6 * np.abs(mats.K).max())
    np.testing.assert_allclose(J[:, 2:], -mats.C0, rtol=1e-6, atol=1e-6 * np.abs(mats.C0).max())
    np.testing.assert_array_equal(mod.suspension_forces(DEFAULTS, np.zeros(2), np.zeros(2)), 0.0)


def test_beyond_the_linear_range_each_law_gives_its_hand_computed_force(tmp_path):
    _, mod = _all_laws(tmp_path)
    d = DEFAULTS

    def forces(q, qd):
        return mod.suspension_forces(d, np.array(q, dtype=float), np.array(qd, dtype=float))

    # bump stop: the coupling stroke y2 - y1 = c + 4 mm pushes the masses apart by kb * 4 mm
    F = forces([0.0, d["c"] + 0.004], [0.0, 0.0])
    np.testing.assert_allclose(F, [d["kb"] * 0.004, -d["kb"] * 0.004], rtol=1e-12)
    # blow-off: a stroke rate of 1 m/s is past the knee F0 / rho2 = 0.4 m/s: F = F0 + r2 (1 - 0.4), not rho2 * 1
    F = forces([0.0, 0.0], [0.0, 1.0])
    extra = d["F0"] + d["r2"] * (1.0 - d["F0"] / d["rho2"]) - d["rho2"]
    np.testing.assert_allclose(F, [extra, -extra], rtol=1e-12)
    # dry friction: at 0.02 m/s, tanh(10) F0 instead of the linear F0 / v0 * 0.02
    F = forces([0.0, 0.0], [0.02, 0.02])
    expected = -(d["Ff"] * np.tanh(0.02 / d["vf"]) - d["Ff"] / d["vf"] * 0.02)
    np.testing.assert_allclose(F, [expected, 0.0], rtol=1e-12, atol=1e-9)
    # force table: at y1 = 20 mm the table gives 800 + 1600 = 2400 N against the linear 1600 N; beyond, its end slope
    for y1, table in ((0.02, 2400.0), (0.05, 4000.0 + 160e3 * 0.02), (-0.03, -3600.0 - 280e3 * 0.01)):
        F = forces([y1, y1], [0.0, 0.0])
        np.testing.assert_allclose(F, [-(table - d["k1"] * y1), 0.0], rtol=1e-12)


@pytest.mark.slow
def test_a_bump_stop_keeps_the_energy_of_an_undamped_two_mass_system(tmp_path):
    m, s = _two_masses("bumped", damped=False)
    m.bump_stop("coupling", clearance=s["c"], stiffness=s["kb"], count=2)
    _, mod = _module(m, tmp_path)
    mats = mod.matrices(DEFAULTS)
    Minv = np.linalg.inv(mats.M)
    c, kb = DEFAULTS["c"], DEFAULTS["kb"]

    def rhs(t, x):
        q, qd = x[:2], x[2:]
        return np.concatenate([qd, Minv @ (-(mats.K @ q) + mod.suspension_forces(DEFAULTS, q, qd))])

    def energies(x):
        q, qd = x[:2], x[2:]
        linear = 0.5 * qd @ mats.M @ qd + 0.5 * q @ mats.K_V @ q
        gap = max(abs(q[1] - q[0]) - c, 0.0)
        return linear, linear + 2 * 0.5 * kb * gap**2

    x0 = np.array([0.0, 0.03, 0.0, 0.0])  # the coupling starts 20 mm into its stop
    sol = solve_ivp(rhs, (0.0, 3.0), x0, method="DOP853", rtol=1e-11, atol=1e-13, max_step=5e-4)
    assert sol.success
    strokes = sol.y[1] - sol.y[0]
    assert np.abs(strokes).max() > c + 0.01 and np.mean(np.abs(strokes) > c) > 0.05  # the stops are hit, often
    linear, total = np.array([energies(x) for x in sol.y.T]).T
    assert np.ptp(total) / total[0] < 1e-7
    assert np.ptp(linear) / total[0] > 0.1  # without the stop's energy the balance fails: the test can fail


@pytest.mark.parametrize(
    "declare, message",
    [
        (lambda m, s: m.bump_stop("coupling", clearance=-s["c"], stiffness=s["kb"]), "clearance must be positive"),
        (lambda m, s: m.bump_stop("coupling", clearance=s["c"], stiffness=-s["kb"]), "stiffness must be nonnegative"),
        (lambda m, s: m.dry_friction("axle", force=s["Ff"], velocity=s["vf"]), "no stroke has that label"),
        (lambda m, s: m.dry_friction("", force=s["Ff"], velocity=s["vf"]), "needs the label of a stroke"),
        (lambda m, s: m.dry_friction("ground", force=-s["Ff"], velocity=s["vf"]), "force must be positive"),
        (lambda m, s: m.dry_friction("ground", force=s["Ff"], velocity=0), "velocity must be positive"),
        (lambda m, s: m.blowoff_damper("spring only", force=s["F0"]), "has no damper"),
        (lambda m, s: m.blowoff_damper("coupling", force=s["F0"], rate=sp.Symbol("zz")), "undeclared symbol"),
        (lambda m, s: m.force_table("ground", (0.0, -0.01, 0.01), (0, -800, 800)), "strokes must increase"),
        (lambda m, s: m.force_table("ground", (-0.01, 0.0, 0.01), (800, 0, -800)), "force decreases"),
        (lambda m, s: m.force_table("ground", (-0.01, 0.0, 0.01), (-900, 0, 900)), "must equal the spring"),
        (lambda m, s: m.force_table("ground", (0.01, 0.02, 0.03), (800, 1600, 2400)), "s = 0 with F = 0"),
        (lambda m, s: m.bump_stop("coupling", clearance=s["c"], stiffness=s["kb"], count=0), "count must be"),
    ],
)
def test_a_law_outside_its_physical_range_is_refused_naming_it(declare, message):
    m, s = _two_masses("refused")
    y1 = m.symbol("y1")
    m.spring(s["k2"], 2 * y1, count=1, label="spring only")
    with pytest.raises(ModelError, match=message) as info:
        declare(m, s)
    text = str(info.value)
    assert "\n" not in text and "model 'refused'" in text
    assert any(label in text for label in ("'coupling'", "'ground'", "'axle'", "'spring only'", "label of a stroke"))


def test_derive_refuses_a_negative_clearance_in_one_line(tmp_path, capsys):
    from railhunt.cli import main

    source = tmp_path / "stops.py"
    source.write_text(
        "from derivation.spec import Model\n\n"
        "m = Model('stops', 'a mass with a bump stop')\n"
        "k = m.parameter('k', 'N/m', 'stiffness', 'test', 1e5)\n"
        "c = m.parameter('c', 'm', 'clearance', 'test', -0.01, constraint='real')\n"
        "y = m.coordinate('y', 'y', 'm', 'mass', 'lateral', m.parameter('mm', 'kg', 'mass', 'test', 100.0))\n"
        "m.spring(k, y, count=1, label='spring')\n"
        "m.bump_stop('spring', clearance=c, stiffness=k)\n\n\n"
        "def build():\n"
        "    return m\n",
        encoding="utf-8",
    )
    assert main(["derive", str(source), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("railhunt: error: ") and "bump stop on 'spring'" in err[0], err
    assert "clearance must be positive" in err[0]
    assert not (tmp_path / "out" / "stops.py").exists()


@pytest.mark.slow
def test_the_nonlinear_vehicle_adds_the_bump_stops_of_a_model_file(tmp_path):
    import railhunt
    from derivation.generate import derive_file
    from railhunt.nonlinear.vehicle import vehicle

    source = tmp_path / "coach17_stops.py"
    source.write_text(STOPS, encoding="utf-8")
    derive_file(source, tmp_path / "out")
    model = railhunt.load_model(tmp_path / "out" / "coach17_stops.py")
    plain = railhunt.load_model("coach17")
    assert [law[1] for law in model.module.SUSPENSION_LAWS] == ["central lateral, bogie 1", "central lateral, bogie 2"]
    params = model.parameters()
    veh = vehicle(model, params)
    ref = vehicle(plain, plain.parameters())
    n, v = veh.n, 30.0
    # the linear system is coach17's: the stops add nothing within their clearance
    for a, b in ((veh.M, ref.M), (veh.C_D, ref.C_D), (veh.K_V, ref.K_V)):
        np.testing.assert_array_equal(a, b)
    x = np.zeros(2 * n)
    iyb1 = model.coordinates.index("yb1")
    x[iyb1] = 0.05  # the bogie 50 mm off the body: 20 mm into its stop
    dx = veh.rhs(x, None, v) - ref.rhs(x, None, v)
    # the stroke y_c + l psi_c + h_cc phi_c - y_b1 + h_cb phi_b1 is -50 mm: f = k (s + c) = -20 kN per stop, and
    # Q = -2 f ds/dq pushes the bogie back and the body (its lateral, yaw and roll) the other way
    f = 1e6 * (-0.05 + 0.03)
    grad = {"yc": 1.0, "psic": params["l"], "phic": params["hcc"], "yb1": -1.0, "phib1": params["hcb"]}
    Q = np.zeros(n)
    for name, g in grad.items():
        Q[model.coordinates.index(name)] = -2 * f * g
    np.testing.assert_allclose(dx[n:], np.linalg.solve(veh.M, Q), rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(dx[:n], 0.0)
    f, J, _ = veh.linearise(x, None, v)
    np.testing.assert_allclose(f, veh.rhs(x, None, v), rtol=1e-12, atol=1e-12)
    _, J_ref, _ = ref.linearise(x, None, v)
    dJ = J - J_ref
    assert dJ[n + iyb1, iyb1] == pytest.approx(-2 * 1e6 / veh.M[iyb1, iyb1], rel=1e-5)
