"""The rigid contact geometry of a wheelset against its lateral displacement: conical wheels or a table.

The wheel-rail formulation (:mod:`railhunt.nonlinear.wheelrail`) takes the contact-point quantities as
functions of the relative lateral displacement ``u = y - eta``: rolling radii and contact angles of both wheels
and, from a table that has them, the lateral contact positions, the roll and the contact ellipse's creep rows
(:mod:`railhunt.nonlinear.pointcoefficients`). Conical wheels are evaluated in closed form; a table is
interpolated by PCHIP (Fritsch & Carlson 1980), all its columns in one gather of the cubic's coefficients.
Wheel 1 ("left") is on the ``+y`` side; contact angles are positive towards each wheel's flange.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from railhunt.contact.pointwise import point_creep
from railhunt.errors import RailhuntError
from railhunt.nonlinear.creepkernel import compiled, flat

__all__ = ["Geometry", "conical_geometry", "table_geometry"]


@dataclass(frozen=True, eq=False)
class Geometry:
    """Rigid contact geometry against the relative lateral displacement u (m).

    ``columns`` holds, on the grid ``y``, the rolling radii and contact angles of both wheels
    (left = the +y side); ``conical`` geometries are evaluated in closed form instead.

    A table is interpolated by the shape-preserving piecewise cubic Hermite interpolant (PCHIP;
    Fritsch & Carlson 1980, "Monotone piecewise cubic interpolation", SIAM J. Numer. Anal. 17, 238-246;
    SciPy's ``PchipInterpolator``), which is C1: the forces and their Jacobian are continuous across
    the table's nodes (a linear interpolant kinks at every node, which breaks Newton's method on a
    periodic orbit and its monodromy), and it neither overshoots nor oscillates where the flange makes
    the table steep. The interpolant passes through the nodes; beyond the range, the end values.

    Attributes
    ----------
    name : str
        The geometry's name (``"conical"``, a profile pair, or a table's file name).
    r0 : float
        Nominal rolling radius, m.
    y : numpy.ndarray or None
        The table's lateral displacements, m (None for conical wheels).
    columns : numpy.ndarray or None
        (4, len(y)): r_left, r_right (m), delta_left, delta_right (rad).
    gamma : float
        Conicity of conical wheels.
    angle_slope : float
        d tan(delta_left)/du of conical wheels, 1/m.
    extra : numpy.ndarray or None
        (3, len(y)): e_left, e_right (m, from the wheelset centre) and d roll/du (rad/m).
    creep : numpy.ndarray or None
        (8, len(y)): Kalker's coefficients of the contact ellipse at each node per unit normal load, left and
        right: f11 / N^(2/3), f22 / N^(2/3), f23 / N and a b / N^(2/3)
        (:meth:`railhunt.contact.pointwise.PointCreep.rows`); None where the table has no ellipse.
    creep_absolute : bool
        Whether ``creep`` holds the coefficients themselves (a known shear modulus) or only their variation.
    """

    name: str
    r0: float
    y: np.ndarray | None = None
    columns: np.ndarray | None = None  # (4, n): r_left, r_right, delta_left, delta_right
    gamma: float = 0.0
    angle_slope: float = 0.0  # d tan(delta_L)/du of the conical geometry
    extra: np.ndarray | None = None  # (3, n): e_left, e_right (m, from the wheelset centre), d roll / du
    creep: np.ndarray | None = None  # (8, n): f11, f22 / N^(2/3), f23 / N, ab / N^(2/3); left, right each
    creep_absolute: bool = False

    def __post_init__(self):
        uniform = False
        if self.y is not None:
            d = np.diff(self.y)
            uniform = bool(np.allclose(d, d[0], rtol=1e-9, atol=0))
            parts = [np.asarray(p, dtype=float) for p in (self.columns, self.extra, self.creep) if p is not None]
            rows = np.vstack(parts)
            pp = PchipInterpolator(self.y, rows, axis=1, extrapolate=False)
            # pp.c: (4 powers, intervals, rows), highest power first, in s = u - y_k
            coef = np.transpose(pp.c, (0, 2, 1))  # (4, rows, m)
            nr = rows.shape[0]
            ne = 0 if self.extra is None else 3
            object.__setattr__(self, "_coef", {})
            slices = (("columns", slice(0, 4)), ("extra", slice(4, 4 + ne)), ("creep", slice(4 + ne, nr)),
                      ("all", slice(0, nr)))  # fmt: skip
            object.__setattr__(self, "_split", (4, 4 + ne))
            # the kernel's block (:meth:`wheels`): each wheel's rows with the left wheel's again after the right
            # one's, so that a quantity's own (rows 0, 1) and other wheel's (rows 1, 2) are contiguous slices
            order = [0, 1, 0, 2, 3, 2] + ([4, 5, 4, 6, 6] if ne else []) + list(range(4 + ne, nr))
            coef = np.concatenate([coef, coef[:, order, :]], axis=1)
            slices += (("wheels", slice(nr, nr + len(order))),)
            # one interval more, at the table's end: the end value and slope (where a uniform table's location clamps),
            # each as the last interval's cubic gives it at s = h (the same operations, so the same numbers)
            h = self.y[-1] - self.y[-2] if not uniform else (self.y[-1] - self.y[0]) / (self.y.size - 1)
            last = coef[:, :, -1]
            end = last[0] * h
            end += last[1]
            end *= h
            end += last[2]
            end *= h
            end += last[3]
            pad = np.zeros(coef.shape[:2] + (1,))
            pad[2, :, 0] = (3.0 * last[0] * h + 2.0 * last[1]) * h + last[2]
            pad[3, :, 0] = end
            coef = np.concatenate([coef, pad], axis=2)
            for name, sl in slices:  # the cubic's coefficients of every row on every interval: (4 powers, rows, m)
                self._coef[name] = np.ascontiguousarray(coef[:, sl, :])
            object.__setattr__(self, "_inv_h", (self.y.size - 1) / (self.y[-1] - self.y[0]))
            object.__setattr__(self, "_h", (self.y[-1] - self.y[0]) / (self.y.size - 1))
            object.__setattr__(self, "_y", np.ascontiguousarray(self.y, dtype=float))
        object.__setattr__(self, "uniform", uniform)
        object.__setattr__(self, "_by_shape", {})

    def _interpolate(self, which, u, derivative=False, trig=None):
        """The rows of block ``which`` at u, (rows, *u.shape): the interval of u (clamped to the table: its end values
        beyond it), its cubic by Horner's rule, compiled (:func:`railhunt.nonlinear.compiled.table`); with
        ``trig = (first, count)`` the cosines and sines of ``count`` rows from ``first`` appended."""
        shape = np.shape(u)
        first, count = (0, 0) if trig is None else trig
        coef = self._coef[which]
        out = compiled().table(
            flat(u, shape), coef, self.uniform, self._y, self._inv_h, self._h, derivative, first, count
        )
        return out.reshape((coef.shape[1] + 2 * count,) + shape)

    def _conical(self, u, trig):
        """Conical wheels' r_L, r_R, r_L, delta_L, delta_R, delta_L (and the cosines and sines): (6 or 12, *u.shape)."""
        shape = np.shape(u)
        p = self._by_shape.get(shape)
        if p is None:  # r0, gamma and the angle's slope at u's shape (one per wheelset, or one), built once per shape
            p = tuple(flat(a, shape) for a in (self.r0, self.gamma, self.angle_slope))
            if len(self._by_shape) < 64:
                self._by_shape[shape] = p
        out = compiled().conical(flat(u, shape), *p, trig)
        return out.reshape((out.shape[0],) + shape)

    def __call__(self, u):
        """(r_left, r_right, delta_left, delta_right) at u, as one array (4, *u.shape).

        Beyond a table's range, its end values. One gather of the cubic's coefficients serves all four columns.
        """
        u = np.asarray(u, dtype=float)
        if self.columns is None:
            return self._conical(u, False)[[0, 1, 3, 4]]
        return self._interpolate("columns", u)

    def derivative(self, u):
        """d/du of (r_left, r_right, delta_left, delta_right) at u, shape ``(4, *u.shape)`` (zero beyond a table).

        Parameters
        ----------
        u : float or numpy.ndarray
            Relative lateral displacement, m.

        Returns
        -------
        numpy.ndarray
            The derivatives, 1 and rad/m.
        """
        u = np.asarray(u, dtype=float)
        if self.columns is None:
            g = np.broadcast_to(np.asarray(self.gamma, dtype=float), u.shape)
            dd = self.angle_slope / (1.0 + (self.angle_slope * u) ** 2)
            return np.stack([g, -g, dd, -dd])
        return self._interpolate("columns", u, derivative=True)

    def extras(self, u):
        """``(e_left, e_right, d roll / du)`` at u, of shape ``(3, *u.shape)``, or None where the geometry has none.

        None stands for the contact points at the half gauge of each wheelset and no roll (conical wheels).
        """
        if self.extra is None:
            return None
        return self._interpolate("extra", np.asarray(u, dtype=float))

    def creeps(self, u):
        """The ``creep`` rows at u, of shape ``(8, *u.shape)``, or None where the geometry has no ellipse.

        Parameters
        ----------
        u : float or numpy.ndarray
            Relative lateral displacement, m.

        Returns
        -------
        numpy.ndarray or None
            f11 / N^(2/3), f22 / N^(2/3) (left, right), f23 / N (left, right), a b / N^(2/3) (left, right).
        """
        if self.creep is None:
            return None
        return self._interpolate("creep", np.asarray(u, dtype=float))

    def point(self, u):
        """``(self(u), self.extras(u), self.creeps(u))`` in one gather of the interpolant's coefficients (the hot path).

        Parameters
        ----------
        u : numpy.ndarray
            Relative lateral displacement, m.

        Returns
        -------
        columns, extras, creeps : numpy.ndarray or None
            As :meth:`__call__`, :meth:`extras` and :meth:`creeps`.
        """
        if self.columns is None or (self.extra is None and self.creep is None):
            return self(u), self.extras(u), self.creeps(u)
        g = self._interpolate("all", np.asarray(u, dtype=float))
        i, j = self._split
        return g[:i], (g[i:j] if self.extra is not None else None), (g[j:] if self.creep is not None else None)

    def wheels(self, u):
        """The kernel's contact-point quantities at u, each wheel's rows with the left wheel's again last.

        Parameters
        ----------
        u : numpy.ndarray
            Relative lateral displacement per wheelset, m.

        Returns
        -------
        wheel : numpy.ndarray
            ``(6, *u.shape)``: r_left, r_right, r_left (m), delta_left, delta_right, delta_left (rad).
        extras : numpy.ndarray or None
            ``(5, *u.shape)``: e_left, e_right, e_left (m) and d roll / du twice (rad/m), or None
            (as :meth:`extras`).
        creeps : numpy.ndarray or None
            As :meth:`creeps`.
        """
        g, extra, kc, _, _ = self._wheels(u, None)
        return g, extra, kc

    def wheels_trig(self, u):
        """:meth:`wheels` and the cosines and sines of the three contact angles, in one compiled call (the hot path).

        Parameters
        ----------
        u : numpy.ndarray
            Relative lateral displacement per wheelset, m.

        Returns
        -------
        wheel, extras, creeps : numpy.ndarray or None
            As :meth:`wheels`.
        cos, sin : numpy.ndarray
            ``(3, *u.shape)``: cos and sin of delta_left, delta_right, delta_left.
        """
        return self._wheels(u, (3, 3))

    def _wheels(self, u, trig):
        if self.columns is None:
            out = self._conical(u, trig is not None)
            return out[:6], None, None, out[6:9], out[9:12]
        g = self._interpolate("wheels", u, trig=trig)
        j = 6 if self.extra is None else 11
        nr = g.shape[0] - (0 if trig is None else 6)
        extra = g[6:11] if self.extra is not None else None
        creep = g[j:nr] if self.creep is not None else None
        return g[:6], extra, creep, g[nr : nr + 3], g[nr + 3 : nr + 6]

    def evaluate(self, u):
        """``(self(u), self.extras(u))`` in one gather of the interpolant's coefficients.

        Parameters
        ----------
        u : numpy.ndarray
            Relative lateral displacement, m.

        Returns
        -------
        columns : numpy.ndarray
            ``(4, *u.shape)``, as :meth:`__call__`.
        extras : numpy.ndarray or None
            ``(3, *u.shape)``, as :meth:`extras`.
        """
        g, e, _ = self.point(u)
        return g, e

    @property
    def y_range(self) -> tuple[float, float]:
        """The table's lateral range (m), infinite for conical wheels."""
        return (-math.inf, math.inf) if self.y is None else (float(self.y[0]), float(self.y[-1]))


