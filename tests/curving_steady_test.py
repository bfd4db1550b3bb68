"""Steady-state curving: closed forms derived by hand, force balance, the derived curving terms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import STOPS

import railhunt
from railhunt.curving import (
    balance_speed,
    cant_deficiency,
    curving_terms,
    lateral_acceleration,
    speed_for_cant_deficiency,
    steady_curving,
)
from railhunt.curving.track import GRAVITY
from railhunt.nonlinear.vehicle import vehicle


@pytest.fixture(scope="module")
def wheelset():
    return railhunt.load_model("wheelset")


@pytest.fixture(scope="module")
def coach():
    m = railhunt.load_model("coach17")
    return m, m.parameters()


def _wheelset_params(model, **values):
    # chis = 0: no spin moment, so the yaw balance is the longitudinal creep alone (the textbook wheelset)
    return model.parameters().replace(chis=0.0, **values)


@pytest.mark.parametrize("method", ["linear", "nonlinear"])
def test_free_wheelset_settles_on_its_pure_rolling_line(wheelset, method):
    # no suspension: the yaw balance -2 f11 e (e kappa + gamma y / r0) = 0 gives y = -e r0 / (gamma R)
    # (outwards: -y in a left-hand curve); the lateral one 2 f22 psi - c_g y - m a = 0 gives psi
    p = _wheelset_params(wheelset, ky=0.0, kpsi=0.0)
    R, v = 800.0, 20.0
    veh = vehicle(wheelset, p, creep="linear", flange="off")
    r = steady_curving(wheelset, p, R, 0.0, v, method=method, vehicle=veh)
    e, r0, gamma, Q, chi, m = (float(p[k]) for k in ("e", "r0", "gamma", "Q", "chi", "mo"))
    cg = 2 * Q * gamma / e
    y = -e * r0 / (gamma * R)
    psi = (m * v**2 / R + cg * y) / (2 * chi * Q)
    (w,) = r.wheelsets
    assert w.lateral_shift == pytest.approx(y, rel=1e-6)
    assert w.angle_of_attack == pytest.approx(psi, rel=1e-6)
    # pure rolling: no longitudinal creepage on either wheel
    assert abs(w.left["creepage_x"]) < 1e-9 and abs(w.right["creepage_x"]) < 1e-9


def test_wheelset_with_yaw_stiffness_closed_form(wheelset):
    # a wheelset on a yaw spring k_psi and a lateral spring k_y to a frame that follows the track:
    #   yaw:     -2 f11 e (e kappa + gamma y / r0) - k_psi psi = 0
    #   lateral:  2 f22 psi - (c_g + k_y) y - m a = 0
    # so y = -(2 f11 e^2 kappa + k_psi m a / (2 f22)) / (2 f11 e gamma / r0 + k_psi (c_g + k_y) / (2 f22))
    p = _wheelset_params(wheelset)
    R, cant, v = 500.0, 0.1, 25.0
    r = steady_curving(wheelset, p, R, cant, v, method="linear")
    e, r0, gamma, Q, chi, m = (float(p[k]) for k in ("e", "r0", "gamma", "Q", "chi", "mo"))
    ky, kpsi = float(p["ky"]), float(p["kpsi"])
    f = chi * Q
    cg = 2 * Q * gamma / e
    theta = math.asin(cant / 1.5)
    a = v**2 / R * math.cos(theta) - GRAVITY * math.sin(theta)
    y = -(2 * f * e**2 / R + kpsi * m * a / (2 * f)) / (2 * f * e * gamma / r0 + kpsi * (cg + ky) / (2 * f))
    psi = ((cg + ky) * y + m * a) / (2 * f)
    (w,) = r.wheelsets
    assert w.lateral_shift == pytest.approx(y, rel=1e-9)
    assert w.angle_of_attack == pytest.approx(psi, rel=1e-9)
    # the yaw spring keeps it off the pure-rolling line (which is further out)
    assert abs(y) < e * r0 / (gamma * R)


def test_right_hand_curve_mirrors_the_left(wheelset):
    p = _wheelset_params(wheelset)
    left = steady_curving(wheelset, p, 500.0, 0.1, 25.0, method="linear")
    right = steady_curving(wheelset, p, -500.0, 0.1, 25.0, method="linear")
    assert right.wheelsets[0].lateral_shift == pytest.approx(-left.wheelsets[0].lateral_shift, rel=1e-12)
    assert right.wheelsets[0].angle_of_attack == pytest.approx(-left.wheelsets[0].angle_of_attack, rel=1e-12)
    assert right.wheelsets[0].sum_Y == pytest.approx(left.wheelsets[0].sum_Y, rel=1e-9)
    assert right.wheelsets[0].right["Y"] == pytest.approx(left.wheelsets[0].left["Y"], rel=1e-9)


@pytest.mark.parametrize("method", ["linear", "nonlinear"])
def test_vehicle_balance_sum_Y_is_mass_times_uncompensated_acceleration(coach, method):
    m, p = coach
    R, cant = 600.0, 0.15
    v = speed_for_cant_deficiency(R, cant, 0.1)
    r = steady_curving(m, p, R, cant, v, method=method)
    mass = float(p["mc"] + 2 * p["mb"] + 4 * p["mo"])  # the bodies' masses, from the parameters
    a = lateral_acceleration(R, cant, v)
    total = sum(w.sum_Y for w in r.wheelsets)
    # the nonlinear balance is exact; the linear solution's forces, evaluated with the nonlinear conical
    # forces, differ by second-order terms (the normal forces' products of small angles)
    assert total == pytest.approx(mass * a, rel=1e-9 if method == "nonlinear" else 1e-4)
    assert r.mass == pytest.approx(mass)
    # the wheel loads carry the axle loads the model declares (8 Q for coach17's 51.25 kN; the paper
    # takes g = 10 m/s^2, so 8 Q is 2 % above m g)
    loads = sum(w.left["Q"] + w.right["Q"] for w in r.wheelsets)
    assert loads == pytest.approx(8 * float(p["Q"]), rel=1e-9)
    assert loads == pytest.approx(mass * GRAVITY, rel=0.025)
    # the outer wheel (right, in a left-hand curve) is loaded, the inner one relieved
    assert all(w.right["Q"] > w.left["Q"] for w in r.wheelsets)


def test_at_the_balance_speed_the_track_shift_forces_cancel(coach):
    m, p = coach
    R, cant = 600.0, 0.15
    v = balance_speed(R, cant)
    assert lateral_acceleration(R, cant, v) == pytest.approx(0.0, abs=1e-12)
    r = steady_curving(m, p, R, cant, v)
    assert abs(sum(w.sum_Y for w in r.wheelsets)) < 1e-6 * float(p["Q"])
    assert cant_deficiency(R, cant, v) == pytest.approx(1.5 * (math.tan(math.asin(0.1)) - 0.1), rel=1e-9)


def test_free_wheelset_at_balance_has_no_guiding_force(wheelset):
    p = _wheelset_params(wheelset, ky=0.0, kpsi=0.0)
    R, cant = 800.0, 0.12
    r = steady_curving(wheelset, p, R, cant, balance_speed(R, cant), method="linear")
    assert abs(r.wheelsets[0].sum_Y) < 1e-6 * float(p["Q"])
    # no lateral acceleration: 2 f22 psi = c_g y
    w, cg = r.wheelsets[0], 2 * float(p["Q"]) * float(p["gamma"]) / float(p["e"])
    assert w.angle_of_attack == pytest.approx(cg * w.lateral_shift / (2 * float(p["chi"]) * float(p["Q"])), rel=1e-9)


def test_linear_and_nonlinear_agree_in_a_large_radius(coach):
    m, p = coach
    # Shen-Hedrick-Elkins saturates by about a third of F / (mu N): in 10 km at 0.09 m/s^2, below 1 %
    R, cant, v = 10000.0, 0.0, 30.0
    lin = steady_curving(m, p, R, cant, v, method="linear")
    veh = vehicle(m, p, creep="she", flange="spring")
    non = steady_curving(m, p, R, cant, v, vehicle=veh)
    for a, b in zip(lin.wheelsets, non.wheelsets):
        assert b.lateral_shift == pytest.approx(a.lateral_shift, rel=0.01)
        assert b.angle_of_attack == pytest.approx(a.angle_of_attack, rel=0.01, abs=1e-6)
        assert b.sum_Y == pytest.approx(a.sum_Y, rel=0.01)
    assert np.abs(non.q - lin.q).max() < 0.01 * np.abs(lin.q).max()


@pytest.mark.parametrize("name", ["coach17", "wheelset_gyro", "bogie_kalker"])
def test_nonlinear_balance_with_linear_forces_is_the_linear_solve(name):
    """Conical wheels, linear creep, no flange: the nonlinear balance F_wr - K_S(v) q + F_curve = 0 is the
    linear system's K(v) q = F, so both methods give the same q (K_S(v) = K(v) - K_c, the split the vehicle
    makes; wheelset_gyro has speed terms, bogie_kalker Kalker's law with its spin and gravitational terms, whose
    contact-angle terms are nonlinear beyond first order: 1e-6 of q at shifts of a millimetre)."""
    m = railhunt.load_model(name)
    p = m.parameters()
    veh = vehicle(m, p, creep="linear", flange="off")
    R, v = 3000.0, 25.0
    lin = steady_curving(m, p, R, 0.0, v, method="linear")
    non = steady_curving(m, p, R, 0.0, v, vehicle=veh)
    np.testing.assert_allclose(non.q, lin.q, rtol=0, atol=1e-6 * np.abs(lin.q).max())
    assert non.residual < 1e-6 * float(np.max(veh.wheelrail.Q))


def test_derived_body_positions_and_suspension_force(coach):
    # the track offsets come from a rigid yaw of the vehicle in derivation/curving.py: the bogies at +-l,
    # the wheelsets at +-l +-a, the car body at the centre
    m, p = coach
    t = curving_terms(m, p)
    c = list(m.coordinates)
    l, a = float(p["l"]), float(p["a"])
    assert t.offsets[c.index("psic")] == 0.0
    assert t.offsets[c.index("psib1")] == pytest.approx(l)
    assert t.offsets[c.index("psib2")] == pytest.approx(-l)
    assert t.offsets[c.index("yb1")] == pytest.approx(l**2 / 2)
    xs = [l + a, l - a, -l + a, -l - a]
    for i, x in enumerate(xs, start=1):
        assert t.offsets[c.index(f"psi{i}")] == pytest.approx(x)
    # a wheelset aligned with the track at x is yawed by a / R against its bogie: the primary yaw
    # stiffness 2 kox do^2 turns it back, -2 kox do^2 (x - l) per unit curvature
    k = 2 * float(p["kox"]) * float(p["do"]) ** 2
    assert t.suspension[c.index("psi1")] == pytest.approx(-k * a)
    assert t.suspension[c.index("psi2")] == pytest.approx(k * a)
    # internal forces: no net lateral force and no net yaw moment about the centre
    lateral = [i for i, q in enumerate(c) if m.module.COORDINATE_MOTIONS[i] == "lateral"]
    yaw = [i for i, q in enumerate(c) if m.module.COORDINATE_MOTIONS[i] == "yaw"]
    xpos = {i: t.offsets[j] for i, j in zip(lateral, yaw)}
    scale = np.abs(t.suspension).max()
    assert abs(t.suspension[lateral].sum()) < 1e-9 * scale
    moment = t.suspension[yaw].sum() + sum(xpos[i] * t.suspension[i] for i in lateral)
    assert abs(moment) < 1e-9 * scale * l
    # the lateral inertia is each body's mass on its lateral row
    assert t.inertia[c.index("yc")] == pytest.approx(float(p["mc"]))
    assert t.inertia[c.index("y3")] == pytest.approx(float(p["mo"]))


def test_profile_contact_balance_and_flange_contact_in_a_tight_curve(coach):
    # S1002 on 60E1 (a contact table, two-point geometry in the flange): the balance holds exactly, the
    # leading wheelset runs against the outer (right) flange and is under-radial (its front outwards)
    from railhunt.contact.geometry import contact_table

    m, p = coach
    veh = vehicle(m, p, contact=contact_table("S1002", "60E1", radius=0.46), creep="she", flange="geometry")
    R, cant = 150.0, 0.0
    v = speed_for_cant_deficiency(R, cant, 0.3)
    r = steady_curving(m, p, R, cant, v, vehicle=veh)
    mass = float(p["mc"] + 2 * p["mb"] + 4 * p["mo"])
    assert sum(w.sum_Y for w in r.wheelsets) == pytest.approx(mass * lateral_acceleration(R, cant, v), rel=1e-6)
    # a saturating law meets the wheelset's vertical balance up to its last normal-force step (wheelrail.py):
    # 1e-3 with the coefficients held centred, 6e-3 since they follow the contact point (issue 22 item 1: the
    # flange's creep forces change more between the step's two evaluations of the law)
    assert sum(w.left["Q"] + w.right["Q"] for w in r.wheelsets) == pytest.approx(8 * float(p["Q"]), rel=1e-2)
    lead = r.wheelsets[0]
    assert lead.right["flange_contact"] and not lead.left["flange_contact"]
    assert lead.angle_of_attack < 0 and lead.right["Y"] > 0
    assert lead.right["Y_Q"] == max(max(w.left["Y_Q"], w.right["Y_Q"]) for w in r.wheelsets)


def test_growth_rate_in_a_huge_radius_is_the_linear_models(coach):
    # two independent methods: the Jacobian of the nonlinear (conical, linear-creep) vehicle at the curved
    # equilibrium, and the eigenvalues of the generated linear model's A(v) on straight track
    m, p = coach
    for v in (20.0, 40.0):
        r = steady_curving(m, p, 1e6, 0.0, v, method="linear")
        A = m.system(p).state_matrix(v)
        assert r.growth_rate == pytest.approx(float(np.max(np.linalg.eigvals(A).real)), rel=1e-3, abs=1e-3)
    assert r.to_dict()["stable"] == (r.growth_rate < 0)


@pytest.fixture(scope="module")
def stops(tmp_path_factory):
    """coach17 with lateral bump stops in its central suspension, derived from a model file."""
    from derivation.generate import derive_file

    folder = tmp_path_factory.mktemp("stops")
    source = folder / "coach17_stops.py"
    source.write_text(STOPS, encoding="utf-8")
    derive_file(source, folder / "out")
    return railhunt.load_model(folder / "out" / "coach17_stops.py")


@pytest.mark.slow
def test_a_bump_stop_holds_the_curving_stroke_at_its_clearance(coach, stops):
    """The nonlinear suspension laws take part in the balance, at the strokes of q + kappa offsets (the
    coordinates relative to the tangent at the vehicle's centre, as the linear elements' G_0 = -K_S offsets):
    a stop never reached leaves coach17's equilibrium as it is; a rigid one (1 GN/m) holds the body-bogie
    lateral stroke y_c +- l psi_c + h_cc phi_c - y_b + h_cb phi_b at its clearance; an internal force, it leaves
    the vehicle's sum Y = m a_q unchanged."""
    m = stops
    plain, plain_p = coach
    R, v = 600.0, 25.0
    free = steady_curving(plain, plain_p, R, 0.0, v, vehicle=vehicle(plain, plain_p, creep="linear", flange="off"))
    idx = m.coordinates.index
    for clearance, stiffness in ((1.0, 1e6), (0.005, 1e9)):
        p = m.parameters().replace(c_stop=clearance, k_stop=stiffness)
        r = steady_curving(m, p, R, 0.0, v, vehicle=vehicle(m, p, creep="linear", flange="off"))
        q = r.q + curving_terms(m, p).offsets / R
        strokes = [
            q[idx("yc")] + sign * p["l"] * q[idx("psic")] + p["hcc"] * q[idx("phic")] - q[idx(f"yb{j}")]
            + p["hcb"] * q[idx(f"phib{j}")]
            for j, sign in ((1, 1.0), (2, -1.0))
        ]  # fmt: skip
        assert sum(w.sum_Y for w in r.wheelsets) == pytest.approx(sum(w.sum_Y for w in free.wheelsets), rel=1e-9)
        if clearance == 1.0:
            np.testing.assert_allclose(r.q, free.q, rtol=0, atol=1e-12)
            assert all(-0.08 < s < -0.04 for s in strokes)  # what the stop is then to hold at 5 mm
        else:
            assert all(0 <= -s - clearance < 2e-5 for s in strokes), strokes


