"""Path following of periodic orbits in a parameter: pseudo-arclength continuation from the Hopf point.

The orbits and Newton's method are in :mod:`railhunt.nonlinear.orbit`, the folds and the other
bifurcations of a branch in :mod:`railhunt.nonlinear.folds`.

Each point solves, for z = (x0, T, v) (Keller 1977; Seydel 2010, *Practical Bifurcation and
Stability Analysis*, 3rd ed., section 4.5, eq. 4.18, and section 7.3 for periodic orbits; Doedel's
AUTO notes, "Lecture notes on numerical analysis of nonlinear equations", section 1.3)

    phi_T(x0; v) - x0 = 0,    f(x_r, v_r)^T (x0 - x_r) = 0,    t_r^T D (z - z_r) - ds = 0,

the shooting condition (:func:`railhunt.nonlinear.periodic.shoot`), the phase condition through the
previous point x_r and the pseudo-arclength condition along the previous unit tangent t_r, in the
scaled variables D z (states by the system's ``state_scale``, the period by the Hopf period, the
parameter by ``v_scale``). Newton's matrix is [[Phi - I, f(x_T), d phi/d v]; [f_r^T, 0, 0]; [t_r^T D]];
the new tangent is its null vector without the last row. The step ``ds`` grows after an easy
corrector (four iterations or fewer) and is halved after a failed one; the parameter change per
step is bounded by ``dv_max``.

**Start at the Hopf point** (branch switching along the critical eigenvector q of J(0, v_H),
J q = i omega q): the first orbit is x0 ~ a Re(q) with T ~ 2 pi / omega, solved with the
amplitude of the reference state fixed at a small ``a`` and v free. The branch's direction there
(its tangent, dv/da = 2 c a with v ~ v_H + c a^2) gives the criticality: towards the side where
the centred running is stable the cycles coexist with it (subcritical, the cycles unstable);
towards the other side it is supercritical; a branch whose speed changes by less than
``1e-4 max(1, |v_H|)`` over one state scale (c s^2, s = 1 mm for a vehicle) is "degenerate" (a
near-vertical branch, as with linear creep on conical wheels, where only the flange bends it).
``c`` (``curvature``) is proportional to minus the first Lyapunov coefficient over the
eigenvalue's speed derivative (Kuznetsov 2004, *Elements of Applied Bifurcation Theory*, 3rd ed.,
section 3.5).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from railhunt.errors import RailhuntError
from railhunt.nonlinear.folds import Event, flag_crossing, locate_fold, retraces, unstable_count
from railhunt.nonlinear.orbit import Orbit, corrector, scales

__all__ = ["hopf_point", "follow"]


def _abscissa(system, v):
    return float(np.linalg.eigvals(system.linearise(np.zeros(system.dim), v)[1]).real.max())


def hopf_point(system, vmin: float, vmax: float, step: float | None = None):
    """The lowest parameter in [vmin, vmax] at which the equilibrium x = 0 loses stability.

    Parameters
    ----------
    system : System
        The autonomous system.
    vmin, vmax : float
        The range swept.
    step : float, optional
        Sweep step (default (vmax - vmin) / 200), refined by Brent's method to 1e-10 max(1, |v|).

    Returns
    -------
    (v_H, omega, q, side) or None
        The Hopf parameter, the crossing eigenvalue's imaginary part, its eigenvector (normalised to
        1 in the reference state) and the sign of d Re(lambda)/d v there; None without a crossing.
    """
    step = step or (vmax - vmin) / 200.0
    vs = np.arange(vmin, vmax + 0.5 * step, step)
    prev = None
    for v in vs:
        s = _abscissa(system, float(v))
        if prev is not None and (prev[1] < 0) != (s < 0):
            vh = float(brentq(lambda u: _abscissa(system, u), prev[0], float(v), xtol=1e-10 * max(1.0, abs(v))))
            lam, Q = np.linalg.eig(system.linearise(np.zeros(system.dim), vh)[1])
            i = int(np.argmax(lam.real + 1e-9 * np.sign(lam.imag)))
            omega = float(abs(lam[i].imag))
            if omega == 0:
                raise RailhuntError(
                    f"the equilibrium loses stability at {vh:g} through a real eigenvalue, not a Hopf point"
                )
            q = Q[:, i] if lam[i].imag > 0 else Q[:, i].conj()
            return vh, omega, q / q[system.reference], 1.0 if s > prev[1] else -1.0
        prev = (float(v), s)
    return None


def follow(
    system,
    start: Orbit,
    *,
    vmin: float,
    vmax: float,
    ds: float,
    dv_max: float,
    v_scale: float,
    max_points: int = 300,
    min_amplitude: float = 0.0,
    rtol: float = 1e-7,
    progress=None,
):
    """Follow the branch from ``start`` (with its tangent) until it leaves [vmin, vmax] or ends.

    Parameters
    ----------
    system : System
        The autonomous system.
    start : Orbit
        A converged orbit with its unit (scaled) tangent, which gives the direction.
    vmin, vmax : float
        Parameter range; the branch stops at its first point outside.
    ds : float
        Initial pseudo-arclength step (scaled units); at most 16 ds later (the speed change per step is
        bounded by ``dv_max`` apart from it: a near-vertical branch takes long steps in the amplitude).
    dv_max : float
        Largest parameter change per step.
    v_scale : float
        Scale of the parameter in the arclength norm.
    max_points : int
        Largest number of points.
    min_amplitude : float
        The branch ends when the amplitude falls below this (back at an equilibrium).
    rtol : float
        Tolerance of the integration.
    progress : callable, optional
        ``progress(orbit)`` after each point.

    Returns
    -------
    orbits : list of Orbit
        The points in order along the branch, ``start`` first.
    events : list of Event
        Folds, period doublings and Neimark-Sacker points, and an "end" where the branch stopped.

    Notes
    -----
    A sign change of the tangent's speed component is a fold unless the new point lies on the branch
    already followed with its tangent reversed (a retrace); the step is then halved, and after three
    retraces the branch ends there ("end", reason "the branch returns on itself"). A failed corrector
    (no convergence, or a speed change above ``dv_max``) halves the step; below a thousandth of ``ds``
    the branch ends at its last point ("end", reason "the corrector fails however short the step"),
    and after twelve steps below 0.02 ``ds`` at the point reached ("end", reason "a non-smooth point").
    """
    D = scales(system, start.period, v_scale)
    pts, events = [start], []
    h, h_max, h_min = ds, 16.0 * ds, 1e-3 * ds
    stalled = retraced = 0
    while len(pts) < max_points:
        o = pts[-1]
        got = corrector(system, o, h, D, rtol)
        if got is None or abs(got[0].speed - o.speed) > dv_max:
            h *= 0.5
            if h < h_min:  # say where and why the branch stops (coach17 conical: flange contact at 37.3 m/s)
                why = "the corrector fails however short the step"
                events.append(Event("end", o.speed, o.amplitude, o.branch, {"reason": why}))
                break
            continue
        new, it = got
        fold = (o.tangent[-1] > 0) != (new.tangent[-1] > 0)
        if fold and retraces(pts, new):
            retraced += 1
            if retraced >= 3:  # smaller steps did not pass it: stop here rather than follow the branch backwards
                mu = new.multipliers[int(np.argmin(np.abs(new.multipliers - 1.0)))] if new.multipliers.size else 1.0
                extra = {"reason": "the branch returns on itself", "multiplier": repr(complex(mu))}
                events.append(Event("end", o.speed, o.amplitude, o.branch, extra))
                break
            h *= 0.5
            continue
        if fold:
            events.append(locate_fold(system, o, h, D, rtol))
        elif unstable_count(new) != unstable_count(o):
            events.append(flag_crossing(o, new))
        pts.append(new)
        if progress:
            progress(new)
        stalled = stalled + 1 if h < 0.02 * ds else 0
        if stalled >= 12:  # a corner of the branch (grazing flange contact, a kink of a table): Newton cannot pass it
            events.append(Event("end", new.speed, new.amplitude, new.branch, {"reason": "a non-smooth point"}))
            break
        if not (vmin <= new.speed <= vmax) or new.amplitude < min_amplitude:
            break
        h = min(h * 1.5, h_max) if it <= 4 else (0.7 * h if it >= 6 else h)
    return pts, events
