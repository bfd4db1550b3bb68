"""Stepped continuation of the limit cycle (as DYTSI does): down in speed from a settled cycle, bisecting the fold.

Near a fold of cycles (a saddle-node) the motion just below it lingers at the fold's amplitude (its
ghost; Strogatz, *Nonlinear Dynamics and Chaos*, 1994, section 4.3: the passage takes a time of
order 1 / sqrt(v_f - v)) and then falls away. Two windows whose amplitudes agree within a few per
cent cannot tell that from a cycle: coach17 on conical wheels with SHE creep, 2 s windows agreeing to
2 %, counted hunting down to 23.28 m/s, 2.4 % below the fold at 23.85 m/s, where a run started on the
fold's cycle at 0.99 x the fold loses it within 60 s. So each cycle near the fold (the lowest speed
of the coarse steps and every bisection speed) must also *hold* for ``hold`` seconds (60 s, the
horizon of the constant-speed check of issue 23): in windows of ``hold_window`` seconds its amplitude
must not fall in a way that leads away from a cycle (four windows falling one after the other, the
fall not slowing down or slowing towards zero).
"""

from __future__ import annotations

import math

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.bifurcation import (
    CyclePoint,
    NonlinearCriticalSpeed,
    centred_abscissa,
    hopf_speed,
    initial_state,
    run_settings,
)
from railhunt.nonlinear.hunting import falls
from railhunt.nonlinear.limitcycle import cycle_measure, limit_cycle
from railhunt.nonlinear.simulate import integrate
from railhunt.response.track import FlatTrack

__all__ = ["continuation"]


def _check_range(vmin, vmax, step):
    for name, x in (("vmin", vmin), ("vmax", vmax), ("step", step)):
        if not (math.isfinite(x) and x > 0):
            raise RailhuntError(f"{name} must be a positive speed in m/s, got {x!r}")
    if vmin >= vmax:
        raise RailhuntError(f"vmin {vmin:g} m/s must be below vmax {vmax:g} m/s")


def _holds(vehicle, v, x, hold, window, options):
    """Run ``hold`` s at ``v`` from ``x`` in windows: (whether the cycle holds, the final state)."""
    floor, dt = options.get("floor", 2e-4), options.get("dt", 2e-3)
    run = {k: val for k, val in options.items() if k not in ("window", "max_windows", "tol", "floor", "dt")}
    history: list[float] = []
    for _ in range(max(4, int(round(hold / window)))):
        r = integrate(vehicle, v, FlatTrack(), window, dt, x0=x, **run)
        x = r.state[-1]
        history.append(float(cycle_measure(r, floor)[0][0]))
        if history[-1] < floor or falls(history):
            return False, x
    return True, x


def continuation(
    vehicle,
    vmin: float,
    vmax: float,
    step: float,
    *,
    disturbance: dict | None = None,
    refine: int = 4,
    hold: float | None = 60.0,
    hold_window: float = 5.0,
    progress=None,
    **options,
) -> NonlinearCriticalSpeed:
    """Stepped continuation of the limit cycle downwards from ``vmax`` (m/s), with bisection at the fold.

    Parameters
    ----------
    vehicle : Vehicle
        The nonlinear vehicle.
    vmin, vmax, step : float
        Speed range and step, m/s.
    disturbance : dict, optional
        Initial displacements at ``vmax`` (default 6 mm of the leading wheelset).
    refine : int
        Bisection steps at the fold (the fold is then known to ``step / 2**refine``).
    hold : float or None
        Time a cycle near the fold (the lowest of the coarse steps, each bisection speed) must hold
        after :func:`~railhunt.nonlinear.limitcycle.limit_cycle` found it, s; None: that verdict alone.
    hold_window : float
        Window of that check, s (see the module's docstring).
    progress : callable, optional
        Called as ``progress(done, total)`` after each speed of the downward steps.
    **options
        Passed to :func:`~railhunt.nonlinear.limitcycle.limit_cycle` (window, tol, floor, method, rtol, ...).

    Returns
    -------
    NonlinearCriticalSpeed
        ``branches`` holds the cycle branch and the centred running (stable where the linearisation
        is), ``nonlinear_critical_speed`` the fold (None if the cycle persists down to ``vmin``, or
        if no cycle exists at ``vmax``).
    """
    _check_range(vmin, vmax, step)
    for name, x in (("hold", hold), ("hold_window", hold_window)):
        if x is not None and not (math.isfinite(x) and x > 0):
            raise RailhuntError(f"continuation: {name} must be a positive time in s, got {x!r}")
    v_lin = hopf_speed(vehicle, 1.0, max(vmax, 1.0) * 1.5)
    x = initial_state(vehicle, disturbance)
    speeds = np.arange(vmax, vmin - 0.5 * step, -step)
    cycles: list[CyclePoint] = []
    coarse = []  # (speed, state) of each cycle of the coarse steps
    fold = None

    def held(v, state):
        return (True, state) if hold is None else _holds(vehicle, v, state, hold, hold_window, options)

    for k, v in enumerate(speeds):
        point, x_new = limit_cycle(vehicle, float(v), x, **options)
        if progress:
            progress(k + 1, len(speeds))
        if point.branch == "limit cycle":
            cycles.append(point)
            coarse.append((float(v), x_new))
            x = x_new
            continue
        lo = float(v)
        while coarse:  # the lowest coarse cycle may be a fold's ghost: it must hold
            ok, state = held(*coarse[-1])
            if ok:
                break
            lo = coarse.pop()[0]
            cycles = [c for c in cycles if c.speed != lo]
        if coarse:
            hi = coarse[-1][0]
            for _ in range(refine):
                mid = 0.5 * (lo + hi)
                p_mid, x_mid = limit_cycle(vehicle, mid, state, **options)
                ok, x_mid = held(mid, x_mid) if p_mid.branch == "limit cycle" else (False, x_mid)
                if ok:
                    cycles.append(p_mid)
                    hi, state = mid, x_mid
                else:
                    lo = mid
            fold = hi
        break
    centred = [
        CyclePoint(float(v), 0.0, None, centred_abscissa(vehicle, float(v)) < 0, "centred", ())
        for v in np.arange(vmin, vmax + 0.5 * step, step)
    ]
    branch = tuple(sorted(cycles, key=lambda c: c.speed)) + tuple(centred)
    settings = {"vmin": vmin, "vmax": vmax, "step": step, "refine": refine, "hold": hold, **run_settings(vehicle)}
    if not cycles:
        settings["note"] = f"no limit cycle at {vmax:g} m/s from the disturbance"
    elif fold is None:
        settings["note"] = f"the limit cycle persists down to {vmin:g} m/s"
    return NonlinearCriticalSpeed("continuation", v_lin, fold, branch, {}, settings)
