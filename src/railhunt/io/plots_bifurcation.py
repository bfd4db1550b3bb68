"""The bifurcation diagram of the path following: amplitude against speed, stable solid, unstable dashed."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railhunt.io.figures import finish, plt

__all__ = ["BRANCH_NAMES", "plot_path_diagram", "stability_segments"]


def stability_segments(speeds, amplitudes, stable):
    """Split a branch into runs of equal stability, each run sharing its end point with the next.

    Parameters
    ----------
    speeds, amplitudes : array_like
        The branch's points in order along it.
    stable : array_like of bool
        Stability of each point.

    Returns
    -------
    list of (numpy.ndarray, numpy.ndarray, bool)
        Speeds, amplitudes and stability of each run.

    Examples
    --------
    >>> [(v.tolist(), s) for v, _, s in stability_segments([1, 2, 3], [0, 1, 2], [False, True, True])]
    [([1.0, 2.0], False), ([2.0, 3.0], True)]
    """
    v, a, s = np.asarray(speeds, float), np.asarray(amplitudes, float), np.asarray(stable, bool)
    out, start = [], 0
    for k in range(1, v.size + 1):
        if k == v.size or s[k] != s[start]:
            end = min(k + 1, v.size) if k < v.size else k
            out.append((v[start:end], a[start:end], bool(s[start])))
            start = k
    return out


#: The legend's name of each branch label (a label + " up" is the same branch followed up in speed).
BRANCH_NAMES = {
    "hopf": "from the Hopf point",
    "cycle": "from the simulated cycle",
    "hunting": "hunting orbit (from the walk's lowest speed)",
}
_COLOURS = {"hopf": "tab:blue", "cycle": "tab:orange", "hunting": "tab:purple"}


def _small_branches(result) -> list[str]:
    """Periodic branches below a tenth of the diagram's largest amplitude (the S1002 small cycle)."""
    moving = [b.amplitude for b in result.branches if b.branch != "centred"]
    top = max(moving, default=0.0)
    out = []
    for label in dict.fromkeys(b.branch for b in result.branches if b.branch not in ("centred", "quasi-periodic")):
        amps = [b.amplitude for b in result.branches if b.branch == label]
        if len(amps) > 1 and max(amps) < 0.1 * top:
            out.append(label)
    return out


def _draw(ax, result, names: dict) -> None:
    """Every branch, event and marker of ``result`` on ``ax`` (see :func:`plot_path_diagram`)."""
    labels = [b.branch for b in result.branches if b.branch not in ("centred", "quasi-periodic")]
    shown = set()
    for label in dict.fromkeys(labels):
        pts = [b for b in result.branches if b.branch == label]
        runs = stability_segments([p.speed for p in pts], [p.amplitude * 1e3 for p in pts], [p.stable for p in pts])
        base = label.removesuffix(" up")
        for v, a, s in runs:
            entry = f"{names.get(base, base)}, {'stable' if s else 'unstable'}"
            ax.plot(v, a, "-" if s else "--", color=_COLOURS.get(base, "tab:gray"), lw=1.6 if s else 1.0,
                    label=None if entry in shown else entry)  # fmt: skip
            shown.add(entry)
    quasi = sorted((b for b in result.branches if b.branch == "quasi-periodic"), key=lambda b: b.speed)
    if quasi:
        ax.plot([b.speed for b in quasi], [b.amplitude * 1e3 for b in quasi], "D:", ms=4, mfc="none", lw=0.8,
                color="tab:brown", label="quasi-periodic hunting (simulated)")  # fmt: skip
    lost = getattr(result.settings.get("hunting_walk"), "lost", None)
    if lost is not None:
        ax.plot([lost], [0.0], "x", ms=8, color="tab:brown", label="hunting lost (simulated)")
    cen = [b for b in result.branches if b.branch == "centred"]
    for s in (True, False):
        v = [b.speed for b in cen if b.stable == s]
        if v:
            ax.plot(v, np.zeros(len(v)), "k-" if s else "k--", lw=2.0 if s else 1.0,
                    label="centred, " + ("stable" if s else "unstable"))  # fmt: skip
    folds = [e for e in result.events if e["kind"] == "fold"]
    if folds:
        ax.plot([e["speed"] for e in folds], [e["amplitude"] * 1e3 for e in folds], "o", mfc="none", color="k",
                label="fold")  # fmt: skip
    others = [e for e in result.events if e["kind"] in ("period doubling", "Neimark-Sacker")]
    if others:
        ax.plot([e["speed"] for e in others], [e["amplitude"] * 1e3 for e in others], "s", mfc="none",
                color="tab:red", label="period doubling / Neimark-Sacker")  # fmt: skip
    if result.linear_critical_speed:
        crit = result.hopf_criticality or ""
        ax.plot([result.linear_critical_speed], [0.0], "*", ms=11, color="tab:red", label=f"Hopf point ({crit})")
    if result.nonlinear_critical_speed:
        kind = getattr(result, "critical_kind", None)
        ax.axvline(result.nonlinear_critical_speed, color="tab:green", lw=0.8, ls=":",
                   label="nonlinear critical" + (f" ({kind})" if kind else ""))  # fmt: skip