@pytest.mark.slow
def test_the_transient_equations_rest_at_the_steady_balance_with_a_bump_stop(stops, monkeypatch):
    """In the circular curve the transient run's equations (railhunt.curving.transient) vanish at the steady
    equilibrium, with the stop engaged (0.1 mm into it): the two implementations of the suspension laws in a
    curve agree (the run's right-hand side is taken from the integrator's call)."""
    import railhunt.nonlinear.rosenbrock as ros
    from railhunt.curving import designed_track, speed_for_cant_deficiency
    from railhunt.curving.transient import transient_curving

    m = stops
    p = m.parameters().replace(c_stop=0.01, k_stop=1e7)
    veh = vehicle(m, p, creep="she", flange="spring")
    R, cant = 600.0, 0.05
    v = speed_for_cant_deficiency(R, cant, 0.05)
    steady = steady_curving(m, p, R, cant, v, vehicle=veh)
    q = steady.q + curving_terms(m, p).offsets / R
    stroke = q[m.coordinates.index("yc")] + p["l"] * q[m.coordinates.index("psic")] - q[m.coordinates.index("yb1")]
    stroke += p["hcc"] * q[m.coordinates.index("phic")] + p["hcb"] * q[m.coordinates.index("phib1")]
    assert -0.0102 < stroke < -0.01  # in the stop
    seen = {}

    def capture(rhs, linearise, t_end, x0, t, **options):
        seen["rhs"], seen["linearise"] = rhs, linearise
        return np.zeros((t.size, x0.size)), {}

    monkeypatch.setattr(ros, "rosenbrock", capture)
    track = designed_track(R, cant, 40.0, curve_length=200.0, straight=30.0)
    transient_curving(veh, track, v, dt=1.0, end=30.0 + 40.0 + 100.0)
    n = veh.n
    x = np.concatenate([steady.q, np.zeros(n)])
    tt = (30.0 + 40.0 + 60.0) / v  # every body in the circular curve
    scale = float(np.max(veh.wheelrail.Q))
    for f in (seen["rhs"](tt, x), seen["linearise"](tt, x)[0]):
        assert np.abs(f[:n]).max() < 1e-12
        assert np.abs(veh.M @ f[n:]).max() < 1e-5 * scale
