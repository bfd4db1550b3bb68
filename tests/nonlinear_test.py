"""Nonlinear wheel-rail forces and integration: linearisation, linear limit, saturation."""

from __future__ import annotations

import numpy as np
import pytest

import railhunt
from railhunt.errors import RailhuntError
from railhunt.nonlinear import creep
from railhunt.nonlinear.simulate import simulate as nonlinear_simulate
from railhunt.nonlinear.vehicle import vehicle
from railhunt.response.timeresp import simulate as linear_simulate
from railhunt.response.track import SineTrack


def wheelsets(model):
    """Wheelset metadata written by hand (the generated metadata may not exist yet)."""
    if model.name == "wheelset":
        return [
            dict(
                name="wheelset",
                lateral="y",
                yaw="psi",
                input="eta",
                wheel_load="Q",
                half_gauge="e",
                rolling_radius="r0",
            )
        ]
    return [
        dict(
            name=f"wheelset {i}",
            lateral=f"y{i}",
            yaw=f"psi{i}",
            input=f"eta{i}",
            wheel_load="Q",
            half_gauge="e",
            rolling_radius="r0",
        )
        for i in range(1, 5)
    ]


@pytest.fixture(scope="module")
def coach():
    m = railhunt.load_model("coach17")
    return m, m.parameters()


@pytest.mark.parametrize("speed", [15.0, 40.0])
def test_linearisation_is_the_linear_creep_model(coach, speed):
    """d(wheel-rail forces)/d(q, q', eta) at the centre = K - K_V, C0 + C1/v - C_D and B (finite differences)."""
    m, p = coach
    s = m.system(p)
    veh = vehicle(m, p, wheelsets=wheelsets(m), creep="she", friction=0.3)
    n, h = s.n, 1e-9  # SHE bends by |F|/(3 mu N): keep the step small
    x0, eta0 = np.zeros(2 * n), np.zeros(len(m.inputs))
    F = veh.wheelrail.generalized
    dq = np.array([(F(h * e, 0 * e, eta0, speed) - F(-h * e, 0 * e, eta0, speed)) / (2 * h) for e in np.eye(n)]).T
    dqd = np.array([(F(0 * e, h * e, eta0, speed) - F(0 * e, -h * e, eta0, speed)) / (2 * h) for e in np.eye(n)]).T
    deta = np.array(
        [(F(x0[:n], x0[n:], h * e, speed) - F(x0[:n], x0[n:], -h * e, speed)) / (2 * h) for e in np.eye(len(eta0))]
    ).T
    scale = np.abs(s.K - s.K_V).max()
    assert np.abs(-dq - (s.K - s.K_V)).max() < 1e-6 * scale
    C = s.C0 + s.C1 / speed
    assert np.abs(-dqd - (C - s.C0)).max() < 1e-6 * np.abs(C - s.C0).max()
    assert np.abs(deta - s.B).max() < 1e-6 * np.abs(s.B).max()
    # the structured Jacobian of the integrator is the linear state matrix there
    J = veh.jacobian(x0, eta0, speed, h=1e-8)
    A = s.state_matrix(speed)
    assert np.abs(J - A).max() < 1e-5 * np.abs(A).max()


@pytest.mark.parametrize("method, rtol", [("ROS34PW2", 1e-8), ("LSODA", 1e-10)])
def test_conical_kalker_linear_equals_linear_simulate(coach, method, rtol):
    """No saturation, conical wheels, no flange: the nonlinear run is the linear response (1e-6 of the peak).

    With the default ROS34PW2 (its time derivative of the track input by forward difference) and a
    solve_ivp method; measured 6e-8 (ROS34PW2 at rtol 1e-8, 4700 steps) and 1.3e-8 (LSODA).
    """
    m, p = coach
    track = SineTrack(0.005, 20.0)
    lin = linear_simulate(m, p, 20.0, track, duration=2.0)
    veh = vehicle(m, p, wheelsets=wheelsets(m), creep="linear", flange="off")
    r = nonlinear_simulate(veh, 20.0, track, 2.0, method=method, rtol=rtol, atol=rtol * 1e-3)
    assert r.settings["method"] == method
    assert np.abs(r.q - lin.q).max() < 1e-6 * np.abs(lin.q).max()
    assert np.abs(r.qdd - lin.qdd).max() < 1e-5 * np.abs(lin.qdd).max()


def test_creep_force_never_exceeds_friction_limit(coach):
    """Above the linear critical speed the cycle saturates: |creep force| <= mu N at every output step."""
    m, p = coach
    mu = 0.25
    for law in ("she", "polach"):
        veh = vehicle(m, p, wheelsets=wheelsets(m), creep=law, friction=mu, flange="spring")
        r = nonlinear_simulate(veh, 35.0, None, 1.5, disturb={"y1": 0.006})  # the default ROS34PW2
        w = r.wheelrail
        for side in ("left", "right"):
            ratio = w[f"creep_{side}"] / (mu * w[f"N_{side}"])
            assert ratio.max() <= 1 + 1e-9
        assert ratio.max() > 0.5  # the test saturates