def plot_path_diagram(result, stem: Path, title: str = "", *, names: dict | None = None) -> list[Path]:
    """The leading wheelset's cycle amplitude against speed, per branch: stable solid, unstable dashed.

    Folds are marked by circles, period doublings and Neimark-Sacker points by squares, the Hopf
    point by a star, the nonlinear critical speed by a vertical line; the centred running is the axis
    (solid where stable). The points of a hunting motion that is no periodic orbit (``branch``
    "quasi-periodic", measured by stepped simulations: half the peak-to-peak displacement over a
    window, the envelope's largest) are diamonds, apart from the periodic branches, and the speed
    where those runs lost it is a cross on the axis. A periodic branch below a tenth of the largest
    amplitude (on S1002/60E1 the small cycle inside the contact point's jump, beside the hunting) is
    shown again in a second panel zoomed on it.

    Parameters
    ----------
    result : NonlinearCriticalSpeed
        A path-following result (``method`` "path"): its ``branches``, ``events``, Hopf point and
        ``settings["hunting_walk"]`` where the walk ran.
    stem, title
        As for :func:`railhunt.io.figures.finish`.
    names : dict, optional
        Legend names of branch labels, over ``BRANCH_NAMES`` (e.g. ``{"hopf": "small cycle"}``).

    Returns
    -------
    list of pathlib.Path
        ``stem``.png and ``stem``.svg.
    """
    names = {**BRANCH_NAMES, **(names or {})}
    small = _small_branches(result)
    if not small:
        fig, ax = plt.subplots(figsize=(7.5, 4.5))
        _draw(ax, result, names)
    else:  # a branch too small to see beside the hunting: a second panel zoomed on it
        fig, (ax, zoom) = plt.subplots(1, 2, figsize=(11.0, 4.5), width_ratios=(2.2, 1.0))
        _draw(ax, result, names)
        _draw(zoom, result, names)
        pts = [b for b in result.branches if b.branch in small]
        v = [p.speed for p in pts] + [e["speed"] for e in result.events if e.get("branch") in small]
        if "hopf" in small and result.linear_critical_speed:
            v.append(result.linear_critical_speed)
        top = 1e3 * max(
            [p.amplitude for p in pts] + [e["amplitude"] for e in result.events if e.get("branch") in small]
        )
        pad = max(0.05 * (max(v) - min(v)), 0.02)
        zoom.set_xlim(min(v) - pad, max(v) + pad)
        zoom.set_ylim(-0.08 * top, 1.15 * top)
        zoom.set_title("zoom: " + ", ".join(names.get(k.removesuffix(" up"), k) for k in dict.fromkeys(
            k.removesuffix(" up") for k in small)), fontsize=8)  # fmt: skip
        zoom.set_xlabel("speed (m/s)")
        zoom.grid(True, alpha=0.3)
    ylabel = "leading wheelset's lateral amplitude (mm)"
    return finish(fig, stem, title or "bifurcation diagram", ax, xlabel="speed (m/s)", ylabel=ylabel, legend=7)
