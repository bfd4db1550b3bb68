"""The nonlinear critical speed by a deceleration ramp (as GENSYS finds it): where the oscillation dies out."""

from __future__ import annotations

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.bifurcation import NonlinearCriticalSpeed, hopf_speed, initial_state, run_settings
from railhunt.nonlinear.simulate import integrate
from railhunt.response.track import FlatTrack

__all__ = ["ramp"]


def ramp(
    vehicle,
    vstart: float,
    vend: float,
    rate: float = 0.2,
    *,
    settle: float = 4.0,
    threshold: float | None = None,
    fraction: float = 0.5,
    disturbance: dict | None = None,
    dt: float = 2e-3,
    **options,
) -> NonlinearCriticalSpeed:
    """Nonlinear critical speed by a deceleration ramp from ``vstart`` to ``vend`` at ``rate`` (m/s^2).

    The vehicle first runs ``settle`` s at ``vstart`` from the disturbance (the cycle forms), then
    decelerates. The nonlinear critical speed is the speed at which the leading wheelset's amplitude
    per half cycle (its peaks of |u|) falls below ``threshold`` (m) for good; by default the threshold
    is ``fraction`` of the amplitude at the start of the ramp (the collapse after the fold, not the
    slow decay that follows, is what is detected). The ramp lags the fold by about the rate times
    the time the collapse takes: slower ramps are more accurate.

    Parameters
    ----------
    vehicle : NonlinearVehicle
        The nonlinear vehicle.
    vstart, vend : float
        Speeds at the start and end of the ramp, m/s (vstart > vend > 0).
    rate : float, optional
        Deceleration, m/s^2.
    settle : float, optional
        Time run at ``vstart`` before the ramp, s.
    threshold : float, optional
        Amplitude below which the cycle counts as collapsed, m (default: ``fraction`` of the settled amplitude).
    fraction : float, optional
        Default threshold as a fraction of the amplitude at the start of the ramp.
    disturbance : dict, optional
        Coordinate name -> initial displacement (m or rad); default 6 mm lateral offset of the leading wheelset.
    dt : float, optional
        Time step, s.
    **options
        Keyword arguments of :func:`railhunt.nonlinear.simulate.integrate`.

    Returns
    -------
    NonlinearCriticalSpeed
        The linear (Hopf) critical speed and the nonlinear one, m/s (None when the oscillation persists
        down to ``vend`` or never forms), with the peak amplitudes (m) against speed (m/s) along the ramp.
    """
    if not (vstart > vend > 0 and rate > 0):
        raise RailhuntError(f"ramp: need vstart > vend > 0 and rate > 0 (got {vstart}, {vend}, {rate})")
    v_lin = hopf_speed(vehicle, 1.0, vstart * 1.5)
    x = initial_state(vehicle, disturbance)
    r0 = integrate(vehicle, vstart, FlatTrack(), settle, dt, x0=x, **options)
    duration = (vstart - vend) / rate
    r = integrate(vehicle, vstart, FlatTrack(), duration, dt, x0=r0.state[-1], deceleration=rate, **options)
    u = np.abs(r.wheelrail["u"][:, 0])
    peaks = np.flatnonzero((u[1:-1] > u[:-2]) & (u[1:-1] >= u[2:])) + 1
    if threshold is None:
        u0 = np.abs(r0.wheelrail["u"][:, 0])
        threshold = fraction * float(u0[u0.size // 2 :].max())
    speeds = r.speeds
    v_nl = None
    if peaks.size:
        above = u[peaks] >= threshold
        if above.any() and not above[-1]:
            last_above = np.flatnonzero(above)[-1]
            v_nl = float(speeds[peaks[last_above + 1]]) if last_above + 1 < peaks.size else None
    settings = {"vstart": vstart, "vend": vend, "rate": rate, "settle": settle, "threshold": threshold}
    settings.update(run_settings(vehicle))
    if peaks.size and np.all(u[peaks] >= threshold):
        settings["note"] = f"the oscillation persists down to {vend:g} m/s"
    ramp_data = {"speed": speeds[peaks], "amplitude": u[peaks]}
    return NonlinearCriticalSpeed("ramp", v_lin, v_nl, (), ramp_data, settings)