@pytest.mark.parametrize("law", ["she", "polach"])
def test_laws_equal_kalker_below_saturation(law):
    """For creepages far below saturation the law is Kalker's (to first order), and tends to mu N beyond."""
    f = dict(f11=9.7e6, f22=8.5e6, f23=2e4, f33=0.0)
    N, mu = 5e4, 0.3
    rng = np.random.default_rng(1)
    xi = rng.uniform(-1, 1, (3, 50)) * np.array([[1e-7], [1e-7], [1e-6]])
    lin = creep.kalker_linear(*xi, N, **f)
    sat = creep.LAWS[law](*xi, N, mu=mu, **f)
    for a, b in zip(lin[:2], sat[:2]):
        assert np.allclose(a, b, rtol=1e-4, atol=1e-6)
    big = creep.LAWS[law](0.5, 0.3, 0.0, N, mu=mu, **f)
    assert np.hypot(big[0], big[1]) == pytest.approx(mu * N, rel=0.02)
    assert np.hypot(big[0], big[1]) <= mu * N * (1 + 1e-12)


def test_polach_spin_is_polachs_formula():
    """The spin term, simplified without the division by s_c, is Polach's (1999) eq. 12-16 as he writes it."""
    a, b, mu, N = 4.4e-3, 9.0e-3, 0.3, 5e4
    f = dict(f11=1.2e7, f22=9.9e6, f23=1.9e4, f33=0.0)
    rng = np.random.default_rng(3)
    xi_x, xi_y, phi = rng.normal(size=(3, 200)) * np.array([[2e-3], [2e-3], [0.5]])
    phi[:20] = 0.0
    Fx, Fy, _ = creep.polach(xi_x, xi_y, phi, N, mu=mu, semi_axes=(a, b), **f)
    # Polach's own formulas: the resultant along Kalker's linear force, plus his spin force
    sy = xi_y + phi * a
    sy = np.where(np.abs(sy) <= np.abs(xi_y), sy, xi_y)
    s_c = np.hypot(xi_x, sy)
    gx, gy = f["f11"] * xi_x, f["f22"] * xi_y
    lin = np.hypot(gx, gy)
    eps = np.pi * lin / (4 * mu * N)
    F = 2 * mu * N / np.pi * (eps / (1 + eps**2) + np.arctan(eps))
    k_m = 1 + 6.3 * (1 - np.exp(-a / b))
    eps_m = 8 * f["f23"] * s_c / (3 * k_m * a * mu * N)
    d = (eps_m**2 - 1) / (eps_m**2 + 1)
    fys = 9 * a * mu * k_m / 16 * (eps_m * (-(d**3) / 3 + d**2 / 2 - 1 / 6) + np.sqrt((1 - d**2) ** 3) / 3)
    Fy_ref = -F * gy / lin - N * fys * phi / s_c
    assert np.allclose(Fx, -F * gx / lin, rtol=1e-12, atol=0)
    assert np.allclose(Fy, Fy_ref, rtol=1e-9, atol=1e-9 * mu * N)
    # and Kalker's f23 phi when the creepage vanishes (the limit of Polach's term)
    assert creep.polach(0.0, 0.0, 0.1, N, mu=mu, semi_axes=(a, b), **f)[1] == pytest.approx(-f["f23"] * 0.1)


def test_polach_with_its_creepage_once_and_lateral_only_is_the_same_law():
    """The kernel's reuse of Polach's N-independent creepage and its F_y-only first call give the law's own
    numbers, bit for bit, at any normal force (one implementation, two entries)."""
    a, b, mu = 4.4e-3, 9.0e-3, 0.3
    rng = np.random.default_rng(5)
    xi_x, xi_y, phi = rng.normal(size=(3, 2, 4)) * np.array([[[2e-3]], [[2e-3]], [[0.5]]])
    pre = creep.polach_creepage(xi_x, xi_y, phi, (a, b))
    assert creep.polach_creepage(xi_x, xi_y, phi, None) is None
    for N in (5e4, rng.uniform(1e4, 9e4, (2, 4))):
        f = dict(f11=1.2e7 * np.ones((2, 4)), f22=9.9e6, f23=1.9e4, f33=0.0, mu=mu, semi_axes=(a, b), k_a=0.8, k_s=0.5)
        plain = creep.polach(xi_x, xi_y, phi, N, **f)
        reused = creep.polach(xi_x, xi_y, phi, N, creepage=pre, **f)
        lateral = creep.polach(xi_x, xi_y, phi, N, creepage=pre, lateral_only=True, **f)
        for p, q in zip(plain, reused):
            assert np.array_equal(p, q)
        assert lateral[0] is None and lateral[2] is None and np.array_equal(lateral[1], plain[1])


