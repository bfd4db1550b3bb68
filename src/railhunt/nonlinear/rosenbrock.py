"""An adaptive linearly implicit (Rosenbrock-W) integrator for the stiff nonlinear vehicle.

The nonlinear vehicle is stiff: the creep damping of a wheelset's yaw (``2 e^2 f11 / (v I_z)``,
about -3300 s^-1 for coach17 at 30 m/s, the same along a hunting cycle) bounds an explicit
method's step (SciPy's RK45 takes ~0.43 ms steps there, 140 000 force evaluations for 10 s), while
the motion itself (hunting at 3-5 Hz, the contact-angle jumps of real profiles) would allow
steps of a few milliseconds. A Rosenbrock method is linearly implicit: every stage solves one
linear system with ``W = I - h gamma J`` (one 2n x 2n inverse per step, no Newton iteration), and it
is L-stable, so the stiff components are damped whatever the step.

The method is ROS34PW2 of Rang & Angermann (BIT 45 (2005) 761-787, table 4.2): 4 stages, order 3
with an embedded order-2 solution for the error estimate, L-stable and stiffly accurate, and a
*W-method*: its order conditions hold for any matrix in place of the exact Jacobian, so the
finite-difference Jacobian of :meth:`railhunt.nonlinear.vehicle.Vehicle.linearise` costs accuracy
nothing. The scheme (Hairer & Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
Springer 1996, section IV.7, eq. 7.4) for x' = f(t, x):

    (I - h gamma J) k_i = h f(t + alpha_i h, x + sum_j alpha_ij k_j) + h J sum_j gamma_ij k_j
                          + gamma_i h^2 f_t,
    x_1 = x + sum_i b_i k_i,    error estimate sum_i (b_i - bhat_i) k_i.

A W-method needs neither J nor f_t exactly: f_t is the last column of the Jacobian of the autonomous
system (t, x), so even f_t = 0 keeps the order (measured: the same error on the linear test over a
sine track); railhunt passes the forward difference in time anyway.

The step is chosen by the usual controller ``h_new = h min(5, max(0.2, 0.9 err^(-1/3)))`` on the
root-mean-square error norm of SciPy's solve_ivp (``atol + rtol |x|``); the output at the requested
times is the cubic Hermite interpolant of the step's end states and their derivatives (third
order, as the method).
"""

from __future__ import annotations

import math

import numpy as np

from railhunt.errors import RailhuntError

__all__ = ["ROS34PW2", "rosenbrock"]

_G = 0.435866521508459

