"""The hunting motion followed down in speed by constant-speed simulations, where it is not a periodic orbit.

On S1002/60E1 the hunting of coach17 at high speed (the leading bogie in flange contact) is a torus
or an irregular motion, not a periodic orbit the shooting converges to, and its amplitude wanders by a
factor of two within a few seconds. :func:`walk` follows it down from ``vmax`` in steps of ``step``,
each speed started from the last state of the one above (the motion an engineer sees when a test
train slows down in steps), and bisects the speed at which it is lost. Whether this motion is kept at a speed
depends on the state it enters that speed with, so the walk ends only where the speed one resolution
below its lowest loses the hunting entered from the lowest speed's own state (a bisection's loss entered
from a higher speed's state is tried again from there, and the walk goes on down while it is kept).
Unlike the settling of :func:`~railhunt.nonlinear.limitcycle.limit_cycle` (two windows within 2 %, or
three falling windows whose Aitken extrapolation is near zero), a wandering amplitude never counts as a
decay here: the motion is lost only when a window's amplitude falls below ``floor`` within a 60 s constant-speed run
(:func:`settle`).

Each hunting speed is cut by a Poincare section (:func:`~railhunt.nonlinear.limitcycle.poincare_section`)
that says whether it is periodic or quasi-periodic there; :func:`~railhunt.nonlinear.critical.path`
starts the hunting branch of the path following from the lowest one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railhunt.nonlinear.bifurcation import CyclePoint, initial_state
from railhunt.nonlinear.limitcycle import Section, poincare_section
from railhunt.nonlinear.simulate import integrate
from railhunt.response.track import FlatTrack

__all__ = ["Walk", "falls", "settle", "walk"]


@dataclass(frozen=True, eq=False)
class Walk:
    """The hunting motion followed down in speed.

    Attributes
    ----------
    points : tuple of CyclePoint
        The hunting motion at each speed where it persists (``branch`` "quasi-periodic" or "periodic"
        by its section), highest speed first.
    lowest : float or None
        The lowest speed at which the hunting persists, m/s (None if there is none at ``vmax``).
    lost : float or None
        The highest speed below ``lowest`` at which it was lost, m/s (None if it persists to ``vmin``).
    section : Section or None
        The Poincare section of the motion at ``lowest``.
    state : numpy.ndarray or None
        The last state of the motion at ``lowest`` (on the hunting motion).
    settings : dict
        ``vmin``, ``vmax``, ``step``, ``refine``, ``floor``, ``window``, ``duration`` (SI).
    """

    points: tuple[CyclePoint, ...]
    lowest: float | None
    lost: float | None
    section: Section | None
    state: np.ndarray | None
    settings: dict

    @property
    def kind(self) -> str | None:
        """The kind of the motion at ``lowest``: ``"periodic"`` or ``"quasi-periodic"`` (None without one)."""
        return None if self.section is None else self.section.kind

    def to_dict(self) -> dict:
        """``lowest``, ``lost``, ``kind``, the points and the section at ``lowest``, JSON-ready."""
        return {
            "lowest": self.lowest,
            "lost": self.lost,
            "kind": self.kind,
            "section": None if self.section is None else self.section.to_dict(),
            "points": [p.to_dict() for p in self.points],
            "settings": dict(self.settings),
        }


def falls(history: list[float], significant: float = 0.01) -> bool:
    """Whether the last window amplitudes fall away from any cycle (the one test of a lost motion, with the floor).

    A fall counts when the last four fall one after the other (a0 > a1 > a2 > a3: an irregular cycle
    wanders up and down) and a1 - a3 exceeds ``significant`` of a3 (below that, window sampling). It
    leads away from a cycle when it does not slow
    down (a3 - 2 a2 + a1 <= 0: leaving a fold's ghost) or when it slows down geometrically towards
    (near) zero: Aitken's delta-squared extrapolation a3 - (a3 - a2)^2 / (a3 - 2 a2 + a1) below a
    quarter of a3 (the decay of the centred running). A fall that slows down towards a positive
    amplitude is the convergence to a smaller cycle.

    Parameters
    ----------
    history : list of float
        The window amplitudes so far, oldest first, m.
    significant : float
        The smallest relative fall over the last three windows that counts.

    Returns
    -------
    bool
        True when the motion is leaving any cycle.

    Examples
    --------
    >>> falls([7.0e-3, 6.9e-3, 6.8e-3, 6.7e-3]), falls([7.0e-3, 6.0e-3, 5.6e-3, 5.5e-3])
    (True, False)
    """
    if len(history) < 4:
        return False
    a0, a1, a2, a3 = history[-4:]
    if not (a0 > a1 > a2 > a3) or a1 - a3 <= significant * a3:
        return False
    d = a3 - 2 * a2 + a1
    return d <= 0 or a3 - (a3 - a2) ** 2 / d < 0.25 * a3


def settle(
    vehicle,
    v: float,
    x0,
    *,
    floor: float = 2e-4,
    window: float = 5.0,
    duration: float = 60.0,
    method="ROS34PW2",
    ghost: bool = True,
):
    """Run at ``v`` from ``x0`` window by window: whether the hunting motion persists, and the last state.

    The criterion is that of a constant-speed test run of ``duration`` s (issue 23: 60 s): the motion is
    lost when a window's amplitude of the leading wheelset (half its peak-to-peak) falls below ``floor``
    (the motion has left the hunting for the centred running or a cycle smaller than ``floor``), or when
    the windows fall away from any cycle (:func:`falls`, the stepped continuation's hold test too); it
    persists when it is still above ``floor`` after ``duration``. Near the
    speed at which the hunting ends the decay is slow (the ghost of a saddle-node) but steady, window
    after window, so a run ends early as hunting only when its last three windows agree within 1 %
    (settled) or do not fall one after the other (a wandering amplitude, as of a torus, is no decay).

    Parameters
    ----------
    vehicle : Vehicle
        The nonlinear vehicle.
    v : float
        Speed, m/s.
    x0 : numpy.ndarray
        The initial state.
    floor : float
        A window whose amplitude is below this is no hunting, m.
    window : float
        Length of a window, s.
    duration : float
        Longest run, s.
    method : str
        The integrator.
    ghost : bool
        Apply the fall test (:func:`falls`) as well as the floor: for a periodic hunting cycle, whose
        slow decay below its fold would otherwise pass for hunting. A quasi-periodic motion's amplitude
        drifts for many windows as it adapts to a lower speed, which the fall test reads as a loss
        (coach17, S1002/60E1, Polach with the spin as creepage: lost at 33.75 m/s, where 60 s runs keep it
        down to 24.5 m/s), so for it only the floor counts (``ghost=False``).

    Returns
    -------
    hunting : bool
    amplitudes : list of float
        Every window's amplitude of the leading wheelset, m.
    state : numpy.ndarray
        The last state.
    """
    x, amps = np.asarray(x0, float), []
    for _ in range(max(1, int(round(duration / window)))):
        r = integrate(vehicle, v, FlatTrack(), window, 2e-3, x0=x, method=method)
        x = r.state[-1]
        amps.append(0.5 * float(np.ptp(r.wheelrail["u"][:, 0])))
        if amps[-1] < floor or (ghost and falls(amps)):  # below the floor, or leaving a fold's ghost
            return False, amps, x
        if len(amps) >= 3:
            a1, a2, a3 = amps[-3:]
            if max(a1, a2, a3) - min(a1, a2, a3) <= 0.01 * a1 or not a3 < a2 < a1:  # settled, or not decaying
                return True, amps, x
    return True, amps, x


def walk(
    vehicle,
    vmin: float,
    vmax: float,
    step: float,
    *,
    disturbance: dict | None = None,
    refine: int = 4,
    floor: float = 2e-4,
    window: float = 5.0,
    duration: float = 60.0,
    method: str = "ROS34PW2",
    ghost: bool = True,
    progress=None,
) -> Walk:
    """Follow the hunting motion from ``vmax`` down in steps of ``step`` and bisect where it is lost.

    Each speed is entered from the last state of the lowest speed kept so far. Where the bisection's
    last loss was entered from the state of a higher speed than the lowest one kept, that speed is run
    again from the lowest one's state; while it is kept there, the walk goes on down in steps of the
    resolution ``step / 2**refine``, each from the state just above, until a speed is lost (or ``vmin`` is
    passed: ``lost`` None). Each of those runs may take ``duration``; on coach17 it took one to four.

    Parameters
    ----------
    vehicle : Vehicle
        The nonlinear vehicle.
    vmin, vmax, step : float
        Speed range and step, m/s.
    disturbance : dict, optional
        Initial displacements at ``vmax`` (default 6 mm of the leading wheelset).
    refine : int
        Bisection steps where the motion is lost (resolution ``step / 2**refine``).
    floor, window, duration, method, ghost
        As for :func:`settle`.
    progress : callable, optional
        ``progress(speed, hunting, amplitude)`` after each run, and ``progress(vmax, None, None)`` once before
        the first.

    Returns
    -------
    Walk
    """
    opts = {"floor": floor, "window": window, "duration": duration, "method": method, "ghost": ghost}
    x = initial_state(vehicle, disturbance)
    if progress:
        progress(float(vmax), None, None)
    points, last, lost = [], None, None

    def run(v, x0):
        hunting, amps, x1 = settle(vehicle, v, x0, **opts)
        if progress:
            progress(v, hunting, amps[-1])
        return hunting, amps, x1

    for v in np.arange(vmax, vmin - 0.5 * step, -step):
        hunting, amps, x_new = run(float(v), x if last is None else last[1])
        if not hunting:
            if last is None:
                break
            lo, hi = float(v), last[0]
            lost_from = last[0]  # the speed whose state the loss at lo was started from
            for _ in range(refine):
                mid = 0.5 * (lo + hi)
                ok, amps, x_mid = run(mid, last[1])
                if ok:
                    points.append(CyclePoint(mid, amps[-1], None, True, "hunting", (), True))
                    hi, last = mid, (mid, x_mid)
                else:
                    lo, lost_from = mid, last[0]
            # the loss must hold from the lowest speed's own state: one entered from a higher speed's state
            # may have been lost where the hunting, entered from lower, persists (S1002/60E1, Polach: lost at
            # 24.375 m/s from 25 m/s, while 60 s at 24.29 m/s from 24.531 m/s keep it)
            resolution = step / 2**refine
            lost = lo
            while lost_from != last[0]:
                ok, amps, x_lo = run(lost, last[1])
                if not ok:
                    break
                points.append(CyclePoint(lost, amps[-1], None, True, "hunting", (), True))
                last = (lost, x_lo)
                lost, lost_from = lost - resolution, None  # the next speed down, from this state
                if lost < vmin - 1e-9:  # kept down to vmin
                    lost = None
                    break
            break
        points.append(CyclePoint(float(v), amps[-1], None, True, "hunting", (), True))
        last = (float(v), x_new)
    section = state = None
    if last is not None:
        section = poincare_section(vehicle, last[0], last[1], method=method)
        state = last[1]
    settings = {"vmin": vmin, "vmax": vmax, "step": step, "refine": refine, **opts}
    return Walk(
        tuple(sorted(points, key=lambda p: -p.speed)),
        None if last is None else last[0],
        lost,
        section,
        state,
        settings,
    )
