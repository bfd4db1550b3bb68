"""The nonlinear critical speed by a deceleration ramp (as GENSYS finds it): where the oscillation dies out.

A slow ramp down in speed follows the stable hunting cycle to its fold (the saddle-node of cycles)
and loses it some way below: the slow passage through a saddle-node (Haberman 1979, "Slowly varying
jump and transition phenomena associated with algebraic bifurcation problems", SIAM J. Appl. Math.
37, 69-106). Near the fold the amplitude equation is x' = (v - v_f) / V - x^2 / X (x the amplitude
less the fold's, V and X scales); with v = v_f - a t its solution is Airy's, and in the normal
form's units (x' = -e t - x^2) the motion

- crosses the fold's amplitude at a delay ``|a1'|`` e^(2/3) = 1.0188 e^(2/3) (the first zero of Ai'),
- collapses (x -> -infinity) at ``|a1|`` e^(2/3) = 2.3381 e^(2/3) (the first zero of Ai),

then falls at the centred running's rate to any lower threshold. The lag of the speed at which the
envelope falls below a threshold therefore scales as rate^(2/3) for a slow ramp, with the smallest
constant for the threshold at the fold's amplitude, the smallest amplitude a stable hunting cycle
has (:func:`loss_speed`, ``threshold``). ``tests/nonlinear_ramp_test.py`` checks both constants on
the normal form r' = r (mu + r^2 - r^4).

The ramp must start on the cycle: near the fold the cycle attracts slowly (coach17 on conical
wheels: a Floquet multiplier of 0.994 per 0.41 s period, a relaxation time of about 70 s), and a
ramp started from a disturbance that has not settled measures its transient, not the fold. By
default the vehicle first runs at ``vstart`` until the amplitude settles.
"""

from __future__ import annotations

import math

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.bifurcation import NonlinearCriticalSpeed, hopf_speed, initial_state, run_settings
from railhunt.nonlinear.limitcycle import limit_cycle
from railhunt.nonlinear.simulate import integrate
from railhunt.response.track import FlatTrack

__all__ = ["against_definition", "against_fold_amplitude", "envelope", "loss_speed", "ramp"]


def envelope(speeds, u) -> tuple[np.ndarray, np.ndarray]:
    """The peaks of ``|u|`` (one per half cycle) and the speeds at which they occur.

    Parameters
    ----------
    speeds : array_like
        Speed at each sample of the ramp, m/s.
    u : array_like
        The leading wheelset's lateral displacement relative to the track at each sample, m.

    Returns
    -------
    speed : numpy.ndarray
        Speeds of the peaks, m/s.
    amplitude : numpy.ndarray
        The peaks of ``|u|``, m.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 401)
    >>> s, a = envelope(30.0 - t, 0.005 * np.sin(2 * np.pi * 4 * t))
    >>> len(a), float(a.min().round(6))
    (8, 0.005)
    """
    speeds, u = np.asarray(speeds, float), np.abs(np.asarray(u, float))
    peaks = np.flatnonzero((u[1:-1] > u[:-2]) & (u[1:-1] >= u[2:])) + 1
    return speeds[peaks], u[peaks]


def loss_speed(speed, amplitude, threshold: float) -> float | None:
    """The speed of the first peak after the envelope falls below ``threshold`` for good.

    Parameters
    ----------
    speed, amplitude : array_like
        The envelope of a ramp (:func:`envelope`): speeds (m/s) and peaks (m), in time order.
    threshold : float
        Amplitude below which the hunting counts as lost, m.

    Returns
    -------
    float or None
        m/s; None when the envelope never reaches the threshold or never falls below it for good.

    Examples
    --------
    >>> loss_speed([25.0, 24.0, 23.0, 22.0], [0.007, 0.006, 0.002, 0.001], 0.005)
    23.0
    """
    speed, amplitude = np.asarray(speed, float), np.asarray(amplitude, float)
    if not (math.isfinite(threshold) and threshold > 0):
        raise RailhuntError(f"ramp: the threshold must be a positive amplitude in m, got {threshold!r}")
    above = amplitude >= threshold
    if not above.any() or above[-1]:
        return None
    return float(speed[np.flatnonzero(above)[-1] + 1])


