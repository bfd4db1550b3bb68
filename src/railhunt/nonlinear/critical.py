"""The nonlinear critical speed: by path following (the default), by a speed ramp, by stepped continuation.

Hunting of a vehicle with saturating creep forces and real profiles is a limit cycle. Below the
linear critical speed (the Hopf point, where the centred running loses stability) a stable cycle
may coexist with the stable centred running (a subcritical Hopf bifurcation). railhunt's one
definition (True 1999, "On the theory of nonlinear dynamics and its applications in vehicle
systems dynamics", Vehicle System Dynamics 31, 393-421; Polach & Kaiser 2012, "Comparison of
methods analyzing bifurcation and hunting of complex rail vehicle models", J. Comput. Nonlinear
Dynam. 7, 041005): **the nonlinear critical speed is the lowest speed at which a stable periodic
solution exists on a branch connected to the hunting mode**, found by path following.

- **path** (:func:`path`): the bifurcation diagram by pseudo-arclength continuation of periodic
  orbits (:mod:`~railhunt.nonlinear.periodic`, :mod:`~railhunt.nonlinear.pathfollow`,
  :mod:`~railhunt.nonlinear.diagram`) from the Hopf point and from a simulated hunting cycle, with
  stable and unstable branches, folds, period doublings and the Hopf point's criticality.
- **ramp** (as GENSYS does): from a large disturbance above the linear critical speed, decelerate
  slowly; the speed at which the leading wheelset's oscillation dies out. It lags the fold (a slow
  passage through a saddle-node), so it lies below it; a cross-check.
- **continuation** (as DYTSI does): settle the cycle at the top speed, step the speed down, bisect
  where it is lost. It finds stable cycles only, and near a fold the slow decay can pass for a
  cycle; a cross-check.

:meth:`NonlinearCriticalSpeed.against` says how a cross-check compares with the path following.
"""

from __future__ import annotations

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.bifurcation import CyclePoint, NonlinearCriticalSpeed, hopf_speed, initial_state, run_settings
from railhunt.nonlinear.deceleration import ramp
from railhunt.nonlinear.hunting import walk
from railhunt.nonlinear.hunting_branch import hopf_is_walk, hopf_lowest, pick
from railhunt.nonlinear.limitcycle import limit_cycle, poincare_section
from railhunt.nonlinear.stepping import continuation

__all__ = [
    "CyclePoint",
    "NonlinearCriticalSpeed",
    "hopf_speed",
    "limit_cycle",
    "continuation",
    "ramp",
    "path",
]


def _simulated_cycle(vehicle, v, disturbance, options):
    """The hunting motion simulated at ``v`` from the disturbance, cut by a Poincare section; None if it dies
    out, the run's message if it leaves the track (an unbounded motion, as with linear creep: the run
    diverges, or a wheelset leaves the contact table's lateral range, beyond the flange)."""
    try:
        point, x = limit_cycle(vehicle, v, initial_state(vehicle, disturbance), **options)
    except RailhuntError as exc:
        if not any(w in str(exc) for w in ("diverged", "overflowed", "outside the column y's range")):
            raise
        return str(exc)
    if point.branch != "limit cycle" or not point.period:
        return None
    section = poincare_section(vehicle, v, x, method=options.get("method", "ROS34PW2"))
    return section if section.period else None


def _on_track(vehicle, lo, hi, disturbance, options, runs: int = 3):
    """Bisect [``lo``, ``hi``] (the Hopf point, a speed whose disturbed motion leaves the track) for the highest
    speed at which it keeps the track: that speed (``hi`` if none), its motion (a Section, or None if it falls
    below the floor or none keeps the track), and the speeds tried with what happened there."""
    best, tried = (hi, None), []
    for _ in range(runs):
        v = 0.5 * (lo + hi)
        sim = _simulated_cycle(vehicle, v, disturbance, options)
        if isinstance(sim, str):
            tried.append((v, "leaves the track"))
            hi = v
        else:
            tried.append((v, "below the floor" if sim is None else f"{1e3 * sim.amplitude:.2f} mm"))
            best, lo = (v, sim), v
    return best[0], best[1], tried


