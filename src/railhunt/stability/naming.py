"""Names of modes from their kinetic-energy shares by body and motion, as the model declares them.

Each coordinate belongs to a body of a kind ("car body", "bogie", "wheelset", "other"; see
:mod:`railhunt.model.bodies`) and has a motion ("lateral", "yaw", "roll"). A wheelset belongs to
the bogie its coordinates are coupled to in the stiffness matrix (the primary suspension), so no
numbering convention is assumed. The rules, in order:

* a mode without oscillation (real eigenvalue) is marked "(overdamped)" and is never "hunting";
* half or more of the kinetic energy in the car body: "car body" and its motions
  ("car body sway (lateral + roll)", "car body yaw");
* otherwise the running gear: each bogie with its wheelsets (or each wheelset without a bogie)
  is a group; the group with most energy names the mode, "bogies ..., in phase / in anti-phase"
  when a second group has at least half as much; an oscillating mode whose wheelsets take a fifth
  or more of the group's energy is "hunting", else it is named by the group's motions (by its
  wheelsets' motions, "wheelsets of bogie 1 yaw", when they take half or more of it).

Names are made unique within one speed by :func:`unique_names` (" #1", " #2", ... in order of
frequency).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from railhunt.model.bodies import coordinate_kinds

__all__ = ["name_mode", "unique_names", "wheelset_parents"]


def wheelset_parents(K: np.ndarray, bodies: Sequence[str], kinds: Sequence[str]) -> dict[str, str]:
    """The bogie each wheelset hangs from: the bogie most strongly coupled to it in K.

    Parameters
    ----------
    K : numpy.ndarray
        Stiffness matrix (n, n).
    bodies, kinds : sequence of str
        Each coordinate's body and the body's kind.

    Returns
    -------
    dict
        Wheelset body -> bogie body, for each wheelset coupled to a bogie.
    """
    names = list(dict.fromkeys(bodies))
    kind = {b: k for b, k in zip(bodies, kinds)}
    bogies = [i for i, b in enumerate(names) if kind[b] == "bogie"]
    wheelsets = [i for i, b in enumerate(names) if kind[b] == "wheelset"]
    if not bogies or not wheelsets:
        return {}
    member = np.zeros((len(names), len(bodies)))  # body x coordinate, one-hot
    member[[names.index(b) for b in bodies], np.arange(len(bodies))] = 1.0
    nb = len(bodies)
    coupling = member @ np.abs(np.asarray(K, dtype=float)[:nb, :nb]) @ member.T  # sum of |K| over each pair of bodies
    out = {}
    for w in wheelsets:
        row = coupling[w, bogies]
        if row.max() > 0:
            out[names[w]] = names[bogies[int(np.argmax(row))]]
    return out


def _motion_name(energy, motions, idx) -> str:
    by: dict[str, float] = {}
    for k in idx:
        by[motions[k]] = by.get(motions[k], 0.0) + energy[k]
    total = sum(by.values()) or 1.0
    big = [m for m, e in sorted(by.items(), key=lambda kv: -kv[1]) if e / total >= 0.25]
    if set(big[:2]) == {"lateral", "roll"}:
        return "sway (lateral + roll)"
    return " + ".join(big[:2]) if big else "lateral"


def name_mode(
    energy: np.ndarray,
    bodies: Sequence[str],
    motions: Sequence[str],
    frequency_hz: float = 1.0,
    shape: np.ndarray | None = None,
    *,
    kinds: Sequence[str] | None = None,
    parents: dict[str, str] | None = None,
) -> str:
    """A mode's name from its kinetic-energy shares by body and motion (rules in the module docstring).

    Parameters
    ----------
    energy : numpy.ndarray
        Each coordinate's share of the mode's kinetic energy.
    bodies, motions : sequence of str
        Each coordinate's body and motion.
    frequency_hz : float
        Damped frequency; 0 marks the mode overdamped.
    shape : numpy.ndarray, optional
        Mode shape, for "in phase" and "in anti-phase".
    kinds : sequence of str, optional
        Each coordinate's kind of body (default: from the body names, :func:`railhunt.model.bodies.body_kind`).
    parents : dict, optional
        Wheelset body -> its bogie (:func:`wheelset_parents`); without it, wheelsets form their own groups.

    Returns
    -------
    str
        E.g. "bogies hunting, in phase", "car body sway (lateral + roll)", "bogie 1 lateral (overdamped)".

    Examples
    --------
    >>> name_mode([0.8, 0.2], ["car body", "car body"], ["lateral", "roll"])
    'car body lateral'
    >>> name_mode([0.5, 0.5], ["wheelset", "wheelset"], ["lateral", "yaw"], 0.0)
    'wheelset lateral + yaw (overdamped)'
    """
    if not len(bodies):
        return "mode"
    energy = np.asarray(energy, dtype=float)
    kinds = tuple(kinds) if kinds else coordinate_kinds(bodies)
    parents = parents or {}
    oscillating = frequency_hz > 0
    suffix = "" if oscillating else " (overdamped)"
    car = [k for k, kind in enumerate(kinds) if kind == "car body"]
    if energy[car].sum() >= 0.5:
        return "car body " + _motion_name(energy, motions, car) + suffix
    groups: dict[str, list[int]] = {}  # group head -> its coordinates
    for k, (body, kind) in enumerate(zip(bodies, kinds)):
        if kind != "car body":
            groups.setdefault(parents.get(body, body), []).append(k)
    totals = {g: float(energy[idx].sum()) for g, idx in groups.items()}
    ranked = sorted(totals, key=lambda g: -totals[g])
    both = len(ranked) > 1 and totals[ranked[1]] >= 0.5 * totals[ranked[0]]
    chosen = ranked[:2] if both else ranked[:1]
    idx = [k for g in chosen for k in groups[g]]
    wheel = sum(energy[k] for k in idx if kinds[k] == "wheelset")
    total = sum(energy[k] for k in idx) or 1.0
    has_wheelsets = any(kinds[k] == "wheelset" for k in idx)
    hunting = oscillating and has_wheelsets and wheel / total >= 0.2
    head_kind = kinds[groups[chosen[0]][0]]
    wheelsets_only = not hunting and head_kind == "bogie" and wheel / total >= 0.5
    if wheelsets_only:  # the bogies' wheelsets move, the bogie frames hardly: name the wheelsets' motion
        idx = [k for k in idx if kinds[k] == "wheelset"]
    what = "hunting" if hunting else _motion_name(energy, motions, idx)
    if not both:
        return f"{'wheelsets of ' if wheelsets_only else ''}{chosen[0]} {what}{suffix}"
    plural = {"bogie": "bogies", "wheelset": "wheelsets"}.get(head_kind, "bodies")
    plural = "wheelsets of both bogies" if wheelsets_only else plural
    phase = ""
    if shape is not None:
        lat = []
        for g in chosen:
            lateral = [k for k in groups[g] if motions[k] == "lateral" and bodies[k] == g] or groups[g][:1]
            lat.append(lateral[0])
        phase = ", in phase" if np.real(shape[lat[0]] * np.conj(shape[lat[1]])) >= 0 else ", in anti-phase"
    return f"{plural} {what}{phase}{suffix}"


def unique_names(names: Sequence[str], frequencies: Sequence[float]) -> list[str]:
    """Names made unique: a name given to several modes gets " #1", " #2", ... in order of frequency.

    Parameters
    ----------
    names : sequence of str
        One name per mode.
    frequencies : sequence of float
        The modes' frequencies (ties keep the given order).

    Returns
    -------
    list of str
        The names, each once.

    Examples
    --------
    >>> unique_names(["a", "b", "a"], [2.0, 1.0, 1.5])
    ['a #2', 'b', 'a #1']
    """
    out = list(names)
    for name in set(names):
        idx = [i for i, n in enumerate(names) if n == name]
        if len(idx) > 1:
            for rank, i in enumerate(sorted(idx, key=lambda i: (frequencies[i], i)), start=1):
                out[i] = f"{name} #{rank}"
    return out
