"""Stepped continuation of the limit cycle (as DYTSI does): down in speed from a settled cycle, bisecting the fold."""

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
from railhunt.nonlinear.limitcycle import limit_cycle

__all__ = ["continuation"]


def _check_range(vmin, vmax, step):
    for name, x in (("vmin", vmin), ("vmax", vmax), ("step", step)):
        if not (math.isfinite(x) and x > 0):
            raise RailhuntError(f"{name} must be a positive speed in m/s, got {x!r}")
    if vmin >= vmax:
        raise RailhuntError(f"vmin {vmin:g} m/s must be below vmax {vmax:g} m/s")


def continuation(
    vehicle,
    vmin: float,
    vmax: float,
    step: float,
    *,
    disturbance: dict | None = None,
    refine: int = 4,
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
    v_lin = hopf_speed(vehicle, 1.0, max(vmax, 1.0) * 1.5)
    x = initial_state(vehicle, disturbance)
    speeds = np.arange(vmax, vmin - 0.5 * step, -step)
    cycles: list[CyclePoint] = []
    last = None  # (speed, state) of the lowest cycle so far
    fold = None
    for k, v in enumerate(speeds):
        point, x_new = limit_cycle(vehicle, float(v), x, **options)
        if progress:
            progress(k + 1, len(speeds))
        if point.branch == "limit cycle":
            cycles.append(point)
            last, x = (float(v), x_new), x_new
            continue
        if last is not None:
            lo, hi = float(v), last[0]
            for _ in range(refine):
                mid = 0.5 * (lo + hi)
                p_mid, x_mid = limit_cycle(vehicle, mid, last[1], **options)
                if p_mid.branch == "limit cycle":
                    cycles.append(p_mid)
                    hi, last = mid, (mid, x_mid)
                else:
                    lo = mid
            fold = hi
        break
    centred = [
        CyclePoint(float(v), 0.0, None, centred_abscissa(vehicle, float(v)) < 0, "centred", ())
        for v in np.arange(vmin, vmax + 0.5 * step, step)
    ]
    branch = tuple(sorted(cycles, key=lambda c: c.speed)) + tuple(centred)
    settings = {"vmin": vmin, "vmax": vmax, "step": step, "refine": refine, **run_settings(vehicle)}
    if not cycles:
        settings["note"] = f"no limit cycle at {vmax:g} m/s from the disturbance"
    elif fold is None:
        settings["note"] = f"the limit cycle persists down to {vmin:g} m/s"
    return NonlinearCriticalSpeed("continuation", v_lin, fold, branch, {}, settings)