def _settle(vehicle, vstart, x, settle, dt, options):
    """The state after settling at ``vstart``, the settled amplitude (m), whether it settled and whether it died."""
    if settle is not None:  # a fixed time, s
        r0 = integrate(vehicle, vstart, FlatTrack(), settle, dt, x0=x, **options)
        u0 = np.abs(r0.wheelrail["u"][:, 0])
        return r0.state[-1], float(u0[u0.size // 2 :].max()), None, False
    # windows of 4 s until two agree to 0.5 % (at most 120 s): near the fold the cycle attracts slowly
    point, state = limit_cycle(vehicle, vstart, x, window=4.0, max_windows=30, tol=5e-3, dt=dt, **options)
    cycle = point.branch == "limit cycle"
    return state, point.amplitude, cycle and point.settled, not cycle


def ramp(
    vehicle,
    vstart: float,
    vend: float,
    rate: float = 0.2,
    *,
    settle: float | None = None,
    threshold: float | None = None,
    fraction: float = 0.5,
    disturbance: dict | None = None,
    x0=None,
    dt: float = 2e-3,
    progress=None,
    **options,
) -> NonlinearCriticalSpeed:
    """Nonlinear critical speed by a deceleration ramp from ``vstart`` to ``vend`` at ``rate`` (m/s^2).

    The vehicle first runs at ``vstart`` from the disturbance until the cycle settles (or for
    ``settle`` s), then decelerates. The nonlinear critical speed is the speed at which the leading
    wheelset's amplitude per half cycle (its peaks of ``|u|``) falls below ``threshold`` (m) for good
    (:func:`loss_speed`); by default the threshold is ``fraction`` of the settled amplitude at
    ``vstart``. With ``threshold`` the fold's amplitude (that of the path following's lowest stable
    cycle) the ramp's lag is the smallest of the slow passage, 1.0188 rate^(2/3) in the normal
    form's units against 2.3381 rate^(2/3) plus the fall time for a threshold far below it (see the
    module's docstring). The envelope is kept (``ramp``), so that :func:`loss_speed` gives the speed
    for another threshold without a second run (:func:`against_fold_amplitude`). The default stays a
    fraction of the settled amplitude: a ramp alone does not know the fold's amplitude, and a larger
    fixed fraction reads on the stable branch, above the fold, wherever the settled cycle is less than
    that fraction larger than the fold's. On coach17's conical wheels at 0.05 m/s^2 the default lies
    6.3-6.6 % below the path following's critical speed and the fold-amplitude reading 1.2-2.8 %
    (SHE, Polach, Kalker's linear law; ``tests/nonlinear_path_coach17_test.py``).

    Parameters
    ----------
    vehicle : NonlinearVehicle
        The nonlinear vehicle.
    vstart, vend : float
        Speeds at the start and end of the ramp, m/s (vstart > vend > 0).
    rate : float, optional
        Deceleration, m/s^2.
    settle : float, optional
        Time run at ``vstart`` before the ramp, s (default: until two 4 s windows' amplitudes agree to
        0.5 %, at most 120 s).
    threshold : float, optional
        Amplitude below which the cycle counts as lost, m (default: ``fraction`` of the settled amplitude).
    fraction : float, optional
        Default threshold as a fraction of the settled amplitude at ``vstart``.
    disturbance : dict, optional
        Coordinate name -> initial displacement (m or rad); default 6 mm lateral offset of the leading wheelset.
    x0 : array_like, optional
        The initial state instead of ``disturbance`` (SI, the vehicle's state vector): a state on a
        cycle at ``vstart`` (a periodic orbit of the path following, ``Orbit.x0``), so that the
        settling at ``vstart`` ends after its first two windows.
    dt : float, optional
        Time step, s.
    progress : callable, optional
        Called as ``progress(done, total, speed)`` after each tenth of the ramp (speed in m/s).
    **options
        Keyword arguments of :func:`railhunt.nonlinear.simulate.integrate`.

    Returns
    -------
    NonlinearCriticalSpeed
        The linear (Hopf) critical speed and the nonlinear one, m/s (None when the oscillation persists
        down to ``vend`` or never forms), with the envelope (``ramp``: ``speed`` in m/s, ``amplitude``
        in m, and the ``settled_amplitude``).
    """
    if not (vstart > vend > 0 and rate > 0):
        raise RailhuntError(f"ramp: need vstart > vend > 0 and rate > 0 (got {vstart}, {vend}, {rate})")
    v_lin = hopf_speed(vehicle, 1.0, vstart * 1.5)
    if x0 is None:
        x0 = initial_state(vehicle, disturbance)
    elif disturbance is not None:
        raise RailhuntError("ramp: give either a disturbance or an initial state x0, not both")
    else:
        x0 = np.array(x0, dtype=float)
        if x0.shape != (vehicle.n_states,):
            raise RailhuntError(f"ramp: x0 must be a state of {vehicle.n_states} entries, got shape {x0.shape}")
    x, settled_amplitude, settled, died = _settle(vehicle, vstart, x0, settle, dt, options)
    duration, parts = (vstart - vend) / rate, 10
    speed, u = [np.array([])], [np.array([])]
    for k in range(parts):  # in tenths, each from the last state, for the progress
        v0 = vstart - rate * duration * k / parts
        r = integrate(vehicle, v0, FlatTrack(), duration / parts, dt, x0=x, deceleration=rate, **options)
        x = r.state[-1]
        speed.append(r.speeds[1:] if k else r.speeds)
        u.append(r.wheelrail["u"][1:, 0] if k else r.wheelrail["u"][:, 0])
        if progress:
            progress(k + 1, parts, float(r.speeds[-1]))
    speeds, amplitudes = envelope(np.concatenate(speed), np.concatenate(u))
    criterion = "amplitude" if threshold is not None else f"{fraction:g} of the settled amplitude"
    if threshold is None:
        threshold = fraction * settled_amplitude
    v_nl = None if died or not threshold > 0 else loss_speed(speeds, amplitudes, threshold)
    settings = {"vstart": vstart, "vend": vend, "rate": rate, "settle": settle, "threshold": threshold}
    settings.update({"criterion": criterion, "settled_amplitude": settled_amplitude, **run_settings(vehicle)})
    notes = []
    if died:
        notes.append(f"no cycle at {vstart:g} m/s from the disturbance: the motion died out before the ramp")
    elif settled is False:
        notes.append(f"the motion at {vstart:g} m/s had not settled on a cycle when the ramp began")
    if amplitudes.size and np.all(amplitudes >= threshold):
        notes.append(f"the oscillation persists down to {vend:g} m/s")
    if notes:
        settings["note"] = "; ".join(notes)
    ramp_data = {"speed": speeds, "amplitude": amplitudes, "settled_amplitude": settled_amplitude}
    return NonlinearCriticalSpeed("ramp", v_lin, v_nl, (), ramp_data, settings)


def against_fold_amplitude(result, reference) -> dict | None:
    """A ramp's speed at the threshold of ``reference``'s fold amplitude, against ``reference``'s speed.

    The fold's amplitude (that of the lowest stable cycle of the path following) is the smallest
    amplitude any stable hunting cycle has: a motion below it is no hunting cycle at any speed. On
    the ramp's envelope it is the threshold of the smallest lag, 1.0188 rate^(2/3) in the normal form's
    units (see the module's docstring). The same run's envelope is read again (:func:`loss_speed`).

    Parameters
    ----------
    result : NonlinearCriticalSpeed
        A ramp's result (its envelope in ``ramp``).
    reference : NonlinearCriticalSpeed
        The path following's result (``nonlinear_critical_speed`` and ``critical_amplitude``).

    Returns
    -------
    dict or None
        :meth:`~railhunt.nonlinear.bifurcation.NonlinearCriticalSpeed.comparison`'s keys with
        ``threshold`` (m) and ``criterion`` "fold amplitude"; None without an envelope, when the
        reference's critical speed is no fold (a supercritical Hopf point: no amplitude to read at) or
        when the envelope never falls below it.
    """
    amplitude, env, v_ref = reference.critical_amplitude, result.ramp, reference.nonlinear_critical_speed
    at_a_fold = v_ref is not None and any(abs(f - v_ref) < 1e-3 for f in reference.folds)  # to the fold accuracy
    if not amplitude or not at_a_fold or env is None or len(env.get("amplitude", ())) == 0:
        return None
    speed = loss_speed(env["speed"], env["amplitude"], amplitude)
    at_fold = NonlinearCriticalSpeed("ramp", result.linear_critical_speed, speed)
    c = at_fold.comparison(reference)
    if c is None:
        return None
    c["text"] = c["text"].replace("ramp:", f"ramp below the fold's amplitude {amplitude * 1e3:.2f} mm:", 1)
    return {**c, "threshold": amplitude, "criterion": "fold amplitude"}


def against_definition(result, reference) -> dict | None:
    """A ramp's envelope read at the amplitude at which the definition loses the hunting, against ``reference``.

    Where the path following's critical speed is a fold, that amplitude is the fold's
    (:func:`against_fold_amplitude`: the smallest stable cycle). Where it
    is the lowest speed of a quasi-periodic hunting followed by constant-speed runs (the walk of
    :mod:`railhunt.nonlinear.hunting`), it is the walk's floor: the amplitude below which a run counts as
    lost. The same envelope is read again (:func:`loss_speed`), so a
    ramp that lags the definition's loss (a slow passage) lies below the reference.

    Parameters
    ----------
    result : NonlinearCriticalSpeed
        A ramp's result (its envelope in ``ramp``).
    reference : NonlinearCriticalSpeed
        The path following's result.

    Returns
    -------
    dict or None
        :meth:`NonlinearCriticalSpeed.comparison`'s keys with ``threshold`` (m) and ``criterion`` ("fold
        amplitude" or "walk floor"); None without an envelope, a reference speed or a crossing.
    """
    at_fold = against_fold_amplitude(result, reference)
    if at_fold is not None:
        return at_fold
    walk, env = reference.settings.get("hunting_walk"), result.ramp
    if reference.critical_kind != "quasi-periodic" or walk is None or env is None or not len(env.get("amplitude", ())):
        return None
    floor = float(walk.settings["floor"])
    speed = loss_speed(env["speed"], env["amplitude"], floor)
    c = NonlinearCriticalSpeed("ramp", result.linear_critical_speed, speed).comparison(reference)
    if c is None:
        return None
    c["text"] = c["text"].replace("ramp:", f"ramp below the walk's floor {floor * 1e3:.2f} mm:", 1)
    return {**c, "threshold": floor, "criterion": "walk floor"}
