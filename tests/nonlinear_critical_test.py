"""Limit cycles and the nonlinear critical speed: harmonic balance, the linear limit, ramp against continuation."""

from __future__ import annotations

import types

import numpy as np
import pytest
from scipy.optimize import brentq

import railhunt
from railhunt.nonlinear.critical import continuation, hopf_speed, limit_cycle
from railhunt.nonlinear.vehicle import vehicle

WS = [dict(name="w", lateral="y", yaw="psi", input="eta", wheel_load="Q", half_gauge="e", rolling_radius="r0")]


@pytest.fixture(scope="module")
def wheelset():
    m = railhunt.load_model("wheelset")
    return m, m.parameters()


def cubic_table(p, g3):
    """Rolling radii r0 +- (gamma u + g3 u^3), contact angles of the linear model (tan delta = +-cg u / 2Q)."""
    g, eps = p["gamma"], p["cg"] / (2 * p["Q"])
    y = np.linspace(-0.012, 0.012, 2401)
    dr = g * y + g3 * y**3
    return types.SimpleNamespace(
        y=y,
        rolling_radius_left=p["r0"] + dr,
        rolling_radius_right=p["r0"] - dr,
        contact_angle_left=np.arctan(eps * y),
        contact_angle_right=np.arctan(-eps * y),
        name="cubic",
    )


def test_supercritical_cycle_amplitude_by_harmonic_balance(wheelset):
    """Delta r / 2 = gamma u + g3 u^3 (g3 < 0): the describing function gives gamma_e(A) = gamma + 3 g3 A^2 / 4,
    and the cycle at speed v has the amplitude whose gamma_e puts the linear critical speed at v."""
    m, p = wheelset
    g3 = -2000.0
    veh = vehicle(m, p, contact=cubic_table(p, g3), wheelsets=WS)
    v_hopf = hopf_speed(veh, 30.0, 100.0, 2.0)
    conical = vehicle(m, p, wheelsets=WS)
    assert v_hopf == pytest.approx(hopf_speed(conical, 30.0, 100.0, 2.0), rel=1e-6)  # same linearisation

    def v_crit(gamma):
        return hopf_speed(vehicle(m, p.replace(gamma=gamma, cg=p["cg"]), wheelsets=WS), 30.0, 300.0, 2.0)

    v = 1.02 * v_hopf
    gamma_star = brentq(lambda g: v_crit(g) - v, 0.08, p["gamma"], xtol=1e-7)
    A = np.sqrt(4.0 / 3.0 * (gamma_star - p["gamma"]) / g3)
    x0 = np.zeros(4)
    x0[0] = A
    point, _ = limit_cycle(veh, v, x0, window=1.0, max_windows=6, tol=0.003, method="LSODA")
    assert point.branch == "limit cycle" and point.settled
    assert point.amplitude == pytest.approx(A, rel=0.03)
    # windows too short and too few to settle: still counted as a cycle, but marked as not settled
    rough, _ = limit_cycle(veh, v, x0, window=1.0, max_windows=2, tol=1e-9, method="LSODA")
    assert rough.branch == "limit cycle" and not rough.settled
    assert rough.to_dict()["settled"] is False


def test_no_limit_cycle_below_linear_critical_speed_with_linear_contact(wheelset):
    """Conical contact, Kalker linear creep, no flange is the linear model: nothing but decay below v_c."""
    m, p = wheelset
    veh = vehicle(m, p, wheelsets=WS, creep="linear", flange="off")
    v_c = hopf_speed(veh, 10.0, 100.0)
    assert v_c == pytest.approx(railhunt.critical_speed(m.system(p), vmax=100).speed, rel=1e-4)
    res = continuation(veh, 0.7 * v_c, 0.95 * v_c, 0.125 * v_c, disturbance={"y": 0.005}, window=1.0)
    assert res.nonlinear_critical_speed is None
    assert all(b.branch == "centred" for b in res.branches)
    assert all(b.stable for b in res.branches)


def test_a_fall_away_from_a_cycle_is_told_from_the_convergence_to_one():
    """The stepping's hold check (:func:`railhunt.nonlinear.hunting.falls`) on window amplitudes of known motions."""
    from railhunt.nonlinear.hunting import falls

    k = np.arange(6.0)
    decay = list(6e-3 * 0.95**k)  # the centred running's decay: geometric towards zero
    converge = list(7e-3 + 1e-3 * 0.7**k)  # towards a smaller cycle of 7 mm from above
    ghost = list(7e-3 - 1e-4 * k**2)  # leaving a fold's ghost: the fall speeds up
    wander = list(7e-3 * (1 + 2e-3 * np.array([1, -1, 0.5, -0.5, 0.2, 0.0])))  # an irregular cycle, 0.2 %
    rising = list(6e-3 + 1e-3 * (1 - 0.7**k))
    assert falls(decay) and falls(ghost)
    assert not any(falls(h) for h in (converge, wander, rising, decay[:3]))
    assert not falls([7e-3, 6.5e-3, 7.2e-3, 6.9e-3, 6.0e-3])  # up and down: an irregular cycle, not a fall


@pytest.mark.parametrize("keyword", ["hold", "hold_window"])
def test_the_hold_check_needs_a_positive_time(keyword):
    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters(), creep="she", flange="spring")
    with pytest.raises(railhunt.errors.RailhuntError, match=f"{keyword} must be a positive time"):
        continuation(veh, 20.0, 25.0, 2.5, **{keyword: -1.0})