def test_structured_jacobian_equals_central_differences(coach):
    """The vectorised Jacobian of one force evaluation equals central differences of the whole right-hand side,
    and its time derivative (sine track, speed ramp) a difference in time."""
    from railhunt.contact.geometry import contact_table

    m, p = coach
    veh = vehicle(m, p, wheelsets=wheelsets(m), contact=contact_table(), creep="polach", flange="geometry")
    rng = np.random.default_rng(5)
    n = veh.n
    x = np.concatenate([rng.normal(size=n) * 2e-3, rng.normal(size=n) * 2e-2])
    eta = rng.normal(size=4) * 1e-3
    f0, J, _ = veh.linearise(x, eta, 30.0)
    assert np.allclose(f0, veh.rhs(x, eta, 30.0), rtol=0, atol=1e-12)
    h = 1e-8
    cols = [(veh.rhs(x + h * e, eta, 30.0) - veh.rhs(x - h * e, eta, 30.0)) / (2 * h) for e in np.eye(2 * n)]
    J_fd = np.array(cols).T
    assert np.abs(J - J_fd).max() < 1e-4 * np.abs(J_fd).max()
    eta2 = eta + 1e-7 * np.array([1.0, -2.0, 0.5, 3.0])
    _, _, ft = veh.linearise(x, eta, 30.0, later=(1e-6, eta2, 30.0 - 1e-7))
    ft_ref = (veh.rhs(x, eta2, 30.0 - 1e-7) - veh.rhs(x, eta, 30.0)) / 1e-6
    assert np.allclose(ft, ft_ref, rtol=1e-9, atol=1e-9 * np.abs(ft_ref).max())


def test_default_integrator_on_a_ramp_over_a_sine_track(coach):
    """Time-dependent inputs and speed in the Rosenbrock stages: ROS34PW2 against LSODA at rtol 1e-9, SHE
    creep, flange spring, 30 m/s falling at 1 m/s^2, sine 3 mm / 20 m (measured 1.3e-4 of the peak)."""
    m, p = coach
    veh = vehicle(m, p, wheelsets=wheelsets(m), creep="she", flange="spring")
    track = SineTrack(0.003, 20.0)
    kw = dict(disturb={"y1": 0.006}, deceleration=1.0)
    fast = nonlinear_simulate(veh, 30.0, track, 2.0, **kw)
    ref = nonlinear_simulate(veh, 30.0, track, 2.0, method="LSODA", rtol=1e-9, atol=1e-12, **kw)
    u, u_ref = fast.wheelrail["u"], ref.wheelrail["u"]
    assert np.abs(u - u_ref).max() < 2e-3 * np.abs(u_ref).max()
    assert np.allclose(fast.speeds, ref.speeds)


def test_unknown_integration_method(coach):
    m, p = coach
    veh = vehicle(m, p, wheelsets=wheelsets(m))
    with pytest.raises(RailhuntError, match="unknown integration method 'ROS3'"):
        nonlinear_simulate(veh, 20.0, None, 0.1, method="ROS3")


def test_unknown_law_and_missing_metadata(coach):
    import copy

    m, p = coach
    with pytest.raises(RailhuntError, match="creep law"):
        vehicle(m, p, wheelsets=wheelsets(m), creep="kalkr")
    assert m.wheelsets  # the shipped coach declares its wheelsets: vehicle() needs no list
    bare = copy.copy(m)
    bare.wheelsets = ()  # a generated module without WHEELSETS
    with pytest.raises(RailhuntError, match="model 'coach17' has no wheelset metadata"):
        vehicle(bare, p)
    incomplete = [{k: v for k, v in w.items() if k != "yaw"} for w in wheelsets(m)]
    with pytest.raises(RailhuntError, match="metadata lacks 'yaw'"):
        vehicle(m, p, wheelsets=incomplete)


def test_model_with_gyroscopic_couples_keeps_them():
    """wheelset_gyro's couples (forces proportional to v) stay in the nonlinear vehicle (issue 22)."""
    m = railhunt.load_model("wheelset_gyro")
    veh = vehicle(m, m.parameters(), creep="linear", flange="off")
    assert set(veh.speed_terms) == {1}
    for v in (10.0, 60.0):
        J = veh.jacobian(np.zeros(2 * veh.n), None, v)
        A = m.system(m.parameters()).state_matrix(v)
        assert np.abs(J - A).max() < 1e-6 * np.abs(A).max()