#: ROS34PW2 (Rang & Angermann 2005, table 4.2): gamma, alpha_ij, gamma_ij (i > j), b, bhat.
ROS34PW2 = {
    "gamma": _G,
    "alpha": np.array(
        [
            [0.0, 0.0, 0.0, 0.0],
            [0.87173304301691801, 0.0, 0.0, 0.0],
            [0.84457060015369423, -0.11299064236484185, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ]
    ),
    "gammas": np.array(
        [
            [0.0, 0.0, 0.0, 0.0],
            [-0.87173304301691801, 0.0, 0.0, 0.0],
            [-0.90338057013044082, 0.054180672388095326, 0.0, 0.0],
            [0.24212380706095346, -1.2232505839045147, 0.54526025533510214, 0.0],
        ]
    ),
    "b": np.array([0.24212380706095346, -1.2232505839045147, 1.5452602553351020, _G]),
    "bhat": np.array([0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295]),
}


def rosenbrock(
    fun,
    linearise,
    t_end,
    x0,
    t_eval,
    *,
    rtol=1e-6,
    atol=1e-9,
    max_step=math.inf,
    first_step=None,
    controlled=None,
    refresh=1,
):
    """Integrate x' = f(t, x) from t = 0 to ``t_end`` by ROS34PW2 with step control; states at ``t_eval``.

    Parameters
    ----------
    fun : callable
        ``fun(t, x)`` -> x' (1-D array).
    linearise : callable
        ``linearise(t, x)`` -> ``(f, J, f_t)``: x', its Jacobian d x'/d x (any approximation keeps the
        order: a W-method) and d x'/dt (None for an autonomous system).
    t_end : float
        End time, s (> 0).
    x0 : numpy.ndarray
        State at t = 0.
    t_eval : numpy.ndarray
        Increasing output times in [0, t_end].
    rtol, atol : float
        Relative and absolute tolerances of the local error (the norm of solve_ivp).
    max_step : float
        Largest step, s.
    first_step : float, optional
        Initial step, s (default: from the tolerances and x'(0)).
    refresh : int
        Accepted steps between evaluations of the Jacobian (1: every step); a rejected step with an
        older Jacobian is retried with a fresh one. A W-method keeps its order with an old Jacobian.
    controlled : slice or index array, optional
        The components whose local error the step control measures (default: all). The vehicle's
        integrator controls the coordinates q only: the error estimate of their rates is dominated by
        the stiff, quasi-static wheelset yaw rates, which the L-stable method damps whatever the step.
        Measured on 10 s of coach17 (S1002, Polach, 30 m/s): q only at rtol 1e-5 takes 4709 steps and
        is within 0.14 % of the peak of a tight reference over the first 2 s; all components at rtol
        1e-4 take 8695 steps for 0.25 %.

    Returns
    -------
    X : numpy.ndarray
        States at ``t_eval``, shape (len(t_eval), len(x0)).
    stats : dict
        ``steps`` (accepted), ``rejected``, ``rhs_evaluations`` (single force evaluations) and
        ``jacobians`` (vectorised evaluations of the linearisation).

    Examples
    --------
    >>> import numpy as np
    >>> lam = -1e4  # a stiff linear test equation with an exact solution
    >>> X, stats = rosenbrock(lambda t, x: lam * (x - np.cos(t)) - np.sin(t),
    ...                       lambda t, x: (lam * (x - np.cos(t)) - np.sin(t), np.array([[lam]]),
    ...                                     np.array([lam * np.sin(t) - np.cos(t)])),
    ...                       1.0, np.array([1.0]), np.array([1.0]), rtol=1e-8, atol=1e-10)
    >>> bool(abs(X[0, 0] - np.cos(1.0)) < 1e-8)
    True
    """
    if not (rtol > 0 and atol > 0):
        raise RailhuntError(f"rosenbrock: tolerances must be positive, got rtol={rtol!r}, atol={atol!r}")
    if not max_step > 0 or (first_step is not None and not first_step > 0):
        raise RailhuntError(f"rosenbrock: steps must be positive, got max_step={max_step!r}, first_step={first_step!r}")
    c = ROS34PW2
    gam, alpha, gammas, b = c["gamma"], c["alpha"], c["gammas"], c["b"]
    e = b - c["bhat"]
    alpha_i = alpha.sum(axis=1)
    gamma_i = gammas.sum(axis=1) + gam
    x = np.array(x0, dtype=float)
    dim = x.size
    sel = slice(None) if controlled is None else controlled
    eye = np.eye(dim)
    t_eval = np.asarray(t_eval, dtype=float)
    out = np.empty((t_eval.size, dim))
    n_out = 0
    while n_out < t_eval.size and t_eval[n_out] <= 0.0:
        out[n_out] = x
        n_out += 1
    t = 0.0
    f, J, ft = linearise(t, x)
    stats = {"steps": 0, "rejected": 0, "rhs_evaluations": 0, "jacobians": 1}
    if first_step is None:
        scale = atol + rtol * np.abs(x)
        d0, d1 = np.sqrt(np.mean((x / scale) ** 2)), np.sqrt(np.mean((f / scale) ** 2))
        first_step = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h = min(float(first_step), max_step, t_end)
    k = np.empty((4, dim))
    rejected, age = False, 0
    while t < t_end:
        h = min(h, t_end - t)
        if t + h > t_end - 1e-12 * max(1.0, t_end):
            h = t_end - t
        Winv = np.linalg.inv(eye - (h * gam) * J)
        for i in range(4):
            if i == 0:
                fi = f
            else:
                fi = fun(t + alpha_i[i] * h, x + alpha[i, :i] @ k[:i])
                stats["rhs_evaluations"] += 1
            rhs = h * fi
            if i:
                rhs += h * (J @ (gammas[i, :i] @ k[:i]))
            if ft is not None:
                rhs += (gamma_i[i] * h * h) * ft
            k[i] = Winv @ rhs
        x_new = x + b @ k
        if not math.isfinite(float(x_new.sum())):
            err = math.inf
        else:
            r = (e @ k[:, sel]) / (atol + rtol * np.maximum(np.abs(x[sel]), np.abs(x_new[sel])))
            err = math.sqrt(float(r @ r) / r.size)
        if err > 1.0:
            stats["rejected"] += 1
            rejected = True
            if age:  # retry with the Jacobian of this state
                f, J, ft = linearise(t, x)
                stats["jacobians"] += 1
                age = 0
            h *= max(0.2, 0.9 * err ** (-1.0 / 3.0)) if math.isfinite(err) else 0.2
            if h < 1e-12 * max(1.0, t_end):
                raise RailhuntError(f"rosenbrock: step size underflow at t = {t:.6g} s")
            continue
        t_new = t + h
        age += 1
        if age >= refresh:
            f_new, J, ft = linearise(t_new, x_new)
            stats["jacobians"] += 1
            age = 0
        else:
            f_new = fun(t_new, x_new)
            stats["rhs_evaluations"] += 1
        stats["steps"] += 1
        while n_out < t_eval.size and t_eval[n_out] <= t_new:
            s = (t_eval[n_out] - t) / h  # cubic Hermite on [t, t_new]
            h00, h10, h01, h11 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2, s * s * (3 - 2 * s), s * s * (s - 1)
            out[n_out] = h00 * x + (h10 * h) * f + h01 * x_new + (h11 * h) * f_new
            n_out += 1
        t, x, f = t_new, x_new, f_new
        # the standard controller h err^(-1/3) (the embedded solution has order 2), no growth right after a rejection
        grow = 5.0 if err == 0 else min(5.0, max(0.2, 0.9 * err ** (-1.0 / 3.0)))
        if rejected:
            grow = min(grow, 1.0)
        rejected = False
        h = min(h * grow, max_step)
    out[n_out:] = x
    return out, stats
