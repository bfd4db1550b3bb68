"""Wheel and rail profiles: S1002 (EN 13715), 60E1 (EN 13674-1), and measured profiles from CSV.

Conventions (all SI, metres):

- A **wheel profile** is given in its own frame: ``y`` is the lateral distance from the taping line
  (nominal running circle), positive toward the field side (away from the flange); ``z`` is the increase
  of the wheel radius over the nominal rolling radius (positive toward the flange tip). The distance from
  the taping line to the back of the flange (inner face of the wheel) is ``back_to_taping`` (70 mm for S1002).
- A **rail profile** is given in its own frame: ``y`` from the rail centre line, positive toward the field
  side; ``z`` the height, positive up, 0 at the top of the head.

Profiles are stored sampled on a fine grid (:mod:`railhunt.contact.sampled`); the standard ones are
built in :mod:`railhunt.contact.standard`. This module names them: ``WHEELS``, ``RAILS``,
:func:`wheel_profile` and :func:`rail_profile` take a name, a CSV file or a profile.
"""

from __future__ import annotations

from pathlib import Path

from railhunt.contact.sampled import Profile, read_columns, read_profile
from railhunt.contact.standard import S1002_BREAKS_MM, rail_60e1, rail_arcs, s1002, s1002_mm
from railhunt.errors import RailhuntError, suggest

__all__ = [
    "Profile",
    "s1002",
    "rail_60e1",
    "wheel_profile",
    "rail_profile",
    "read_profile",
    "read_columns",
    "WHEELS",
    "RAILS",
    "s1002_mm",
    "rail_arcs",
    "S1002_BREAKS_MM",
]

WHEELS = {"S1002": s1002}
RAILS = {"60E1": rail_60e1, "UIC60": rail_60e1}
# Standard profiles railhunt knows of but cannot build: their definition was not found in a public source.
# 54E1 (UIC54): EN 13674-1 gives its head as arcs too, but no public transcription of its radii and
# breakpoints was found (searched: GENSYS documentation, which gives only 60E1; open-source wheel-rail codes;
# public pages on EN 13674-1), so railhunt refuses it rather than guess the 60E1 arcs for it.
_UNAVAILABLE = ("54E1", "UIC54")


def _lookup(name: str, table: dict, kind: str) -> Profile:
    if isinstance(name, Profile):
        return name
    if name in table:
        return table[name]()
    if kind == "rail" and str(name).upper() in _UNAVAILABLE:
        raise RailhuntError(
            f"rail profile {name!r} is not provided: 54E1's head arcs (EN 13674-1) were not found in a public "
            f"source; available rails: {', '.join(table)}, or a measured profile as a CSV file (y,z)"
        )
    if Path(str(name)).suffix.lower() == ".csv":
        return read_profile(name, kind)
    raise RailhuntError(
        f"unknown {kind} profile {name!r}{suggest(str(name), table)}; known: {', '.join(table)}, or a CSV file (y,z)"
    )


def wheel_profile(name) -> Profile:
    """A wheel profile by name (``S1002``) or from a CSV file; a :class:`Profile` is returned as is.

    Parameters
    ----------
    name : str, pathlib.Path or Profile
        A name of ``WHEELS``, a CSV file (see :func:`read_profile`) or a profile.

    Returns
    -------
    Profile
        The wheel profile, m.
    """
    return _lookup(name, WHEELS, "wheel")


def rail_profile(name) -> Profile:
    """A rail profile by name (``60E1``) or from a CSV file; a :class:`Profile` is returned as is.

    Parameters
    ----------
    name : str, pathlib.Path or Profile
        A name of ``RAILS``, a CSV file (see :func:`read_profile`) or a profile.

    Returns
    -------
    Profile
        The rail profile, m.
    """
    return _lookup(name, RAILS, "rail")
