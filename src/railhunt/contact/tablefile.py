"""A user's contact table as a CSV file: read, check, complete; and railhunt's table in the same format.

The columns (SI; the left wheel is on the +y side, contact angles positive towards each wheel's flange):

``y``
    m, the wheelset's lateral displacement relative to the track, increasing (required).
``r_left``, ``r_right``
    m, rolling radii (required).
``delta_left``, ``delta_right``
    rad, contact angles (required).
``e_left``, ``e_right``
    m, lateral positions of the contact points from the wheelset centre (optional; default the
    model's half gauge: *taken from the model*).
``roll``
    rad, the wheelset's roll, positive when its left side rises (optional; default
    (r_left - r_right) / (e_left + e_right), the roll of an axle on its two rolling radii: *computed*).
``a_left``, ``b_left``, ``a_right``, ``b_right``
    m, contact ellipse semi-axes (optional).
``c11_left``, ``c22_left``, ``c23_left``, ``c11_right``, ``c22_right``, ``c23_right``
    Kalker's coefficients (optional).
``n_left``, ``n_right``
    N, the normal force the ellipse was computed under (optional; default Q / cos delta with the model's
    wheel load Q: *computed*).

With the ellipse and Kalker's columns, each row's creep coefficients are f11 = G a b c11, f22 = G a b c22 and
f23 = G (a b)^1.5 c23 (Kalker, 1967) under the load n, and at the run's normal force N they scale as
(N/n)^(2/3), (N/n)^(2/3) and N/n (Hertz; :mod:`railhunt.contact.pointwise`). With ``shear_modulus`` G the
runtime takes them per row as they are; without G, the model's coefficients follow their variation along y
(only the ratios to the centred row mean anything then); a table without those columns keeps the model's
constant coefficients (*taken from the model*).
:attr:`ContactTableFile.provenance` says, per column, whether it came from the file, was computed or
was taken from the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from railhunt.contact.pointwise import PointCreep, point_creep, point_creep_from_columns
from railhunt.errors import RailhuntError
from railhunt.model.files import read_text

__all__ = ["REQUIRED", "OPTIONAL", "ContactTableFile", "read_contact_table", "table_columns", "file_columns"]

#: Columns every table has.
REQUIRED = ("y", "r_left", "r_right", "delta_left", "delta_right")
#: Columns a table may have.
OPTIONAL = (
    "e_left",
    "e_right",
    "roll",
    "a_left",
    "b_left",
    "a_right",
    "b_right",
    "c11_left",
    "c22_left",
    "c23_left",
    "c11_right",
    "c22_right",
    "c23_right",
    "n_left",
    "n_right",
)
#: A contact angle above this (rad) is taken for degrees.
MAX_ANGLE = 1.6


@dataclass(frozen=True, eq=False)
class ContactTableFile:
    """A contact table read from a CSV file, with the arrays :func:`railhunt.nonlinear.table_geometry` reads.

    ``columns`` holds every column (given or completed) by its file name; ``provenance`` says for each
    whether it is ``"file"``, ``"computed: ..."`` or ``"model"``; ``coefficients`` the centred
    position's f11, f22, f23 per wheel (N, N, N m; averaged over the two wheels) where the file gives
    them with a shear modulus, else None.

    Attributes
    ----------
    name : str
        The file's path.
    columns : dict of str to numpy.ndarray
        Every column by its file name, given or completed (SI: m, rad).
    provenance : dict of str to str
        Per column: ``"file"``, ``"computed: ..."`` or ``"model"``.
    coefficients : dict or None
        The centred position's f11, f22 (N) and f23 (N m) per wheel, where the file gives them with a shear
        modulus.
    info : dict
        Free-form metadata.
    shear_modulus : float or None
        G, Pa, as given (None: the table's ellipse gives only the coefficients' variation).
    """

    name: str
    columns: dict
    provenance: dict
    coefficients: dict | None = None
    info: dict = field(default_factory=dict)
    shear_modulus: float | None = None

    def point_creep(self) -> PointCreep | None:
        """The ellipse and Kalker's coefficients of every row (:class:`~railhunt.contact.pointwise.PointCreep`).

        Returns
        -------
        PointCreep or None
            None when the file has no ellipse and Kalker's columns.
        """
        if "a_left" not in self.columns:
            return None
        if "n_left" not in self.columns:
            raise RailhuntError(
                f"{self.name}: the ellipse's columns need n_left, n_right (N) or the model's wheel load"
            )
        return point_creep_from_columns(self.columns, self.shear_modulus)

    @property
    def y(self) -> np.ndarray:
        return self.columns["y"]

    @property
    def rolling_radius_left(self) -> np.ndarray:
        return self.columns["r_left"]

    @property
    def rolling_radius_right(self) -> np.ndarray:
        return self.columns["r_right"]

    @property
    def contact_angle_left(self) -> np.ndarray:
        return self.columns["delta_left"]

    @property
    def contact_angle_right(self) -> np.ndarray:
        return self.columns["delta_right"]

    @property
    def contact_y_left(self) -> np.ndarray:
        return self.columns["y"] + self.columns["e_left"]

    @property
    def contact_y_right(self) -> np.ndarray:
        return self.columns["y"] - self.columns["e_right"]

    @property
    def roll(self) -> np.ndarray:
        return self.columns["roll"]

    @property
    def delta_r(self) -> np.ndarray:
        """Rolling radius difference r_left - r_right, m."""
        return self.columns["r_left"] - self.columns["r_right"]

    @property
    def two_point_contact(self) -> tuple:
        """Intervals of two-point contact: none known (a table holds one contact point per wheel and row)."""
        return ()

    def to_dict(self) -> dict:
        """Name, range, rows and where each column came from."""
        return {
            "name": self.name,
            "rows": int(self.y.size),
            "y_range": [float(self.y[0]), float(self.y[-1])],
            "provenance": dict(self.provenance),
            "coefficients": None if self.coefficients is None else {k: float(v) for k, v in self.coefficients.items()},
        }

    def model_overrides(self, amplitude: float, params) -> dict:
        """A model's conicity ``gamma`` at ``amplitude`` (EN 15302 from the file's Delta r), and f11, f22, f23
        where the file gives them (with a shear modulus) and the model has them.

        Parameters
        ----------
        amplitude : float
            Wheelset amplitude, m; the table must cover +-amplitude.
        params : mapping
            The model's parameters (names and SI values).

        Returns
        -------
        dict
            name -> SI value, to pass to ``Parameters.updated``.
        """
        from railhunt.contact.conicity import equivalent_conicity
        from railhunt.contact.linear import KALKER_NAMES

        names = set(params)
        if "gamma" not in names:
            raise RailhuntError(f"{self.name}: this model has no conicity 'gamma' to take from the table")
        self.check_range(-amplitude, amplitude, f"the amplitude {amplitude * 1e3:g} mm")
        delta_r = self.rolling_radius_left - self.rolling_radius_right
        out = {"gamma": float(equivalent_conicity((self.y, delta_r), [amplitude]).conicity[0])}
        if self.coefficients is not None and all(name in names for name in KALKER_NAMES):
            out.update({name: float(self.coefficients[name]) for name in KALKER_NAMES if name in self.coefficients})
        return out

    def check_range(self, lo: float, hi: float, what: str = "the run") -> None:
        """Refuse a table that does not cover [lo, hi] (m), naming the column and the row at the end it misses."""
        if lo < self.y[0]:
            raise RailhuntError(
                f"{self.name}: column y, row 2: the table starts at {self.y[0]:g} m, {what} reaches {lo:g} m"
            )
        if hi > self.y[-1]:
            raise RailhuntError(
                f"{self.name}: column y, row {self.y.size + 1}: the table ends at {self.y[-1]:g} m, "
                f"{what} reaches {hi:g} m"
            )


def _parse(path: Path) -> tuple[list[str], np.ndarray]:
    lines = read_text(path, "the contact table", "CSV").splitlines()
    if not lines:
        raise RailhuntError(f"{path}: empty; the first line is the header ({','.join(REQUIRED)}, ...)")
    header = [c.strip().lower() for c in lines[0].split(",")]
    known = set(REQUIRED) | set(OPTIONAL)
    for j, name in enumerate(header, start=1):
        if name not in known:
            raise RailhuntError(f"{path}: column {j} of the header, {name!r}, is not a contact-table column")
    if len(set(header)) != len(header):
        raise RailhuntError(f"{path}: the header names a column twice")
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise RailhuntError(f"{path}: the header lacks the column(s) {', '.join(missing)}")
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        if len(cells) != len(header):
            raise RailhuntError(f"{path}: row {k} has {len(cells)} values, the header {len(header)}")
        vals = []
        for name, cell in zip(header, cells):
            try:
                x = float(cell)
            except ValueError:
                raise RailhuntError(f"{path}: column {name}, row {k}: {cell.strip()!r} is not a number") from None
            if not math.isfinite(x):
                raise RailhuntError(f"{path}: column {name}, row {k}: {cell.strip()} (NaN or infinite)")
            vals.append(x)
        rows.append(vals)
    if len(rows) < 3:
        raise RailhuntError(f"{path}: needs at least 3 rows, found {len(rows)}")
    return header, np.array(rows)


def read_contact_table(
    path,
    *,
    half_gauge: float | None,
    shear_modulus: float | None = None,
    wheel_load: float | None = None,
    sources: dict | None = None,
) -> ContactTableFile:
    """Read, check and complete a contact table (the columns of the module docstring).

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV file, first line the header.
    half_gauge : float or None
        The model's half gauge, m: the contact positions where the file has no ``e_left``, ``e_right``
        (None: such a file is refused).
    shear_modulus : float, optional
        G, Pa: with the ellipse and Kalker's columns, the creep coefficients of each point (a file without
        those columns is refused).
    wheel_load : float, optional
        The model's static wheel load Q, N: the ellipse's normal force Q / cos(delta) where the file has no
        ``n_left``, ``n_right``.
    sources : dict, optional
        What the provenance calls the origin of ``half_gauge`` (default ``"model"``) and of ``wheel_load``
        (default ``"the model's static wheel load"``), by those two keys: ``railhunt contact``, which has
        no model, names its options.

    Returns
    -------
    ContactTableFile

    Raises
    ------
    RailhuntError
        One line naming the file, column and row: a value that is not a finite number, ``y`` not
        increasing, an angle above 1.6 rad (degrees?), a radius or contact position not positive, a
        range that does not contain y = 0, ellipse and Kalker's columns given in part, no contact positions
        and no ``half_gauge``, or a shear modulus without the ellipse's columns.
    """
    path = Path(path)
    header, data = _parse(path)
    cols = {name: data[:, j] for j, name in enumerate(header)}
    row = lambda i: int(i) + 2  # noqa: E731  (the header is row 1)
    bad = np.flatnonzero(np.diff(cols["y"]) <= 0)
    if bad.size:
        raise RailhuntError(f"{path}: column y, row {row(bad[0] + 1)}: not increasing (y must increase)")
    if not cols["y"][0] < 0 < cols["y"][-1]:
        raise RailhuntError(f"{path}: column y: its range must contain the centred position y = 0")
    for name in ("delta_left", "delta_right"):
        big = np.flatnonzero(np.abs(cols[name]) > MAX_ANGLE)
        if big.size:
            raise RailhuntError(
                f"{path}: column {name}, row {row(big[0])}: {cols[name][big[0]]:g} is above {MAX_ANGLE} rad; "
                "contact angles are in radians, not degrees"
            )
    for name in ("r_left", "r_right", "e_left", "e_right", "a_left", "b_left", "a_right", "b_right", "n_left",
                 "n_right", "c11_left", "c22_left", "c23_left", "c11_right", "c22_right", "c23_right"):  # fmt: skip
        if name in cols and np.any(cols[name] <= 0):
            k = np.flatnonzero(cols[name] <= 0)[0]
            unit = {"n": " (N)", "a": " (m)", "b": " (m)", "r": " (m)", "e": " (m)"}.get(name.split("_")[0], "")
            raise RailhuntError(f"{path}: column {name}, row {row(k)}: {cols[name][k]:g} must be positive{unit}")
    provenance = {name: "file" for name in header}
    sources = {k: v for k, v in (sources or {}).items() if v is not None}
    lacking = [f"e_{side}" for side in ("left", "right") if f"e_{side}" not in cols]
    if lacking and half_gauge is None:
        raise RailhuntError(
            f"{path}: the header has no {', '.join(lacking)} (the contact positions) and no half gauge is given to "
            "complete it (--half-gauge E, e.g. 0.75m)"
        )
    for name in lacking:
        cols[name] = np.full_like(cols["y"], float(half_gauge))
        provenance[name] = sources.get("half_gauge", "model")
    if "roll" not in cols:
        cols["roll"] = (cols["r_left"] - cols["r_right"]) / (cols["e_left"] + cols["e_right"])
        provenance["roll"] = "computed: (r_left - r_right) / (e_left + e_right)"
    kalker = [f"{k}_{side}" for side in ("left", "right") for k in ("a", "b", "c11", "c22", "c23")]
    given = [k for k in kalker if k in cols]
    coefficients = None
    if given and len(given) != len(kalker):
        lacking = ", ".join(k for k in kalker if k not in cols)
        raise RailhuntError(f"{path}: the ellipse and Kalker's columns come together; the header lacks {lacking}")
    if shear_modulus is not None and not (shear_modulus > 0 and math.isfinite(shear_modulus)):
        raise RailhuntError(f"--shear-modulus: must be a positive number of Pa, got {shear_modulus!r}")
    if shear_modulus is not None and not given:
        raise RailhuntError("--shear-modulus: the contact table has no ellipse and Kalker's columns (a_*, c11_*, ...)")
    if given and ("n_left" in cols) != ("n_right" in cols):
        raise RailhuntError(
            f"{path}: the normal forces come together; the header lacks n_{'right' if 'n_left' in cols else 'left'}"
        )
    if given and "n_left" not in cols and wheel_load is not None:
        for side in ("left", "right"):
            cols[f"n_{side}"] = float(wheel_load) / np.cos(cols[f"delta_{side}"])
            provenance[f"n_{side}"] = "computed: Q / cos(delta), " + sources.get(
                "wheel_load", "the model's static wheel load"
            )
    if given and shear_modulus is not None:
        G, y = float(shear_modulus), cols["y"]
        f = {}
        for side in ("left", "right"):
            ab = np.interp(0.0, y, cols[f"a_{side}"] * cols[f"b_{side}"])
            f[side] = (
                G * ab * np.interp(0.0, y, cols[f"c11_{side}"]),
                G * ab * np.interp(0.0, y, cols[f"c22_{side}"]),
                G * ab**1.5 * np.interp(0.0, y, cols[f"c23_{side}"]),
            )
        coefficients = {k: 0.5 * (f["left"][i] + f["right"][i]) for i, k in enumerate(("f11", "f22", "f23"))}
        for k in ("f11", "f22", "f23"):
            provenance[k] = "computed: G a b c11, G a b c22, G (a b)^1.5 c23 at every row, scaled with the run's N"
    elif given:
        for k in ("f11", "f22", "f23"):
            provenance[k] = (
                "model: at y = 0, following the table's G a b c_ij along y and the run's N (no --shear-modulus)"
            )
    else:
        for k in ("f11", "f22", "f23"):
            provenance[k] = "model: constant (the table has no ellipse and Kalker's columns)"
    return ContactTableFile(
        name=str(path),
        columns=cols,
        provenance=provenance,
        coefficients=coefficients,
        shear_modulus=None if shear_modulus is None else float(shear_modulus),
    )


def file_columns(table: ContactTableFile) -> tuple[list[str], list[np.ndarray]]:
    """The columns of a table read from a file, given or completed, in the file format's order (to write back).

    Parameters
    ----------
    table : ContactTableFile
        A table of :func:`read_contact_table`.

    Returns
    -------
    names, values : list of str, list of numpy.ndarray
        :data:`REQUIRED`, then the :data:`OPTIONAL` columns the table has (the contact positions and the
        roll always: completed where the file lacks them), with their arrays (SI).
    """
    names = [name for name in (*REQUIRED, *OPTIONAL) if name in table.columns]
    return names, [np.asarray(table.columns[name], dtype=float) for name in names]


def table_columns(table, wheel_load: float = 51250.0) -> tuple[list[str], list[np.ndarray]]:
    """The columns of railhunt's :class:`~railhunt.contact.table.ContactTable` in the file format.

    Parameters
    ----------
    table : ContactTable
        A table of :func:`railhunt.contact.geometry.contact_table`.
    wheel_load : float, optional
        Static wheel load Q, N: the ellipse's columns are those under the normal force n = Q / cos(delta)
        (any Q gives the same coefficients per unit load; the default is coach17's 51.25 kN).

    Returns
    -------
    names, values : list of str, list of numpy.ndarray
        ``y, r_left, r_right, delta_left, delta_right, e_left, e_right, roll`` and, where the table has the
        profiles' curvatures, ``a_*, b_*, c11_*, c22_*, c23_*`` (the Hertz ellipse and Kalker's coefficients
        of :func:`railhunt.contact.pointwise.point_creep`) and ``n_*``, with their arrays (SI).
    """
    y = np.asarray(table.y, dtype=float)
    values = [
        y,
        np.asarray(table.rolling_radius_left, dtype=float),
        np.asarray(table.rolling_radius_right, dtype=float),
        np.asarray(table.contact_angle_left, dtype=float),
        np.asarray(table.contact_angle_right, dtype=float),
        np.asarray(table.contact_y_left, dtype=float) - y,
        y - np.asarray(table.contact_y_right, dtype=float),
        np.asarray(table.roll, dtype=float),
    ]
    names = [*REQUIRED, "e_left", "e_right", "roll"]
    pc = point_creep(table)
    if pc is not None:
        load = float(wheel_load) / np.cos(np.vstack([values[3], values[4]]))
        f = pc.coefficients(load)
        for i, side in enumerate(("left", "right")):
            names += [f"{k}_{side}" for k in ("a", "b", "c11", "c22", "c23")]
            values += [f["a"][i], f["b"][i], pc.c11[i], pc.c22[i], pc.c23[i]]
        names += ["n_left", "n_right"]
        values += [load[0], load[1]]
    return names, values
