"""Issue 22: one wheel-rail formulation, derived once, generated for every model.

The derivation checks symbolically that each wheelset's linear contact law is the linearisation of the
formulation; these tests check the generated numbers: the split of every shipped model into its
contact linearisation and everything else, the paper's linear results unchanged, the formulation's
physics (force balance of the normal forces, the 1/cos projection, the yaw-rate spin), and that each
model runs nonlinear and, with conical contact and linear creep, equals its linear response.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

import railhunt
from derivation import wheelrail as formulation
from derivation.spec import ModelError
from railhunt.nonlinear.simulate import simulate as nonlinear_simulate
from railhunt.nonlinear.vehicle import contact_linearisation, suspension_matrices, vehicle, wheelset_parameters
from railhunt.response.timeresp import simulate as linear_simulate
from railhunt.response.track import SineTrack

SECOND_ORDER = [
    "coach17",
    "coach17_gravity",
    "coach17_yawdamper",
    "car14",
    "bogie",
    "bogie_kalker",
    "wheelset",
    "wheelset_gyro",
]


@pytest.mark.parametrize("name", SECOND_ORDER)
def test_linear_system_is_the_suspension_plus_the_contact_linearisation(name):
    """A(v) = the non-contact part + the contact linearisation, to round-off, at three speeds.

    The non-contact part is the Hessians of V and D where the model has no other force (all but the
    gyroscopic wheelset), built independently of the contact by the derivation.
    """
    m = railhunt.load_model(name)
    p = m.parameters()
    veh = vehicle(m, p, creep="linear", flange="off")
    mats = m.module.matrices(p)
    if name != "wheelset_gyro":
        np.testing.assert_allclose(veh.K_V, mats.K_V, rtol=0, atol=1e-9 * np.abs(mats.K_V).max())
    Cc, Kc, Bc = contact_linearisation(m, p)
    system = m.system(p)
    np.testing.assert_allclose(Bc, system.B, rtol=0, atol=1e-9 * np.abs(system.B).max())
    Minv = np.linalg.inv(veh.M)
    n = veh.n
    for v in (5.0, 30.0, 90.0):
        C = veh.C_D + Cc / v + sum(v**k * ck[0] for k, ck in (veh.speed_terms or {}).items())
        K = veh.K_V + Kc + sum(v**k * ck[1] for k, ck in (veh.speed_terms or {}).items())
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
        ref = system.state_matrix(v)
        assert np.abs(A - ref).max() < 1e-9 * np.abs(ref).max()
        # the integrator's structured Jacobian at the centred position (one-sided differences)
        J = veh.jacobian(np.zeros(2 * n), None, v)
        assert np.abs(J - ref).max() < 1e-5 * np.abs(ref).max()


def _hopf(A_of_v, lo=5.0, hi=60.0):
    f = lambda v: float(np.linalg.eigvals(A_of_v(v)).real.max())  # noqa: E731
    return brentq(f, lo, hi, xtol=1e-13, rtol=1e-15)


def test_coach17_critical_speed_unchanged_to_1e9():
    """The paper's eq. (10) is the linearisation of the formulation: Table 1's critical speed to 1e-9."""
    m = railhunt.load_model("coach17")
    p = m.parameters()
    veh = vehicle(m, p, creep="linear", flange="off")
    Cc, Kc, _ = contact_linearisation(m, p)
    Minv, n = np.linalg.inv(veh.M), veh.n

    def rebuilt(v):
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ (veh.K_V + Kc), -Minv @ (veh.C_D + Cc / v)]])

    system = m.system(p)
    v_lin = _hopf(system.state_matrix)
    assert abs(_hopf(rebuilt) - v_lin) < 1e-9 * v_lin
    assert 20.0 < v_lin < 30.0  # the linear critical speed of coach17 at Table 1 (24.18 m/s)


def test_paper_law_spin_and_gravity_stiffness_by_hand():
    """The conical geometry's angle slope is c_g / (2 Q) for the paper's law (k = c_g (1 - chi_s), f23 = chi_s Q r0)."""
    m = railhunt.load_model("coach17")
    p = m.parameters()
    cp = wheelset_parameters(m, p)
    Q, r0, cg, chis = p["Q"], p["r0"], p["cg"], p["chis"]
    np.testing.assert_allclose(cp["angle_slope"], cg / (2 * Q), rtol=1e-14)
    np.testing.assert_allclose(cp["f23"], chis * Q * r0, rtol=1e-14)
    assert np.all(cp["yaw_spin"] == 0) and np.all(cp["yaw_stiffness"] == 0)
    k = railhunt.load_model("bogie_kalker")
    assert np.all(wheelset_parameters(k, k.parameters())["yaw_spin"] == 1)


def test_normal_forces_balance_the_axle_load_and_the_roll_moment():
    """The generated normal forces: vertical sum 2 Q and no roll moment about the axle centre; the one-wheel form
    (``wheelrail_normal_force``, the mirror image for the right wheel) gives the same two forces."""
    mod = railhunt.load_model("coach17").module
    rng = np.random.default_rng(3)
    for _ in range(20):
        Q = rng.uniform(3e4, 8e4)
        Fy = rng.uniform(-2e4, 2e4, 2)
        r = rng.uniform(0.42, 0.48, 2)
        d = rng.uniform(-0.1, 1.2, 2)
        e = rng.uniform(0.70, 0.78, 2)
        c, s = np.cos(d), np.sin(d)
        NL, NR = mod.wheelrail_normal_forces(Q, Fy[0], Fy[1], r[0], r[1], c[0], s[0], c[1], s[1], e[0], e[1])
        ZL, ZR = NL * c[0] + Fy[0] * s[0], NR * c[1] - Fy[1] * s[1]
        YL, YR = -NL * s[0] + Fy[0] * c[0], NR * s[1] + Fy[1] * c[1]
        assert ZL + ZR == pytest.approx(2 * Q, rel=1e-12)
        assert e[0] * ZL - e[1] * ZR + r[0] * YL + r[1] * YR == pytest.approx(0.0, abs=1e-9 * Q)
        lat, _ = mod.wheelrail_forces(np.array([1.0, -1.0]), np.array([NL, NR]), 0.0, Fy, 0.0, c, s, e)
        assert lat == pytest.approx([YL, YR], rel=1e-12)
        # the one-wheel form the runtime calls, on both wheels stacked (the other wheel: the arrays reversed)
        side = np.array([1.0, -1.0])
        sF = side * Fy
        N = mod.wheelrail_normal_force(Q, sF, sF[::-1], r, r[::-1], c, s, c[::-1], s[::-1], e, e[::-1])
        assert N == pytest.approx([NL, NR], rel=1e-12)


def test_creepages_by_hand():
    """Lateral creepage (y'/v - psi)/cos delta (rigid contact); spin -sin delta / r0 + yaw rate cos delta / v."""
    mod = railhunt.load_model("coach17").module
    v, yd, psi, psid, r, r0, e, d = 30.0, 0.05, 2e-3, 0.04, 0.47, 0.46, 0.75, 0.9
    for side in (1.0, -1.0):
        xi_x, xi_y, phi = mod.wheelrail_creepages(side, v, yd, psi, psid, 0.0, r, math.cos(d), math.sin(d), e, r0, 1.0)
        assert xi_x == pytest.approx((r0 - r) / r0 - side * e * psid / v, rel=1e-14)
        assert xi_y == pytest.approx((yd / v - psi) / math.cos(d), rel=1e-14)
        assert phi == pytest.approx(psid * math.cos(d) / v - side * math.sin(d) / r0, rel=1e-14)


def test_a_law_that_is_not_the_linearisation_is_refused_at_derive_time():
    """A linear law with a wrong term (twice the gravitational stiffness) is refused, naming the wheelset."""
    from derivation.spec import Model

    m = Model("bad", "bad")
    y, psi, eta = (sp.Symbol(n, real=True) for n in ("y", "psi", "eta"))
    Q, r0, e, gamma, f, k = (sp.Symbol(n, positive=True) for n in ("Q", "r0", "e", "gamma", "f", "k"))
    roles = {"wheel_load": Q, "half_gauge": e, "rolling_radius": r0, "conicity": gamma}
    roles.update(f11=f, f22=f, f23=0, f33=0, lateral_stiffness=k, yaw_stiffness=0, yaw_spin=0)
    xi = m.dot(y) / m.v - psi
    good = (-2 * f * xi - k * (y - eta), -2 * f * e * (gamma / r0 * (y - eta) + e / m.v * m.dot(psi)))
    formulation.check_linearisation(m, "w", y, psi, eta, good, roles)
    with pytest.raises(ModelError, match="wheelset 'w': the lateral force"):
        formulation.check_linearisation(m, "w", y, psi, eta, (good[0] - k * (y - eta), good[1]), roles)


def test_negative_net_lateral_stiffness_is_accepted():
    """The kalker law takes k_gy < 0 (the spin of the contact-angle difference can outweigh gravity)."""
    m = railhunt.load_model("bogie_kalker")
    p = m.parameters().replace(kgy=-2.9e5)
    veh = vehicle(m, p, creep="linear", flange="off")
    assert np.all(wheelset_parameters(m, p)["lateral_stiffness"] == -2.9e5)
    A = m.system(p).state_matrix(20.0)
    J = veh.jacobian(np.zeros(2 * veh.n), None, 20.0)
    assert np.abs(J - A).max() < 1e-5 * np.abs(A).max()


def test_suspension_matrices_are_the_energies_hessians():
    m = railhunt.load_model("car14")
    p = m.parameters()
    M, C_D, K_V = suspension_matrices(m, p)
    mats = m.module.matrices(p)
    np.testing.assert_allclose(M, mats.M)
    np.testing.assert_allclose(C_D, mats.C0, atol=1e-9 * np.abs(mats.C0).max())
    np.testing.assert_allclose(K_V, mats.K_V, atol=1e-9 * np.abs(mats.K_V).max())


@pytest.mark.slow
@pytest.mark.parametrize("name", SECOND_ORDER)
def test_every_model_runs_nonlinear_and_equals_its_linear_response(name):
    """Conical contact, Kalker's linear law, no flange: the nonlinear run is the linear one (1e-6 of the peak)."""
    m = railhunt.load_model(name)
    p = m.parameters()
    track = SineTrack(0.001, 20.0)
    lin = linear_simulate(m, p, 10.0, track, duration=1.0)
    veh = vehicle(m, p, creep="linear", flange="off")
    r = nonlinear_simulate(veh, 10.0, track, 1.0, method="LSODA", rtol=1e-10, atol=1e-14)
    assert np.abs(r.q - lin.q).max() < 1e-6 * np.abs(lin.q).max()
    she = nonlinear_simulate(vehicle(m, p, creep="she", flange="spring"), 10.0, track, 0.5)
    assert np.all(np.isfinite(she.q))
