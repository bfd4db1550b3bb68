"""Which branch is the hunting: the pick of the path following's nonlinear critical speed.

:func:`~railhunt.nonlinear.critical.path` follows the branch born at the Hopf point, a branch through
the simulated hunting motion and, where that motion is no periodic orbit the shooting converges to,
the hunting walk of constant-speed runs (:mod:`~railhunt.nonlinear.hunting`). :func:`pick` applies
the definition (the lowest speed at which a stable periodic solution exists on a branch connected to
the hunting mode; True 1999, Polach & Kaiser 2012) to them: which is the hunting, which a small cycle
beside it. :func:`hopf_is_walk` says when the walk's hunting is the stable part of the branch from
the Hopf point (conical wheels), so that no second branch need be followed.
"""

from __future__ import annotations

__all__ = ["SAME_AMPLITUDE", "hopf_lowest", "same_hunting", "hopf_is_walk", "pick"]


#: Relative amplitude within which a stable orbit of the branch from the Hopf point is the hunting motion.
SAME_AMPLITUDE = 0.25


def hopf_lowest(d):
    """The lowest stable orbit of the branch from the Hopf point (or the fold that ends it).

    Parameters
    ----------
    d : Diagram
        The diagram.

    Returns
    -------
    speed, amplitude : float or None
        As :func:`~railhunt.nonlinear.diagram.lowest_stable` gives them for the branch "hopf".
    """
    from railhunt.nonlinear.diagram import lowest_stable

    return lowest_stable([o for o in d.orbits if o.branch == "hopf"], [e for e in d.events if e.branch == "hopf"])


def same_hunting(hv, ha, speed, amplitude, below, resolution: float) -> bool:
    """Whether the Hopf branch's lowest stable orbit is the hunting found at ``speed``.

    Parameters
    ----------
    hv, ha : float or None
        That orbit's speed (m/s) and amplitude (m).
    speed, amplitude : float or None
        The hunting's lowest speed (m/s) and its amplitude there (m).
    below : float or None
        The highest speed below ``speed`` at which the hunting was lost (None if it was not).
    resolution : float
        The speed's resolution, m/s.

    Returns
    -------
    bool
        True when ``hv`` lies in [min(below, speed) - resolution, speed + resolution] and ``ha`` within
        :data:`SAME_AMPLITUDE` of ``amplitude``.
    """
    if hv is None or speed is None or not amplitude:
        return False
    lo = (speed if below is None else min(below, speed)) - resolution
    return lo <= hv <= speed + resolution and abs(ha - amplitude) <= SAME_AMPLITUDE * amplitude


def hopf_is_walk(d, w, resolution: float) -> bool:
    """Whether the walk's hunting is the stable part of the branch from the Hopf point.

    :func:`~railhunt.nonlinear.critical.path`, Notes, rule 2: then no second branch is followed.

    Parameters
    ----------
    d : Diagram
        The diagram with the branch from the Hopf point.
    w : Walk or None
        The hunting walk.
    resolution : float
        The walk's resolution, m/s.

    Returns
    -------
    bool
        True when that branch's lowest stable orbit (its fold) lies within ``resolution`` of the bracket
        [``w.lost``, ``w.lowest``] with an amplitude within 25 % of the walk's motion at ``w.lowest``.
    """
    if w is None or w.lowest is None or w.section is None:
        return False
    hv, ha = hopf_lowest(d)
    return same_hunting(hv, ha, w.lowest, w.section.amplitude, w.lost, resolution)


def pick(d, w, sim, resolution: float) -> dict:
    """The hunting's critical speed, amplitude and kind, and the small cycle beside it.

    The rules are those of :func:`~railhunt.nonlinear.critical.path` (its Notes, 1-3).

    Parameters
    ----------
    d : Diagram
        All branches followed (``"hopf"`` and the others).
    w : Walk or None
        The hunting walk, if one ran.
    sim : Section or None
        The hunting motion simulated at the top speed (None: none).
    resolution : float
        The walk's resolution, m/s.

    Returns
    -------
    dict
        ``speed``, ``amplitude``, ``kind`` ("periodic" or the walk's kind), ``notes`` (list of str) and
        ``small_cycle`` (``{"speed", "amplitude"}`` of the branch from the Hopf point where it is apart from
        the hunting, else None).
    """
    from railhunt.nonlinear.diagram import lowest_stable

    other = ([o for o in d.orbits if o.branch != "hopf"], [e for e in d.events if e.branch != "hopf"])
    hv, ha = hopf_lowest(d)
    ov, oa = lowest_stable(*other)
    low = None if w is None or w.lowest is None else w.lowest
    if sim is None or (not other[0] and low is None) or hopf_is_walk(d, w, resolution):
        # no hunting apart from the branch from the Hopf point: that branch is the hunting
        return {"speed": d.critical_speed, "amplitude": d.critical_amplitude, "kind": "periodic", "notes": [],
                "small_cycle": None}  # fmt: skip
    notes, small = [], None
    if ov is not None and (low is None or ov <= low + resolution):
        speed, amplitude, kind = ov, oa, "periodic"
    elif low is not None:
        speed, amplitude, kind = low, w.section.amplitude, w.kind
        notes.append(
            f"hunting persists down to {low:.3f} m/s by constant-speed simulations ({kind}, "
            f"{1e3 * amplitude:.2f} mm), "
            + (f"below the periodic hunting orbits' {ov:.3f} m/s" if ov else "no stable periodic hunting orbit found")
        )
    else:
        speed, amplitude, kind = hv, ha, "periodic"
    if same_hunting(hv, ha, speed, amplitude, None, resolution):  # the same fold, found on both branches
        if hv < speed:
            speed, amplitude, kind = hv, ha, "periodic"
    elif hv is not None and speed != hv:
        small = {"speed": hv, "amplitude": ha}
        notes.append(
            f"the branch from the Hopf point (the small cycle, {1e3 * ha:.3f} mm) is stable down to {hv:.3f} m/s, "
            "apart from the hunting: reported beside it (small_cycle), not as the nonlinear critical speed"
        )
    return {"speed": speed, "amplitude": amplitude, "kind": kind, "notes": notes, "small_cycle": small}
