"""The report's bifurcation diagrams by path following (issue 23): coach17 on conical wheels and on S1002/60E1.

The nonlinear critical speed is defined by the bifurcation diagram (True 1999; Polach and Kaiser 2012):
the lowest speed of sustained hunting on a branch connected to the hunting mode
(:func:`railhunt.nonlinear.critical.path`). On S1002/60E1 the report runs it as ``railhunt nonlinear
critical-speed`` does with its defaults, so that both print the same number: the small cycle from the
Hopf point, and the hunting motion simulated at the top speed, quasi-periodic there and followed down by
constant-speed runs (:func:`railhunt.nonlinear.hunting.walk`). The figures are drawn by
:func:`railhunt.io.plots_bifurcation.plot_path_diagram`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["BIFURCATION", "gather_bifurcation", "bifurcation_section", "draw_bifurcation"]

#: The bifurcation diagrams: contact -> (vmin, vmax, largest speed step in m/s, simulate_start). Conical
#: wheels: the branch from the Hopf point (the hunting cycle is on it). S1002/60E1: the defaults of
#: ``railhunt nonlinear critical-speed`` (10-40 m/s, 2.5 m/s, a simulated start at 40 m/s), so that the
#: report's nonlinear critical speed is the command's: the small cycle from the Hopf point and the
#: hunting, quasi-periodic there, followed down by constant-speed runs (the walk), beside each other.
BIFURCATION = {"conical": (20.0, 26.0, 1.0, False), "S1002/60E1": (10.0, 40.0, 2.5, True)}


def _fmt(x: float, spec: str) -> str:
    return format(x, spec) if np.isfinite(x) else "stable"


def gather_bifurcation(model, params, table, mode: str) -> dict:
    """The path following's diagrams of ``BIFURCATION`` that ``mode`` asks for.

    On S1002/60E1 the call is the command's (``railhunt nonlinear critical-speed --wheel S1002 --rail 60E1``
    with its defaults): the branch from the Hopf point and the hunting motion simulated at ``vmax``,
    followed down by :func:`railhunt.nonlinear.hunting.walk` where it is no periodic orbit.

    Parameters
    ----------
    model, params
        The coach model and its parameters.
    table : ContactTable
        The S1002/60E1 contact table.
    mode : {"full", "fast", "off"}
        ``"full"``: both contacts; ``"fast"``: conical wheels only; ``"off"``: none.

    Returns
    -------
    dict
        Contact -> :class:`~railhunt.nonlinear.bifurcation.NonlinearCriticalSpeed` (method "path").
    """
    from railhunt.nonlinear import critical
    from railhunt.nonlinear.vehicle import vehicle
    from railhunt.reproduction.hunting import VEHICLE

    contacts = [c for c in BIFURCATION if mode == "full" or (mode == "fast" and c == "conical")]
    out = {}
    for contact in contacts:
        vmin, vmax, step, simulate = BIFURCATION[contact]
        if contact == "conical":
            veh = vehicle(model, params, contact="conical", flange="spring", **VEHICLE)
        else:
            veh = vehicle(model, params, contact=table, flange="geometry", **VEHICLE)
        out[contact] = critical.path(veh, vmin, vmax, step, simulate_start=simulate)
    return out


def _lost(r) -> str:
    """Where the walk lost the hunting (m/s), or "" without a walk."""
    w = r.settings.get("hunting_walk")
    lost = getattr(w, "lost", None)
    return "" if lost is None else f"{lost:.3f}"


def bifurcation_section(diagrams: dict) -> dict:
    """The report's table of the path following: per contact the Hopf point, folds, both branches' lowest speeds.

    Parameters
    ----------
    diagrams : dict
        From :func:`gather_bifurcation`.

    Returns
    -------
    dict
        A section (title, intro, header, rows) for the report templates: per contact the Hopf speed and
        criticality, the folds, the nonlinear critical speed (the lowest sustained hunting: its kind,
        amplitude and, where the walk measured it, the speed at which it was lost) and the small cycle
        beside it (the branch from the Hopf point where it is apart from the hunting).
    """
    rows = []
    for contact, r in diagrams.items():
        folds = ", ".join(f"{v:.3f}" for v in r.folds) or "none"
        amp = "" if r.critical_amplitude is None else _fmt(r.critical_amplitude * 1e3, ".3f")
        crit = "none" if r.nonlinear_critical_speed is None else _fmt(r.nonlinear_critical_speed, ".3f")
        small = "" if r.small_cycle_speed is None else f"{r.small_cycle_speed:.3f}"
        small_amp = "" if r.small_cycle_amplitude is None else f"{r.small_cycle_amplitude * 1e3:.3f}"
        kind = r.critical_kind or ""
        rows.append(
            [contact, _fmt(r.linear_critical_speed, ".3f"), r.hopf_criticality or "", folds, crit, kind, amp]
            + [_lost(r), small, small_amp]
        )
    intro = (
        "Computed here: coach17, Shen-Hedrick-Elkins creep, mu = 0.3, by path following of the periodic orbits "
        "(railhunt.nonlinear.critical.path: single shooting with the monodromy matrix, pseudo-arclength "
        "continuation, Floquet multipliers, folds by Brent's method). The nonlinear critical speed is the lowest "
        "speed of sustained hunting on a branch connected to the hunting mode: a stable periodic orbit, or, "
        "where the hunting is no periodic orbit, the lowest speed at which constant-speed runs keep it (the "
        "walk of railhunt.nonlinear.hunting, bisected to where it is lost). Conical wheels: the branch from "
        "the Hopf point, which is the hunting cycle. S1002/60E1: as `railhunt nonlinear critical-speed --wheel "
        "S1002 --rail 60E1` runs it with its defaults (the same number): the hunting motion simulated at the "
        "top speed is quasi-periodic and is followed down by the walk; the branch from the Hopf point is the "
        "small cycle inside the contact point's jump across the tread, apart from the hunting, and its lowest "
        "stable speed is given beside the critical speed, not as it."
    )
    header = ["contact", "Hopf (m/s)", "criticality", "folds (m/s)", "nonlinear critical (m/s)", "kind"]
    header += ["amplitude (mm)", "hunting lost at (m/s)", "small cycle down to (m/s)", "small cycle (mm)"]
    return {
        "title": "Nonlinear hunting: the bifurcation diagram by path following",
        "intro": intro,
        "header": header,
        "rows": rows,
    }


def draw_bifurcation(diagrams: dict, figs) -> dict[str, str]:
    """Draw each diagram into ``figs`` (stem ``path_<contact>``); stem -> caption.

    Parameters
    ----------
    diagrams : dict
        From :func:`gather_bifurcation`.
    figs : Path
        The figures' folder.

    Returns
    -------
    dict
        Figure stem -> caption.
    """
    from railhunt.io.plots_bifurcation import plot_path_diagram

    out = {}
    for contact, r in diagrams.items():
        stem = "path_" + contact.replace("/", "_").lower()
        title = f"coach17, {contact}, Shen-Hedrick-Elkins creep"
        if any(b.branch == "quasi-periodic" for b in r.branches):  # the Hopf branch is the small cycle
            plot_path_diagram(r, figs / stem, title, names={"hopf": "small cycle (from the Hopf point)"})
            out[stem] = (
                f"bifurcation diagram of coach17 on {contact} as the critical-speed command runs it: the "
                "small cycle from the Hopf point and the hunting, quasi-periodic, followed down by "
                "constant-speed runs (diamonds)"
            )
        else:
            plot_path_diagram(r, figs / stem, title)
            out[stem] = f"bifurcation diagram of coach17 on {contact} by path following (from the Hopf point)"
    return out
