"""The Profile type, a wheel or rail profile sampled on a fine grid, and measured profiles read from CSV.

A profile is stored sampled every 0.01 mm (``STEP``) with its slope dz/dy and curvature d2z/dy2:
computed analytically for the standard profiles (:mod:`railhunt.contact.standard`), from a
smoothing-free cubic spline for measured ones. The frames of wheel and rail profiles are those of
:mod:`railhunt.contact.profiles`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

from railhunt.errors import RailhuntError
from railhunt.model.files import read_text

__all__ = ["Profile", "read_profile", "read_columns", "read_csv_columns", "STEP"]

#: Sampling step of the stored profiles, m (0.01 mm).
STEP = 1e-5


@dataclass(frozen=True)
class Profile:
    """A wheel or rail profile sampled on a fine grid.

    Attributes
    ----------
    name : str
    kind : {"wheel", "rail"}
    y, z, slope, curvature : ndarray
        Lateral coordinate (increasing), height, dz/dy and d2z/dy2 in the profile's own frame (see module).
    back_to_taping : float
        Wheel only: distance from the back of the flange to the taping line, m.
    source : str
        Where the definition comes from.
    """

    name: str
    kind: str
    y: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    slope: np.ndarray = field(repr=False)
    curvature: np.ndarray = field(repr=False)
    back_to_taping: float = 0.0
    source: str = ""

    def to_dict(self) -> dict:
        """The profile as plain lists (SI)."""
        return {
            "name": self.name,
            "kind": self.kind,
            "y": self.y.tolist(),
            "z": self.z.tolist(),
            "back_to_taping": self.back_to_taping,
            "source": self.source,
        }


def read_profile(path, kind: str, *, mirror: bool = False, back_to_taping: float = 0.070) -> Profile:
    """A measured profile from a CSV file with the header ``y,z`` (metres, the frame of the module docstring).

    Rows may run either way in y. ``mirror=True`` negates y (a profile measured on the other side).
    A non-numeric or NaN value, fewer than 5 points, or y not strictly monotonic (a profile that
    turns back on itself) raises :class:`RailhuntError` naming the file and the row.

    Parameters
    ----------
    path : path
        The CSV file.
    kind : {"wheel", "rail"}
    mirror : bool
        Negate y (a profile measured on the other side).
    back_to_taping : float
        Wheel only: distance from the back of the flange to the taping line (y = 0), m.

    Returns
    -------
    Profile
        Resampled every 0.01 mm by a cubic spline through the points.
    """
    if kind not in ("wheel", "rail"):
        raise RailhuntError(f"profile kind must be 'wheel' or 'rail', not {kind!r}")
    path = Path(path)
    y, z = read_csv_columns(path, ("y", "z"), "the profile")
    steps = np.diff(y)
    if not (np.all(steps > 0) or np.all(steps < 0)):
        k = int(np.flatnonzero(np.sign(steps) != np.sign(steps[0]))[0]) if steps[0] != 0 else 0
        raise RailhuntError(
            f"{path}: y is not strictly monotonic at row {k + 3} (y = {y[k + 1]:.6g} m): the profile turns back"
            " on itself or repeats a point"
        )
    if mirror:
        y = -y
    if y[-1] < y[0]:
        y, z = y[::-1], z[::-1]
    spline = CubicSpline(y, z)
    grid = np.arange(y[0], y[-1], STEP)
    return Profile(
        path.stem, kind, grid, spline(grid), spline(grid, 1), spline(grid, 2),
        back_to_taping if kind == "wheel" else 0.0, f"measured, {path}",
    )  # fmt: skip


def read_csv_columns(path, names: tuple[str, str], what: str) -> tuple[np.ndarray, np.ndarray]:
    """Two float columns of a CSV file whose first line is the header ``names`` (metres).

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV file.
    names : tuple of (str, str)
        The header's two column names, e.g. ``("y", "z")`` (compared without case and spaces).
    what : str
        What the file holds, for the error messages (``"the profile"``).

    Returns
    -------
    first, second : numpy.ndarray
        The two columns (see :func:`read_columns`).

    Raises
    ------
    RailhuntError
        If the file cannot be read, its header is not ``names`` or a row is bad (:func:`read_columns`).
    """
    path = Path(path)
    lines = read_text(path, what, "CSV").splitlines()
    if not lines or [c.strip().lower() for c in lines[0].split(",")] != list(names):
        raise RailhuntError(f"{path}: the first line must be the header '{','.join(names)}' (metres)")
    return read_columns(path, lines, names)


def read_columns(path: Path, lines: list[str], names: tuple[str, str]) -> tuple[np.ndarray, np.ndarray]:
    """Two float columns from CSV lines after the header; NaN or text is an error naming the row.

    Parameters
    ----------
    path : pathlib.Path
        File the lines come from (used only in error messages).
    lines : list of str
        The file's lines; the first is the header and is skipped, blank lines are ignored.
    names : tuple of (str, str)
        Names of the two columns (used only in error messages), e.g. ``("y", "z")``.

    Returns
    -------
    first, second : numpy.ndarray
        The two columns as float arrays, in the file's units (no conversion is done).

    Raises
    ------
    RailhuntError
        If a row is not two finite numbers, or fewer than 5 data rows are present.
    """
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            raise RailhuntError(f"{path}: row {k} is not two numbers: {line.strip()!r}") from None
        if len(vals) != 2:
            raise RailhuntError(f"{path}: row {k} has {len(vals)} values, expected 2 ({','.join(names)})")
        if not all(math.isfinite(v) for v in vals):
            raise RailhuntError(f"{path}: row {k} has a NaN or infinite value: {line.strip()!r}")
        rows.append(vals)
    if len(rows) < 5:
        raise RailhuntError(f"{path}: needs at least 5 rows of {','.join(names)}, found {len(rows)}")
    data = np.array(rows)
    return data[:, 0], data[:, 1]
