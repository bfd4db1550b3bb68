"""The bifurcation diagram of periodic orbits: branches from the Hopf point and from a given cycle.

:func:`diagram` starts a branch at the Hopf point of the equilibrium x = 0 (branch switching along
the critical eigenvector, :mod:`railhunt.nonlinear.pathfollow`) and, given a cycle (for instance a
simulated hunting cycle), a second branch through it, followed both ways unless it is a point of
the first branch. The nonlinear critical speed is the lowest parameter at which a stable periodic
orbit exists on these branches (both are connected to the hunting mode: one by the Hopf point, the
other by being the hunting cycle); where that lowest stable orbit ends at a fold or a period
doubling or Neimark-Sacker point, it is that point's parameter.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.folds import Event
from railhunt.nonlinear.orbit import Orbit, branch_tangent, orbit_from, scales, solve_cycle, solve_orbit
from railhunt.nonlinear.pathfollow import follow, hopf_point

__all__ = ["Diagram", "diagram", "combine", "hopf_start", "cycle_start", "lowest_stable"]


@dataclass(frozen=True, eq=False)
class Diagram:
    """Branches of periodic orbits, their bifurcations, the Hopf point and the nonlinear critical parameter.

    Attributes
    ----------
    hopf_speed : float or None
        Speed of the Hopf point of the centred running, m/s (None outside the range).
    hopf_period : float or None
        Period of the critical eigenvector's oscillation there, s.
    hopf_criticality : str or None
        ``"subcritical"``, ``"supercritical"`` or ``"degenerate"``.
    curvature : float or None
        (v(a) - v_H) / a**2 at the branch's first orbit, m/s per m**2 (its sign gives the criticality).
    orbits : tuple of Orbit
        Every converged orbit, branch by branch, in order along each branch.
    events : tuple of Event
        Folds, period doublings, Neimark-Sacker points, corners and ends.
    critical_speed : float or None
        The nonlinear critical speed: the lowest speed of a stable orbit on a branch connected to the
        hunting mode, m/s.
    critical_amplitude : float or None
        The leading wheelset's amplitude there, m.
    notes : tuple of str
        What the continuation could not do (a branch that stopped, a start that did not converge).
    settings : dict
        The continuation's settings.
    """

    hopf_speed: float | None
    hopf_period: float | None
    hopf_criticality: str | None  # "subcritical" | "supercritical" | "degenerate"
    curvature: float | None  # (v(a) - v_H) / a^2 at the first orbit
    orbits: tuple[Orbit, ...]
    events: tuple[Event, ...]
    critical_speed: float | None
    critical_amplitude: float | None
    notes: tuple[str, ...] = ()
    settings: dict = field(default_factory=dict)

    @property
    def folds(self) -> list[float]:
        """Parameters of the folds (saddle-nodes of cycles), in increasing order."""
        return sorted(e.speed for e in self.events if e.kind == "fold")

    def branch(self, label: str) -> tuple[Orbit, ...]:
        """The orbits of one branch, in order along it.

        Parameters
        ----------
        label : str
            ``"hopf"`` or ``"cycle"`` (or ``"cycle up"``).

        Returns
        -------
        tuple of Orbit
        """
        return tuple(o for o in self.orbits if o.branch == label)

    def to_dict(self) -> dict:
        """The fields (orbits and events by their ``to_dict()``, ``folds``), JSON-ready."""
        return {
            "hopf_speed": self.hopf_speed,
            "hopf_period": self.hopf_period,
            "hopf_criticality": self.hopf_criticality,
            "curvature": self.curvature,
            "critical_speed": self.critical_speed,
            "critical_amplitude": self.critical_amplitude,
            "folds": self.folds,
            "events": [e.to_dict() for e in self.events],
            "orbits": [o.to_dict() for o in self.orbits],
            "notes": list(self.notes),
            "settings": dict(self.settings),
        }


def hopf_start(system, hopf, amplitude: float, v_scale: float, rtol: float = 1e-7):
    """The first orbit of the branch born at the Hopf point, with the amplitude of the reference state fixed.

    Parameters
    ----------
    system : System
        The autonomous system.
    hopf : tuple
        :func:`~railhunt.nonlinear.pathfollow.hopf_point`'s (v_H, omega, q, side).
    amplitude : float
        The reference state's value at the section (its maximum), small.
    v_scale : float
        Scale of the parameter in the arclength norm.
    rtol : float
        Tolerance of the integration.

    Returns
    -------
    orbit : Orbit
        The orbit with its tangent (towards growing amplitude).
    criticality : str
        "subcritical" (the small cycles lie where the equilibrium is stable), "supercritical" or "degenerate".
    curvature : float
        dv/d(a^2) of the branch at its first orbit (from its tangent).
    """
    vh, omega, q, side = hopf
    dim, ref = system.dim, system.reference
    x0 = amplitude * q.real
    T0 = 2 * np.pi / omega
    fr = system.f(x0, vh)
    dg = np.zeros(dim + 2)
    dg[ref] = 1.0
    sol = solve_orbit(system, np.concatenate([x0, [T0, vh]]), (x0, fr), (lambda z: z[ref] - amplitude, dg), rtol=rtol)
    if sol is None:
        raise RailhuntError(f"no periodic orbit of amplitude {amplitude:g} near the Hopf point at {vh:g}")
    z, shot, A, _ = sol
    D = scales(system, T0, v_scale)
    row = np.zeros(dim + 2)
    row[ref] = 1.0
    t = branch_tangent(A, row, D)
    if t[ref] < 0:
        t = -t
    o = orbit_from(system, z, shot, t, "hopf")
    # the branch direction dv/da at the first orbit (its tangent), not v(a) - v_H: at a small amplitude
    # the integration's error in the linear damping shifts v(a) by more than the nonlinear terms do
    dv_da = (t[-1] / D[-1]) / (t[ref] / D[ref])
    curvature = dv_da / (2 * amplitude)  # v ~ v_H + curvature a^2
    scale = float(system.state_scale[ref])
    if abs(curvature) * scale**2 < 1e-4 * max(1.0, abs(vh)):  # v moves by < 1e-4 v_H over one state scale
        crit = "degenerate"
    else:
        crit = "supercritical" if curvature * side > 0 else "subcritical"
    return o, crit, float(curvature)


def cycle_start(system, x0, period: float, v: float, v_scale: float, rtol: float = 1e-7, label: str = "cycle"):
    """The orbit through (near) ``x0`` at fixed parameter ``v``, with its tangent towards lower v.

    Newton's method first; where it diverges (a guess outside its basin), Levenberg-Marquardt
    (:func:`~railhunt.nonlinear.orbit.solve_cycle`) and Newton from its solution.

    Parameters
    ----------
    system : System
        The autonomous system.
    x0 : numpy.ndarray
        A state on (or near) the cycle.
    period : float
        Its period estimate.
    v : float
        The parameter.
    v_scale : float
        Scale of the parameter in the arclength norm.
    rtol : float
        Tolerance of the integration.
    label : str
        The branch's label.

    Returns
    -------
    Orbit
    """
    dim = system.dim
    x0 = np.asarray(x0, float)
    dg = np.zeros(dim + 2)
    dg[dim + 1] = 1.0
    sol = solve_orbit(
        system,
        np.concatenate([x0, [period, v]]),
        (x0, system.f(x0, v)),
        (lambda z: z[dim + 1] - v, dg),
        rtol=rtol,
        max_iter=15,  # a simulated state and a measured period are a rougher guess than a predictor
    )
    if sol is None:  # outside Newton's basin: Levenberg-Marquardt, then Newton from its solution
        z = solve_cycle(system, x0, period, v, rtol=rtol)
        if z is not None:
            sol = solve_orbit(system, z, (z[:dim], system.f(z[:dim], v)), (lambda z: z[dim + 1] - v, dg), rtol=rtol)
    if sol is None:
        raise RailhuntError(f"the starting cycle at {v:g} (period {period:g}) does not converge to a periodic orbit")
    z, shot, A, _ = sol
    t = branch_tangent(A, dg * 0 + np.eye(dim + 2)[dim + 1], scales(system, period, v_scale))
    if t[-1] > 0:
        t = -t
    return orbit_from(system, z, shot, t, label)


def _on(branch, o: Orbit, rel: float = 0.02) -> bool:
    """Whether orbit ``o`` lies on ``branch`` (a segment bracketing its speed with an amplitude within ``rel``)."""
    for a, b in zip(branch[:-1], branch[1:]):
        if min(a.speed, b.speed) <= o.speed <= max(a.speed, b.speed):
            w = 0.0 if a.speed == b.speed else (o.speed - a.speed) / (b.speed - a.speed)
            if abs(a.amplitude + w * (b.amplitude - a.amplitude) - o.amplitude) <= rel * o.amplitude:
                return True
    return False


def lowest_stable(orbits, events):
    """The lowest speed with a stable orbit, and its amplitude; a bifurcation at that end replaces it.

    Parameters
    ----------
    orbits : sequence of Orbit
        The orbits of one or more branches.
    events : sequence of Event
        Their folds, period doublings and Neimark-Sacker points.

    Returns
    -------
    speed, amplitude : float or None
        The lowest stable orbit's speed (or the fold or Neimark-Sacker point that ends its stretch,
        just below it on its branch) and its amplitude; None without a stable orbit.
    """
    stable = [o for o in orbits if o.stable]
    if not stable:
        return None, None
    low = min(stable, key=lambda o: o.speed)
    events = [e for e in events if e.kind in ("fold", "period doubling", "Neimark-Sacker")]
    near = [e for e in events if abs(e.speed - low.speed) <= abs(low.speed) * 0.05 + 1e-12 and e.speed <= low.speed]
    # the bifurcation that ends the lowest stable stretch: the one just below it on its branch
    same = [e for e in near if e.branch == low.branch]
    if same:
        e = max(same, key=lambda e: e.speed)
        return e.speed, e.amplitude
    return low.speed, low.amplitude


def diagram(
    system,
    vmin: float,
    vmax: float,
    *,
    dv_max: float,
    v_scale: float = 1.0,
    amplitude: float | None = None,
    cycle=None,
    hopf=None,
    rtol: float = 1e-7,
    max_points: int = 300,
    progress=None,
    follow_hopf: bool = True,
    label: str = "cycle",
) -> Diagram:
    """The bifurcation diagram of periodic orbits of ``system`` in [vmin, vmax].

    Parameters
    ----------
    system : System
        The autonomous system (equilibrium at x = 0).
    vmin, vmax : float
        Parameter range; it must contain the Hopf point unless ``cycle`` is given.
    dv_max : float
        Largest parameter change per continuation step.
    v_scale : float
        Scale of the parameter in the arclength norm.
    amplitude : float, optional
        The first orbit's amplitude at the Hopf point (default 0.05 of the reference state's scale).
    cycle : (x0, period, v), optional
        A cycle to start a second branch from.
    hopf : tuple, optional
        The Hopf point, as :func:`~railhunt.nonlinear.pathfollow.hopf_point` gives it (default: found in the range).
    rtol : float
        Tolerance of the integration.
    max_points : int
        Largest number of points per branch.
    progress : callable, optional
        ``progress(orbit)`` after each point.
    follow_hopf : bool
        Follow the branch from the Hopf point (False: only the branch through ``cycle``).
    label : str
        The label of the branch through ``cycle`` (its part towards higher parameters: ``label`` + " up").

    Returns
    -------
    Diagram
    """
    if not (np.isfinite(vmin) and np.isfinite(vmax) and vmin < vmax):
        raise RailhuntError(f"the range [{vmin!r}, {vmax!r}] is empty")
    if not (0 < dv_max <= vmax - vmin):
        raise RailhuntError(f"the step {dv_max:g} must be positive and at most the range {vmax - vmin:g}")
    hopf = hopf or hopf_point(system, vmin, vmax)
    if hopf is None and cycle is None:
        raise RailhuntError(f"no Hopf point in [{vmin:g}, {vmax:g}] and no starting cycle")
    scale = float(system.state_scale[system.reference])
    amplitude = amplitude or 0.05 * scale
    orbits, events, notes = [], [], []
    crit = curvature = None
    ds = 0.25 * dv_max / v_scale  # grows up to 16 ds (four speed steps in the scaled norm) where the corrector is easy
    kw = {"vmin": vmin, "vmax": vmax, "dv_max": dv_max, "v_scale": v_scale, "rtol": rtol, "max_points": max_points}
    if hopf is not None and follow_hopf:
        first, crit, curvature = hopf_start(system, hopf, amplitude, v_scale, rtol)
        pts, ev = follow(system, first, ds=ds, min_amplitude=0.5 * amplitude, progress=progress, **kw)
        orbits += pts
        events += ev
    start = None
    if cycle is not None:
        try:
            start = cycle_start(system, *cycle, v_scale, rtol, label)
        except RailhuntError as exc:
            if hopf is None or not follow_hopf:
                raise
            notes.append(f"{exc}: only the branch from the Hopf point is followed")
    if start is not None:
        hopf_branch = [o for o in orbits if o.branch == "hopf"]
        if hopf_branch and _on(hopf_branch, start):
            notes.append(f"the starting cycle at {start.speed:g} lies on the branch from the Hopf point")
        else:
            for name, sign in ((label, 1.0), (label + " up", -1.0)):
                o = Orbit(**{**start.__dict__, "tangent": sign * start.tangent, "branch": name})
                pts, ev = follow(system, o, ds=ds, min_amplitude=0.5 * amplitude, progress=progress, **kw)
                orbits += pts if sign > 0 else pts[1:]
                events += ev
    for e in events:
        if e.kind == "end":
            why = e.extra["reason"]  # every end of a branch says why (pathfollow.follow)
            notes.append(f"the {e.branch} branch stopped at {e.speed:.6g}, amplitude {e.amplitude:.3g}: {why}")
    v_c, a_c = lowest_stable(orbits, events)
    if v_c is not None and v_c <= vmin + 1e-9 * max(1.0, abs(vmin)):
        notes.append(f"a stable cycle persists down to {vmin:g}: the critical speed is below the range")
    return Diagram(
        hopf[0] if hopf else None,
        2 * np.pi / hopf[1] if hopf else None,
        crit,
        curvature,
        tuple(orbits),
        tuple(events),
        v_c,
        a_c,
        tuple(notes),
        {"vmin": vmin, "vmax": vmax, "dv_max": dv_max, "v_scale": v_scale, "rtol": rtol},
    )


def combine(first: Diagram, second: Diagram) -> Diagram:
    """One diagram of the branches of two (the Hopf point's data from the first), its critical parameter again.

    Parameters
    ----------
    first, second : Diagram
        Diagrams of the same system and range (e.g. a second branch started elsewhere).

    Returns
    -------
    Diagram
    """
    orbits, events = first.orbits + second.orbits, first.events + second.events
    v_c, a_c = lowest_stable(orbits, events)
    notes = first.notes + tuple(n for n in second.notes if n not in first.notes)
    return Diagram(
        first.hopf_speed, first.hopf_period, first.hopf_criticality, first.curvature, orbits, events, v_c, a_c,
        notes, first.settings,
    )  # fmt: skip
