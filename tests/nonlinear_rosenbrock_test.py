"""The ROS34PW2 Rosenbrock-W integrator: its order (also with a wrong Jacobian), L-stability, dense output."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from railhunt.errors import RailhuntError
from railhunt.nonlinear.rosenbrock import rosenbrock

MU = 2.0  # a forced Van der Pol oscillator: nonlinear and non-autonomous


def vdp(t, x):
    return np.array([x[1], MU * (1 - x[0] ** 2) * x[1] - x[0] + np.cos(3 * t)])


def vdp_linearise(scale):
    def lin(t, x):
        J = np.array([[0.0, 1.0], [-2 * MU * x[0] * x[1] - 1.0, MU * (1 - x[0] ** 2)]])
        return vdp(t, x), scale * J, np.array([0.0, -3 * np.sin(3 * t)])

    return lin


def fixed_step_error(h, scale):
    ref = solve_ivp(vdp, (0, 2), [2.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    # huge tolerances: every step is accepted, so the step is max_step throughout
    x0, t_out = np.array([2.0, 0.0]), np.array([2.0])
    X, _ = rosenbrock(vdp, vdp_linearise(scale), 2.0, x0, t_out, rtol=1e6, atol=1e6, max_step=h, first_step=h)
    return np.abs(X[-1] - ref).max()


@pytest.mark.parametrize("scale", [1.0, 0.3])
def test_third_order_also_with_a_wrong_jacobian(scale):
    """Halving the step divides the error by 2^3; with 0.3 x the Jacobian too (a W-method)."""
    errors = [fixed_step_error(h, scale) for h in (0.02, 0.01, 0.005)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 2.8) and np.all(orders < 3.3)


def test_l_stable_on_a_very_stiff_equation():
    """x' = lam (x - cos t) - sin t, lam = -1e7: exact x = cos t; steps of 0.1 s (h lam = -1e6) stay on it."""
    lam = -1e7

    def f(t, x):
        return lam * (x - np.cos(t)) - np.sin(t)

    def lin(t, x):
        return f(t, x), np.array([[lam]]), np.array([lam * np.sin(t) - np.cos(t)])

    t = np.linspace(0, 3, 31)
    X, stats = rosenbrock(f, lin, 3.0, np.array([2.0]), t, rtol=1e-6, atol=1e-9)
    assert np.abs(X[1:, 0] - np.cos(t[1:])).max() < 1e-5
    assert stats["steps"] < 300  # the stiffness does not hold the step (an explicit method needs > 4e7)


def test_dense_output_and_step_control():
    """Output between the steps (cubic Hermite) agrees with a tight reference to the tolerance's order."""
    t = np.linspace(0, 2, 2001)
    X, stats = rosenbrock(vdp, vdp_linearise(1.0), 2.0, np.array([2.0, 0.0]), t, rtol=1e-8, atol=1e-10)
    ref = solve_ivp(vdp, (0, 2), [2.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-13, t_eval=t).y.T
    assert np.abs(X - ref).max() < 1e-6
    assert stats["steps"] < t.size  # several outputs per step


def test_bad_tolerance_and_step():
    x0, t = np.array([2.0, 0.0]), np.array([1.0])
    with pytest.raises(RailhuntError, match="tolerances must be positive"):
        rosenbrock(vdp, vdp_linearise(1.0), 1.0, x0, t, rtol=0.0)
    with pytest.raises(RailhuntError, match="steps must be positive"):
        rosenbrock(vdp, vdp_linearise(1.0), 1.0, x0, t, max_step=-1e-3)