def conical_geometry(gamma: float, r0: float, angle_slope: float) -> Geometry:
    """Conical wheels: r = r0 +- gamma u and tan(delta_L) = -tan(delta_R) = angle_slope u (linear).

    With ``angle_slope = c_g / (2 Q)`` the gravitational force is ``-c_g u``, as in the paper's eq. (5).

    Parameters
    ----------
    gamma : float or numpy.ndarray
        Equivalent conicity (dimensionless), or one per wheelset.
    r0 : float or numpy.ndarray
        Centred rolling radius, m, or one per wheelset.
    angle_slope : float or numpy.ndarray
        d tan(delta) / du, 1/m, or one per wheelset.

    Returns
    -------
    Geometry
        The conical contact geometry.
    """

    def value(x):
        x = np.asarray(x, dtype=float)
        return float(x) if x.ndim == 0 else x

    return Geometry(name="conical", r0=value(r0), gamma=value(gamma), angle_slope=value(angle_slope))


def table_geometry(table, r0: float | None = None, name: str = "table") -> Geometry:
    """A geometry from a contact table (``railhunt.contact.ContactTable`` or anything with its arrays).

    Reads ``y``, ``rolling_radius_left/right`` and ``contact_angle_left/right`` (SI; left wheel on
    the +y side, angles positive towards each wheel's flange). ``r0`` defaults to the mean rolling
    radius at y = 0. The contact ellipse and Kalker's coefficients at every node come from the table's
    ``point_creep()`` where it has one (a table file with the ellipse's columns), else from the profiles'
    curvatures (:func:`railhunt.contact.pointwise.point_creep`); a table with neither has none.

    Parameters
    ----------
    table : ContactTable
        Or any object with the arrays ``y`` (m), ``rolling_radius_left/right`` (m) and
        ``contact_angle_left/right`` (rad).
    r0 : float, optional
        Centred rolling radius, m.
    name : str, optional
        Name of the geometry.

    Returns
    -------
    Geometry
        The tabulated contact geometry.
    """
    try:
        y = np.asarray(table.y, dtype=float)
        cols = np.vstack(
            [
                np.asarray(table.rolling_radius_left, dtype=float),
                np.asarray(table.rolling_radius_right, dtype=float),
                np.asarray(table.contact_angle_left, dtype=float),
                np.asarray(table.contact_angle_right, dtype=float),
            ]
        )
    except AttributeError as exc:
        raise RailhuntError(f"contact table: missing column ({exc})") from None
    if y.ndim != 1 or y.size < 2 or np.any(np.diff(y) <= 0) or cols.shape[1] != y.size:
        raise RailhuntError("contact table: y must be increasing, with one value of every column per y")
    if not np.all(np.isfinite(cols)):
        raise RailhuntError("contact table: non-finite rolling radius or contact angle")
    if not y[0] < 0 < y[-1]:
        raise RailhuntError("contact table: its y range must include the centred position y = 0")
    if r0 is None:
        r0 = 0.5 * float(np.interp(0.0, y, cols[0]) + np.interp(0.0, y, cols[1]))
    extra = None
    cy_l, cy_r, roll = (getattr(table, k, None) for k in ("contact_y_left", "contact_y_right", "roll"))
    if cy_l is not None and cy_r is not None and roll is not None:
        extra = np.vstack(
            [np.asarray(cy_l, float) - y, y - np.asarray(cy_r, float), np.gradient(np.asarray(roll, float), y)]
        )
        if not np.all(np.isfinite(extra)) or np.any(extra[:2] <= 0):
            raise RailhuntError("contact table: non-finite or crossed lateral contact positions or roll")
    pc = table.point_creep() if hasattr(table, "point_creep") else None
    if pc is None and hasattr(table, "curvature_rail_left"):
        pc = point_creep(table)
    creep = None if pc is None else pc.rows()
    return Geometry(
        name=name,
        r0=float(r0),
        y=y,
        columns=cols,
        extra=extra,
        creep=creep,
        creep_absolute=pc is not None and pc.G is not None,
    )