def path(
    vehicle,
    vmin: float,
    vmax: float,
    step: float,
    *,
    cycle=None,
    simulate_start: bool = True,
    disturbance: dict | None = None,
    rtol: float = 1e-6,
    progress=None,
    simulation: dict | None = None,
    hunting: dict | None = None,
) -> NonlinearCriticalSpeed:
    """The nonlinear critical speed by path following of the periodic orbits, with the whole diagram.

    Parameters
    ----------
    vehicle : Vehicle
        The nonlinear vehicle (a perfect track).
    vmin, vmax : float
        Speed range, m/s; it must contain the Hopf point unless a starting cycle is given or simulated.
    step : float
        Largest speed change per continuation step, m/s (positive, at most vmax - vmin).
    cycle : (numpy.ndarray, float), optional
        A state on a cycle at ``vmax`` and its period, to start a second branch from.
    simulate_start : bool
        Without ``cycle``: simulate the hunting motion at ``vmax`` from ``disturbance``; a periodic one
        starts a second branch from its Poincare section's centre unless it lies on the branch from the
        Hopf point, a quasi-periodic one is followed down by the walk (see Notes).
    disturbance : dict, optional
        Initial displacements of that simulation (default 6 mm of the leading wheelset).
    rtol : float
        Tolerance of the shooting's integration (relative to 1 mm and the states).
    progress : callable, optional
        ``progress(orbit)`` after each point of the diagram.
    simulation : dict, optional
        Keyword arguments of :func:`~railhunt.nonlinear.limitcycle.limit_cycle` for the simulated start.
    hunting : dict, optional
        Keyword arguments of :func:`~railhunt.nonlinear.hunting.walk` (``floor``, ``refine``, ``window``,
        ``duration``, ``method``, ``progress``), which follows the hunting motion down in speed where
        it is not periodic (see Notes); ``{"off": True}`` skips it.

    Returns
    -------
    NonlinearCriticalSpeed
        ``method`` "path"; ``branches`` the orbits (amplitude and period, stable by their Floquet
        multipliers, ``branch`` "hopf", "cycle" or "cycle up"), the centred running and, where the
        hunting was measured by stepped simulations, its points (``branch`` "quasi-periodic");
        ``folds``, ``events``, ``hopf_criticality``, ``critical_amplitude``, ``critical_kind``,
        ``periodic_critical_speed``, ``neimark_sacker``, ``small_cycle_speed``, ``small_cycle_amplitude``;
        ``settings["hunting_walk"]`` the walk's record.

    Notes
    -----
    The definition: the lowest speed at which a stable periodic solution exists on a branch connected
    to the hunting mode. Beyond a Neimark-Sacker point of the hunting orbit the stable periodic
    branch ends, and a quasi-periodic hunting motion (a torus around the now unstable orbit) may
    persist below it. The engineer signs for the lowest speed at which sustained hunting exists:

    1. The hunting motion is the one simulated at ``vmax`` from ``disturbance``. Where it lies on the
       branch from the Hopf point (or there is none), that branch is the hunting branch and the
       critical speed its lowest stable orbit (``critical_kind`` "periodic").
    2. Where it is apart from that branch, it is the hunting: if it is a periodic orbit, the branch
       through it gives the number; if it is quasi-periodic (:class:`~railhunt.nonlinear.limitcycle.Section`)
       or the shooting does not converge to it, :func:`~railhunt.nonlinear.hunting.walk` follows it
       down by constant-speed simulations (``hunting``: ``floor``, ``refine``, ``window``, ``duration``) to the
       speed at which it is lost, and a branch ``hunting`` is started from the motion at its lowest
       speed. The lowest stable orbit of the hunting branches is the critical speed ("periodic")
       unless the simulated hunting persists lower by more than the walk's resolution
       (``step / 2**refine``); then that lower speed is, with the section's kind there
       (``critical_kind`` "quasi-periodic" where the motion is no periodic orbit).
       **The walk's motion on the branch from the Hopf point**: where that branch's lowest stable
       orbit (its fold) lies within the walk's resolution of the walk's bracket [lost, lowest] and its
       amplitude within 25 % of the walk's motion at its lowest speed
       (:func:`~railhunt.nonlinear.hunting_branch.hopf_is_walk`), the walk's hunting is that branch's
       stable part: no ``hunting`` branch is started (it would retrace the
       fold; on conical wheels, where the flange-contact cycle at 40 m/s is no orbit the shooting
       converges to, it took most of a 16-min run), and the critical speed is that fold (rule 1).
       A fold found on both branches (speeds within the resolution, amplitudes within 25 %) is one
       fold, reported at the lower of the two.
    3. The branch from the Hopf point, where it is apart from the hunting (on S1002/60E1 the small
       cycle inside the contact point's jump across the tread), is reported beside it:
       ``small_cycle_speed`` and ``small_cycle_amplitude``; ``periodic_critical_speed`` is the lowest
       stable periodic orbit of all branches. Where that branch is the hunting (rule 1, or the
       agreement of rule 2) there is no small cycle: both are None.
    4. Where the motion disturbed at ``vmax`` leaves the track (Kalker's linear law does not saturate),
       three bisections between the Hopf point and ``vmax`` look for the highest speed whose disturbed
       motion keeps the track (``settings["on_track"]``: each speed tried and what the motion did). A
       hunting motion there (above the floor of :func:`~railhunt.nonlinear.limitcycle.limit_cycle`) is
       the hunting of rules 1-2, simulated and walked from that speed. Where there is none, and no
       first orbit is found at the Hopf point, there is neither a hunting motion nor a branch:
       ``nonlinear_critical_speed`` is None, ``linear_critical_speed`` the Hopf point,
       ``hopf_criticality`` None (not determined), and ``settings["no_hunting"]`` says so in one line.
    """
    from railhunt.nonlinear.diagram import Diagram, combine, diagram
    from railhunt.nonlinear.pathfollow import hopf_point
    from railhunt.nonlinear.periodic import VehicleSystem

    for name, x in (("vmin", vmin), ("vmax", vmax), ("step", step)):
        if not (np.isfinite(x) and x > 0):
            raise RailhuntError(f"{name} must be a positive speed in m/s, got {x!r}")
    if vmin >= vmax:
        raise RailhuntError(f"vmin {vmin:g} m/s must be below vmax {vmax:g} m/s")
    if step > vmax - vmin:
        raise RailhuntError(f"step {step:g} m/s is larger than the range {vmax - vmin:g} m/s")
    system = VehicleSystem(vehicle)
    hopf = hopf_point(system, vmin, vmax, step=min(0.25, step))
    start = sim = diverged = searched = None
    top = vmax  # where the hunting motion is simulated and the walk starts
    if cycle is not None:
        start = (np.asarray(cycle[0], float), float(cycle[1]), float(vmax))
    elif simulate_start:
        sim = _simulated_cycle(vehicle, vmax, disturbance, simulation or {})
        if isinstance(sim, str):  # no bounded hunting at vmax: the highest speed that keeps the track, if any
            diverged, sim = sim, None
            if hopf is not None and hopf[0] < vmax:
                top, sim, searched = _on_track(vehicle, hopf[0], vmax, disturbance, simulation or {})
        # a quasi-periodic motion is followed down by the walk, and its branch started where it is lowest
        if sim is not None and sim.kind == "periodic":
            start = (sim.centre, sim.period, float(top))
    if hopf is None and start is None and sim is None:
        raise RailhuntError(
            f"the speed range {vmin:g}-{vmax:g} m/s does not contain the Hopf point and no starting cycle was found"
        )
    kw = {"dv_max": step, "v_scale": 1.0, "hopf": hopf, "rtol": rtol, "progress": progress}
    d = None
    if hopf is not None:
        try:
            d = diagram(system, vmin, vmax, cycle=start, **kw)
        except RailhuntError as exc:  # no first orbit at the Hopf point: the hunting may still be followed
            if (sim is None and not diverged) or "near the Hopf point" not in str(exc):
                raise
            notes = (f"{exc}: the branch from the Hopf point is not followed",)
            d = Diagram(hopf[0], 2 * np.pi / hopf[1], None, None, (), (), None, None, notes)
    if d is None or (start is not None and not d.orbits):
        # a periodic hunting motion starts its own branch; a quasi-periodic one waits for the walk
        d = d or Diagram(None, None, None, None, (), (), None, None)
        if start is not None:
            try:
                d = combine(d, diagram(system, vmin, vmax, cycle=start, follow_hopf=False, **kw))
            except RailhuntError as exc:
                d = combine(d, Diagram(None, None, None, None, (), (), None, None, (str(exc),)))
    settings = {"vmin": vmin, "vmax": vmax, "step": step, "rtol": rtol, "labels": list(system.labels)}
    settings.update(run_settings(vehicle))
    settings["curvature"] = d.curvature
    notes = list(d.notes)
    if diverged:
        notes.append(f"no bounded hunting at {vmax:g} m/s from the disturbance ({diverged})")
        if searched and sim is not None:
            notes.append(f"the hunting is simulated at {top:.3f} m/s, the highest speed tried that keeps the track")
    if searched:
        settings["on_track"] = searched
    # the simulated cycle's own start failed (not a branch that stopped: its note says "does not converge" too)
    failed = any(n.startswith("the starting cycle") and "does not converge" in n for n in notes)
    settings["hunting_not_periodic"] = bool(sim is not None and (sim.kind != "periodic" or failed))
    if sim is not None:
        settings["hunting_motion"] = sim.to_dict()
    if settings["hunting_not_periodic"]:
        notes.append(
            f"the hunting motion simulated at {top:g} m/s ({1e3 * sim.amplitude:.2f} mm) is "
            + ("quasi-periodic" if sim.kind != "periodic" else "not a periodic orbit the shooting converges to")
        )
    hunting = dict(hunting or {})
    quasi = settings["hunting_not_periodic"]
    extra, w = (), None
    if quasi and not hunting.pop("off", False):
        hunting.setdefault("ghost", sim.kind == "periodic")  # a cycle's fold ghost; not a torus' drift
        w = walk(vehicle, vmin, top, step, disturbance=disturbance, **hunting)
        settings["hunting_walk"] = w  # JSON by its to_dict(); its state starts the checks on the hunting
        extra = tuple(
            CyclePoint(p.speed, p.amplitude, p.period, True, "quasi-periodic", p.amplitudes, p.settled)
            for p in w.points
        )
        resolution = step / 2 ** hunting.get("refine", 4)
        if hopf_is_walk(d, w, resolution):  # the walk's hunting is the Hopf branch's stable part: no second branch
            hv = hopf_lowest(d)[0]
            notes.append(
                f"the hunting kept down to {w.lowest:.3f} m/s by constant-speed simulations is the stable part of "
                f"the branch from the Hopf point (its lowest stable orbit {hv:.3f} m/s): no hunting branch is started"
            )
        elif w.section is not None and w.section.period:
            try:
                cyc = (w.section.centre, w.section.period, w.lowest)
                # its fold lies below the walk's lowest speed; above it the branch is the walk's (unstable
                # beyond a Neimark-Sacker point), followed only two steps up: on S1002/60E1 its unstable
                # part creeps along the contact point's jump (0.22 mm at 39 m/s) in ever smaller steps
                upper = min(vmax, w.lowest + 2 * step)
                d = combine(d, diagram(system, vmin, upper, cycle=cyc, follow_hopf=False, label="hunting", **kw))
            except RailhuntError as exc:
                notes.append(f"{exc}: no periodic hunting orbit found at the lowest hunting speed {w.lowest:g} m/s")
    chosen = pick(d, w, sim, step / 2 ** (hunting.get("refine", 4)))
    reported, amplitude, kind = chosen["speed"], chosen["amplitude"], chosen["kind"]
    notes += chosen["notes"]
    small = chosen["small_cycle"] or {}
    if reported is None and diverged and not d.orbits and w is None:  # no hunting, no branch: say so
        kept = [v for v, what in (searched or []) if what != "leaves the track"]
        below = (
            f"; between the Hopf point and {vmax:g} m/s it falls below the floor up to {max(kept):.3f} m/s"
            f" (the highest of {len(searched)} speeds tried that keeps the track while it settles)"
            if kept
            else ""
        )
        settings["no_hunting"] = (
            f"no bounded hunting: the motion disturbed at {vmax:g} m/s leaves the track{below}, and no periodic "
            f"orbit is found near the Hopf point {d.hopf_speed:.3f} m/s; the nonlinear critical speed is not "
            "defined, the linear one (the Hopf point) is the only one"
        )
    if notes:
        settings["note"] = "; ".join(notes)
    points = tuple(
        CyclePoint(
            o.speed,
            o.amplitude,
            o.period,
            o.stable,
            o.branch,
            tuple(map(float, o.amplitudes)),
            True,
            o.largest_multiplier,
        )  # fmt: skip
        for o in d.orbits
    )
    centred = tuple(
        CyclePoint(
            float(v),
            0.0,
            None,
            float(np.linalg.eigvals(system.linearise(np.zeros(system.dim), v)[1]).real.max()) < 0,
            "centred",
        )
        for v in np.arange(vmin, vmax + 0.5 * step, step)
    )
    return NonlinearCriticalSpeed(
        "path",
        d.hopf_speed,
        reported,
        points + extra + centred,
        {},
        settings,
        tuple(d.folds),
        d.hopf_criticality,
        tuple(e.to_dict() for e in d.events),
        amplitude,
        kind if reported is not None else None,
        d.critical_speed,
        tuple(sorted(e.speed for e in d.events if e.kind == "Neimark-Sacker")),
        small.get("speed"),
        small.get("amplitude"),
    )
