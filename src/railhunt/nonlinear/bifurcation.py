"""The bifurcation diagram as data: its points, the nonlinear critical-speed result and the Hopf point.

The centred running's stability at each speed is that of its linearisation: the eigenvalues of the
Jacobian of the nonlinear vehicle at the centred position. Its lowest loss of stability is the Hopf
point, the linear critical speed, from which the limit-cycle branch starts.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np
from scipy.optimize import brentq

from railhunt import display
from railhunt.errors import RailhuntError

__all__ = ["CyclePoint", "NonlinearCriticalSpeed", "centred_abscissa", "hopf_speed", "initial_state", "run_settings"]


def _plain(value):
    """``value`` JSON-ready: arrays and tuples as lists, results by their ``to_dict()``, dicts entry by entry."""
    if hasattr(value, "to_dict"):
        return value.to_dict()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def _fields_dict(obj) -> dict:
    return {f.name: _plain(getattr(obj, f.name)) for f in fields(obj)}


@dataclass(frozen=True)
class CyclePoint:
    """One point of the bifurcation diagram: a solution found at ``speed`` (m/s).

    ``amplitude`` is half the peak-to-peak lateral displacement of the leading wheelset relative to
    the track (m), ``amplitudes`` that of every wheelset, ``period`` the cycle's period (s, None for
    the centred running). ``settled`` is False when the integration windows ran out before the
    amplitude settled or died out (a slow decay, or a wandering cycle): such a point counts as a
    cycle but is not a converged one.

    Attributes
    ----------
    speed : float
        Speed, m/s.
    amplitude : float
        Half the peak-to-peak lateral displacement of the leading wheelset relative to the track, m.
    period : float or None
        The cycle's period, s (None for the centred running).
    stable : bool
        Whether the solution is stable.
    branch : str
        ``"limit cycle"`` or ``"centred"``.
    amplitudes : tuple of float
        Every wheelset's amplitude, m.
    settled : bool
        Whether the amplitude settled within the integration windows.
    largest_multiplier : float or None
        Path following: modulus of the largest nontrivial Floquet multiplier.
    """

    speed: float
    amplitude: float
    period: float | None
    stable: bool
    branch: str  # "limit cycle" | "centred"
    amplitudes: tuple[float, ...] = ()
    settled: bool = True
    largest_multiplier: float | None = None  # path following: the largest nontrivial Floquet multiplier's modulus

    def to_dict(self) -> dict:
        """The fields, JSON-ready."""
        return _fields_dict(self)


@dataclass(frozen=True)
class NonlinearCriticalSpeed:
    """Result of :func:`~railhunt.nonlinear.critical.continuation` or :func:`~railhunt.nonlinear.critical.ramp` (SI).

    Attributes
    ----------
    method : str
        ``"continuation"``, ``"ramp"`` or ``"path"``.
    linear_critical_speed : float or None
        The Hopf point of the nonlinear vehicle's linearisation, m/s.
    nonlinear_critical_speed : float or None
        The lowest speed with a limit cycle, m/s.
    branches : tuple of CyclePoint
        The limit cycles found (speed in m/s, amplitude in m).
    ramp : dict
        The deceleration ramp's record (method ``ramp``).
    settings : dict
        The run's settings.
    folds : tuple of float
        Speeds of the folds of the branch, m/s.
    hopf_criticality : str or None
        ``"subcritical"``, ``"supercritical"`` or ``"degenerate"`` (path following).
    events : tuple of dict
        What the path following met (folds, the Hopf point, an end).
    critical_amplitude : float or None
        The cycle's amplitude at the nonlinear critical speed, m.
    critical_kind : str or None
        Path following: ``"periodic"`` (the lowest stable periodic orbit) or ``"quasi-periodic"`` (the
        lowest speed of a hunting motion that is no periodic orbit, by stepped simulations, below it).
    periodic_critical_speed : float or None
        Path following: the lowest speed of a stable periodic orbit, m/s.
    neimark_sacker : tuple of float
        Path following: speeds of the Neimark-Sacker points (a complex pair of multipliers crossing
        the unit circle: a torus is born), m/s.
    small_cycle_speed : float or None
        Path following, where the hunting motion is apart from the branch born at the Hopf point (on
        S1002/60E1, a cycle inside the contact point's jump across the tread): the lowest speed of a
        stable orbit on that branch, m/s, reported beside the nonlinear critical speed, not as it.
    small_cycle_amplitude : float or None
        The leading wheelset's amplitude there, m.
    """

    method: str
    linear_critical_speed: float | None
    nonlinear_critical_speed: float | None
    branches: tuple[CyclePoint, ...] = ()
    ramp: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)
    folds: tuple[float, ...] = ()
    hopf_criticality: str | None = None  # "subcritical" | "supercritical" | "degenerate" (path following)
    events: tuple[dict, ...] = ()
    critical_amplitude: float | None = None
    critical_kind: str | None = None  # "periodic" | "quasi-periodic" (path following)
    periodic_critical_speed: float | None = None
    neimark_sacker: tuple[float, ...] = ()
    small_cycle_speed: float | None = None
    small_cycle_amplitude: float | None = None

    def __repr__(self) -> str:
        return display.nonlinear_text(self)

    def _repr_html_(self) -> str:
        return display.nonlinear_html(self)

    @property
    def fold_speed(self) -> float | None:
        """The nonlinear critical speed (the fold of the cycle branch), m/s."""
        return self.nonlinear_critical_speed

    def comparison(self, reference) -> dict | None:
        """This result's critical speed against ``reference``'s (the path following's, the definition).

        Parameters
        ----------
        reference : NonlinearCriticalSpeed
            The result by the definition (the lowest stable cycle of the path following).

        Returns
        -------
        dict or None
            ``method``, ``speed``, ``reference_method``, ``reference_speed`` (m/s), ``difference`` (m/s,
            this minus the reference), ``percent``, ``side`` ("below", "above" or "equal" to 1e-3 m/s) and
            ``text`` (the line of :meth:`against`); None when either has no critical speed.
        """
        a, b = self.nonlinear_critical_speed, reference.nonlinear_critical_speed
        if a is None or b is None:
            return None
        diff = a - b
        side = "equal" if abs(diff) < 1e-3 else ("below" if diff < 0 else "above")
        text = (
            f"{self.method}: {a:.3f} m/s, {diff:+.3f} m/s ({100 * diff / b:+.2f} %) {side} "
            f"the {reference.method}'s {b:.3f} m/s"
        )
        return {
            "method": self.method,
            "speed": a,
            "reference_method": reference.method,
            "reference_speed": b,
            "difference": diff,
            "percent": 100 * diff / b,
            "side": side,
            "text": text,
        }

    def against(self, reference) -> str | None:
        """How this result's critical speed compares with ``reference``'s (the path following's), one line.

        Parameters
        ----------
        reference : NonlinearCriticalSpeed
            The result by the definition (the lowest stable cycle of the path following).

        Returns
        -------
        str or None
            None when either has no critical speed.
        """
        c = self.comparison(reference)
        return None if c is None else c["text"]

    def to_dict(self) -> dict:
        """The fields (and ``fold_speed``, ``hopf_speed``), JSON-ready."""
        return {**_fields_dict(self), "fold_speed": self.fold_speed, "hopf_speed": self.linear_critical_speed}


def centred_abscissa(vehicle, v: float) -> float:
    """The largest real part of the eigenvalues of the Jacobian at the centred position, 1/s.

    Parameters
    ----------
    vehicle : Vehicle
        The nonlinear vehicle.
    v : float
        Speed, m/s.

    Returns
    -------
    float
        Negative where the centred running is stable, 1/s.
    """
    J = vehicle.jacobian(np.zeros(vehicle.n_states), np.zeros(len(vehicle.model.inputs)), v)
    return float(np.max(np.linalg.eigvals(J).real))


def hopf_speed(vehicle, vmin: float = 1.0, vmax: float = 150.0, step: float = 0.5) -> float | None:
    """The lowest speed at which the centred running loses stability (linearisation at the centre), m/s.

    Parameters
    ----------
    vehicle : Vehicle
        The nonlinear vehicle.
    vmin, vmax, step : float
        Sweep of the spectral abscissa of the Jacobian at the centre, refined by Brent's method.

    Returns
    -------
    float or None
        None if the centred running is stable up to ``vmax``.

    Examples
    --------
    >>> import railhunt
    >>> from railhunt.nonlinear.vehicle import vehicle
    >>> m = railhunt.load_model("wheelset")
    >>> round(hopf_speed(vehicle(m, m.parameters()), 30.0, 100.0), 2)  # the linear critical speed
    63.87
    """
    speeds = np.arange(vmin, vmax + 0.5 * step, step)
    prev = None
    for v in speeds:
        s = centred_abscissa(vehicle, float(v))
        if prev is not None and prev[1] < 0 <= s:
            return float(brentq(lambda x: centred_abscissa(vehicle, x), prev[0], float(v), xtol=1e-4))
        if prev is None and s >= 0:
            return float(v)
        prev = (float(v), s)
    return None


def initial_state(vehicle, disturbance: dict | None) -> np.ndarray:
    """The state [q, q'] of the centred vehicle with the displacements of ``disturbance``.

    Parameters
    ----------
    vehicle : Vehicle
        The nonlinear vehicle.
    disturbance : dict or None
        Coordinate name -> displacement (m or rad); None or empty: 6 mm of the leading wheelset's
        lateral coordinate.

    Returns
    -------
    numpy.ndarray
        The initial state, 2 n entries (SI).
    """
    coords = vehicle.model.coordinates
    x = np.zeros(vehicle.n_states)  # [q, q', z]: the massless nodes z of a first-order model last
    for name, value in (disturbance or {coords[int(vehicle.wheelrail.iy[0])]: 0.006}).items():
        if name not in coords:
            raise RailhuntError(f"disturbance: unknown coordinate {name!r} of model {vehicle.model.name!r}")
        x[coords.index(name)] = float(value)
    return x


def run_settings(vehicle) -> dict:
    """The wheel-rail settings of ``vehicle`` a result records: contact, creep law, friction, flange.

    Parameters
    ----------
    vehicle : Vehicle
        The nonlinear vehicle.

    Returns
    -------
    dict
        ``contact`` (name), ``creep`` (law), ``friction`` (coefficient), ``flange`` (kind).
    """
    wr = vehicle.wheelrail
    return {"contact": wr.geometry.name, "creep": wr.law, "friction": wr.mu, "flange": wr.flange}
