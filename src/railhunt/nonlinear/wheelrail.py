"""Wheel-rail forces of a vehicle's wheelsets: contact geometry, creep law, and the generated formulation.

The formulation is derived once, symbolically, in ``derivation/wheelrail.py`` and emitted into every
generated module (``wheelrail_creepages``, ``wheelrail_normal_force``, ``wheelrail_forces``,
``contact_parameters``): rigid contact with the wheelset's lift and roll following the geometry (True &
Jensen, 1994; Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics*, 2006), creepages in the contact
plane with the spin of the rolling and (for Kalker's law) of the yaw rate (Shen, Hedrick & Elkins, 1983;
Kalker, 1967/1990), normal forces from the wheelset's vertical and roll equilibrium with the vertical
components of the creep forces. This module supplies what the formulation takes as functions of the
relative lateral displacement ``u = y - eta`` (the contact geometry: rolling radii, contact angles and,
from a table that has them, the lateral contact positions and the roll), calls the creep law
(:mod:`railhunt.nonlinear.creep`) between the generated creepages and normal forces, and adds the flange
spring. Wheel 1 ("left") is on the ``+y`` side; contact angles are positive towards each wheel's flange.

The N <-> creep-force coupling: the linear law's forces do not depend on N, so its normal forces are
exact. A saturating law takes ``normal_iterations`` fixed-point steps (default one) from the static load
along each normal, Q / cos delta: the normal forces of the equilibrium with the creep forces of the
previous step, then the law again at those normal forces; the forces are that last pair (N, F), so
|F| <= mu N holds, and the equilibrium is met up to the change of the last step.

Kalker's coefficients at the contact point. A table geometry with the contact ellipse (from the profiles'
curvatures, or a table file's ellipse columns; :mod:`railhunt.contact.pointwise`) carries, per node and wheel,
f11 / N^(2/3), f22 / N^(2/3), f23 / N and a b / N^(2/3) of the Hertz ellipse and Kalker's c_ij (Kalker 1967,
1990; the practice of Shen, Hedrick & Elkins 1983 and of Iwnicki (ed.) 2006, ch. 7), interpolated with the
geometry in the same gather. Hertz's a b grows as N^(2/3) at a fixed a/b, so at the normal force N of the
evaluation f11, f22 ~ N^(2/3), f23 ~ N and f33 = G (ab)^2 c33 ~ N^(4/3) (c33 held at its centred value:
railhunt has no c33). ``coefficient_mode`` says what is applied:

- ``"scaled"`` (the default): f_ij(u, N) = f_ij,given f_ij,HK(u, N) / f_ij,HK(0, N0), N0 the normal forces at
  rest in the centred position: the model's (or the given) coefficients there, the Hertz-Kalker variation
  elsewhere. At rest the centred wheels already creep (spin from the contact angle, and r(0) != r0), so the
  linearisation at the centre gains the terms (d f / du) xi_0: on S1002/60E1 the Hopf point moves from 35.86
  to 36.46 m/s. On conical wheels (no ellipse) nothing changes and the linear model is exact;
- ``"absolute"``: the Hertz-Kalker values themselves (``--coefficients contact``, a table with G);
- ``"constant"``: the given coefficients everywhere (before issue 22 item 1).

A wheel with N <= 0 has no ellipse (its coefficients are zero). Polach's spin term keeps its constant semi-axes.

Conical contact with Kalker's linear law linearises to each model's own linear contact law (the paper's
eq. 10, or Kalker's with the yaw-rate spin): the derivation checks it symbolically for every wheelset.

Flange contact: with a contact table the flange is in the geometry (the contact angle jumps);
``flange="spring"`` adds a linear spring beyond a clearance (both, for either geometry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PchipInterpolator

from railhunt.contact.pointwise import point_creep
from railhunt.errors import RailhuntError
from railhunt.nonlinear.creep import LAWS, polach_creepage

__all__ = [
    "Geometry",
    "conical_geometry",
    "table_geometry",
    "WheelRail",
    "wheelset_list",
    "contact_coefficients",
    "FLANGE_MODES",
    "COEFFICIENT_MODES",
]

FLANGE_MODES = ("geometry", "spring", "off")
#: How Kalker's coefficients follow the contact point: ``scaled`` (the given centred coefficients times the
#: Hertz-Kalker variation), ``absolute`` (the Hertz-Kalker values of the table), ``constant`` (the given ones).
COEFFICIENT_MODES = ("scaled", "absolute", "constant")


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
            nr, m = rows.shape[0], coef.shape[2]
            ne = 0 if self.extra is None else 3
            object.__setattr__(self, "_coef", {})
            slices = (("columns", slice(0, 4)), ("extra", slice(4, 4 + ne)), ("creep", slice(4 + ne, nr)),
                      ("all", slice(0, nr)))  # fmt: skip
            object.__setattr__(self, "_split", (4, 4 + ne))
            for name, sl in slices:
                c = np.ascontiguousarray(coef[:, sl, :])  # (4, k, m)
                k = c.shape[1]
                offsets = np.arange(4 * k) * m
                flat = c.reshape(-1)
                self._coef[name] = (flat, {dd: offsets.reshape((4, k) + (1,) * dd) for dd in range(4)}, k)
            object.__setattr__(self, "_inv_h", (self.y.size - 1) / (self.y[-1] - self.y[0]))
            object.__setattr__(self, "_h", (self.y[-1] - self.y[0]) / (self.y.size - 1))
        object.__setattr__(self, "uniform", uniform)

    def _locate(self, u):
        """Interval index k and the offset s = u - y_k, clamped to the table (end values beyond it)."""
        y = self.y
        m = y.size - 1
        if self.uniform:  # x = (u - y_0) / h clamped to [0, m]; k its integer part (at most m - 1), s = (x - k) h
            x = (u - y[0]) * self._inv_h
            np.maximum(x, 0.0, out=x)
            np.minimum(x, float(m), out=x)
            k = x.astype(np.intp)
            np.minimum(k, m - 1, out=k)
            x -= k
            x *= self._h
            return k, x
        k = np.clip(np.searchsorted(y, u) - 1, 0, m - 1)
        s = np.minimum(np.maximum(u, y[0]), y[-1]) - y[k]
        return k, s

    def _interpolate(self, which, u, derivative=False):
        flat, offsets, _ = self._coef[which]
        k, s = self._locate(u)
        c = flat[k + offsets[k.ndim]]  # (4, rows, *u.shape)
        if derivative:
            d = (3.0 * c[0] * s + 2.0 * c[1]) * s + c[2]
            inside = (u >= self.y[0]) & (u <= self.y[-1])
            return np.where(inside, d, 0.0)
        out = c[0] * s
        out += c[1]
        out *= s
        out += c[2]
        out *= s
        out += c[3]
        return out

    def __call__(self, u):
        """(r_left, r_right, delta_left, delta_right) at u, as one array (4, *u.shape).

        Beyond a table's range, its end values. One gather of the cubic's coefficients serves all four columns.
        """
        u = np.asarray(u, dtype=float)
        if self.columns is None:
            out = np.empty((4,) + u.shape)
            gu = self.gamma * u
            np.add(self.r0, gu, out=out[0])
            np.subtract(self.r0, gu, out=out[1])
            np.arctan(self.angle_slope * u, out=out[2])
            np.negative(out[2], out=out[3])
            return out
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


def contact_coefficients(geometry: Geometry, wheel_load) -> dict:
    """Kalker's f11, f22, f23 of a geometry's ellipse at the centred position under the static load, per wheelset.

    The mean of the two wheels at u = 0 under N = Q / cos(delta) (the centred coefficients of
    ``--coefficients contact --coefficient-variation constant``).

    Parameters
    ----------
    geometry : Geometry
        A table geometry with its ellipse and a shear modulus.
    wheel_load : numpy.ndarray
        Static wheel load Q per wheelset, N.

    Returns
    -------
    dict
        ``f11``, ``f22`` (N) and ``f23`` (N m), arrays over the wheelsets.
    """
    if geometry.creep is None or not geometry.creep_absolute:
        raise RailhuntError(f"contact {geometry.name}: no contact ellipse with a shear modulus for its coefficients")
    k0 = geometry.creeps(np.zeros(1))[:, 0]
    N0 = np.asarray(wheel_load, float) / np.cos(geometry(np.zeros(1))[2:, 0])[:, None]
    n0 = N0 ** (2.0 / 3.0)
    return {
        "f11": (k0[0:2, None] * n0).mean(axis=0),
        "f22": (k0[2:4, None] * n0).mean(axis=0),
        "f23": (k0[4:6, None] * N0).mean(axis=0),
    }


def wheelset_list(model, wheelsets=None) -> list[dict]:
    """The wheelsets of ``model``: ``wheelsets`` if given, else ``model.wheelsets`` (generated metadata).

    The one place that decides where the wheelsets come from; a model without the metadata is refused
    rather than guessed from coordinate names.

    Parameters
    ----------
    model : Model
        The vehicle model.
    wheelsets : sequence of dict, optional
        Wheelset metadata (keys as ``Model.wheelsets``) overriding the model's.

    Returns
    -------
    list of dict
        Copies of the checked wheelset dicts.
    """
    if wheelsets is None:
        wheelsets = tuple(getattr(model, "wheelsets", ()) or ())
    if not wheelsets:
        raise RailhuntError(
            f"model {model.name!r} has no wheelset metadata (WHEELSETS of the generated module): "
            "regenerate it with a derivation that writes it, or pass the wheelsets explicitly"
        )
    out = []
    for w in wheelsets:
        for key in ("lateral", "yaw", "input", "wheel_load", "half_gauge", "rolling_radius"):
            if not w.get(key):
                raise RailhuntError(f"wheelset {w.get('name', '?')!r}: metadata lacks {key!r}")
        if w["lateral"] not in model.coordinates or w["yaw"] not in model.coordinates:
            raise RailhuntError(f"wheelset {w.get('name', '?')!r}: coordinates {w['lateral']}, {w['yaw']} not in model")
        if w["input"] not in model.inputs:
            raise RailhuntError(f"wheelset {w.get('name', '?')!r}: input {w['input']!r} not in model")
        out.append(dict(w))
    return out


@dataclass(frozen=True, eq=False)
class WheelRail:
    """The wheel-rail forces of every wheelset of a vehicle (vectorised over wheelsets and time).

    ``iy``, ``ipsi``, ``ieta`` are the indices of each wheelset's lateral and yaw coordinates and of
    its input; ``Q``, ``e``, ``r0`` per wheelset (wheel load N, half gauge m, nominal radius m);
    ``yaw_spin`` (1 where the spin has the yaw rate, 0 for the paper's law) and ``yaw_stiffness``
    (N m/rad, the linear law's k_gpsi) per wheelset; ``formulation`` the generated module's
    ``(wheelrail_creepages, wheelrail_normal_force, wheelrail_forces)``.

    Attributes
    ----------
    n : int
        Number of coordinates of the vehicle.
    names : tuple of str
        The wheelsets' names.
    iy, ipsi, ieta : numpy.ndarray
        Each wheelset's lateral and yaw coordinate and its track input, indices.
    Q : numpy.ndarray
        Static wheel load per wheelset, N.
    e : numpy.ndarray
        Half distance of the contact points per wheelset, m.
    r0 : numpy.ndarray
        Nominal rolling radius per wheelset, m.
    geometry : Geometry
        The contact geometry (conical or a table).
    law : str
        Creep law (``LAWS``).
    coefficients : dict
        Kalker's f11, f22, f23, f33 per wheel, N and N m.
    mu : float
        Coefficient of friction.
    law_options : dict
        Options of the creep law (e.g. Polach's k_A, k_S, the contact's semi-axes).
    flange : str
        ``"geometry"``, ``"spring"`` or ``"off"``.
    flange_stiffness : float
        Flange spring stiffness, N/m.
    flange_clearance : float
        Flange clearance of the spring, m.
    yaw_spin : numpy.ndarray or float
        1 where the spin has the yaw rate (the ``kalker`` law), 0 for the paper's law.
    yaw_stiffness : numpy.ndarray or float
        The linear law's k_gpsi per wheelset, N m/rad.
    formulation : tuple or None
        The generated module's (wheelrail_creepages, wheelrail_normal_force, wheelrail_forces).
    normal_iterations : int
        Fixed-point iterations of the normal forces with the creep forces' vertical components.
    coefficient_mode : str
        How the coefficients follow the contact point (``COEFFICIENT_MODES``); with a geometry that has no
        ellipse (conical wheels, a table without it) they are constant whatever the mode.
    """

    n: int
    names: tuple[str, ...]
    iy: np.ndarray
    ipsi: np.ndarray
    ieta: np.ndarray
    Q: np.ndarray
    e: np.ndarray
    r0: np.ndarray
    geometry: Geometry
    law: str = "linear"
    coefficients: dict = field(default_factory=dict)  # f11, f22, f23, f33 (per wheel)
    mu: float = 0.3
    law_options: dict = field(default_factory=dict)
    flange: str = "geometry"
    flange_stiffness: float = 14.6e6
    flange_clearance: float = 9.1e-3
    yaw_spin: np.ndarray | float = 0.0
    yaw_stiffness: np.ndarray | float = 0.0
    formulation: tuple | None = None
    normal_iterations: int = 1
    coefficient_mode: str = "scaled"

    def __post_init__(self):
        if self.law not in LAWS:
            raise RailhuntError(f"unknown creep law {self.law!r}; laws: {', '.join(LAWS)}")
        if self.flange not in FLANGE_MODES:
            raise RailhuntError(f"unknown flange mode {self.flange!r}; modes: {', '.join(FLANGE_MODES)}")
        if not (self.mu > 0 and math.isfinite(self.mu)):
            raise RailhuntError(f"friction coefficient must be positive, got {self.mu!r}")
        if self.formulation is None:
            raise RailhuntError("WheelRail needs the generated formulation (a model module with wheelrail_forces)")
        if int(self.normal_iterations) < 1:
            raise RailhuntError(f"normal_iterations must be at least 1, got {self.normal_iterations!r}")
        object.__setattr__(self, "_Q2", np.ascontiguousarray(np.broadcast_to(self.Q, (2, np.size(self.iy)))))
        object.__setattr__(self, "_inv_r0", 1.0 / np.asarray(self.r0, dtype=float))
        object.__setattr__(self, "_xidx", np.concatenate([self.iy, self.ipsi, self.n + self.iy, self.n + self.ipsi]))
        object.__setattr__(self, "_side", {d: np.array([1.0, -1.0]).reshape((2,) + (1,) * d) for d in range(4)})
        object.__setattr__(self, "_spin", bool(np.any(np.asarray(self.yaw_spin) != 0)))
        object.__setattr__(self, "_kpsi", bool(np.any(np.asarray(self.yaw_stiffness) != 0)))
        law_coefficients = dict(self.coefficients)
        if "f33" in law_coefficients and not np.any(law_coefficients["f33"]):
            del law_coefficients["f33"]  # the laws skip a spin stiffness of 0.0
        object.__setattr__(self, "_law_coefficients", law_coefficients)
        self._setup_coefficients()

    def _setup_coefficients(self):
        """The factors of the coefficients at the contact point: f_ij = s_ij k_ij(u) N^p (module docstring)."""
        mode, geo = self.coefficient_mode, self.geometry
        if mode not in COEFFICIENT_MODES:
            raise RailhuntError(f"unknown coefficient mode {mode!r}; modes: {', '.join(COEFFICIENT_MODES)}")
        if mode == "absolute" and not (geo.creep is not None and geo.creep_absolute):
            raise RailhuntError(
                f"contact {geo.name}: the coefficients at the contact point need the ellipse and a shear modulus "
                "(--wheel/--rail, or --contact-table with a_*, b_*, c11_* ... and --shear-modulus)"
            )
        vary = mode != "constant" and geo.creep is not None
        object.__setattr__(self, "_vary", vary)
        if not vary:
            return
        nw = np.size(self.iy)
        k0 = geo.creeps(np.zeros(1))[:, 0]  # (8,) at the centred position
        object.__setattr__(self, "_vary", False)
        zero = np.zeros(nw)
        N0 = self._kernel(zero, zero, zero, zero, None, 1.0)[5]  # (2, nw): the normal forces at rest, centred
        object.__setattr__(self, "_vary", True)
        n0 = N0 ** (2.0 / 3.0)
        f = {
            k: np.broadcast_to(np.asarray(self.coefficients.get(k, 0.0), float), (nw,))
            for k in ("f11", "f22", "f23", "f33")
        }
        if mode == "scaled":  # the model's coefficients at rest in the centred position
            s11 = f["f11"] / (k0[0:2, None] * n0)
            s22 = f["f22"] / (k0[2:4, None] * n0)
            s23 = f["f23"] / (k0[4:6, None] * N0)
        else:
            s11 = s22 = s23 = np.ones((2, nw))
        s33 = np.sqrt(f["f33"]) / (k0[6:8, None] * n0)  # f33 = G (ab)^2 c33, c33 held at the centre's
        scales = np.stack([s11, s22, s23, s33])  # (4, 2, nw)
        object.__setattr__(self, "_f33", bool(np.any(f["f33"] != 0)))
        object.__setattr__(self, "_scales", {d: scales.reshape((4, 2) + (1,) * (d - 1) + (nw,)) for d in range(1, 4)})

    def _point_coefficients(self, sk, N):
        """f11, f22, f23, f33 at the contact point and normal forces N; ``sk`` from :meth:`_scaled_rows`."""
        n13 = np.cbrt(np.maximum(N, 0.0))  # a lifted wheel has no ellipse
        f = sk * (n13 * n13)  # f11, f22 ~ N^(2/3); f23 ~ N; sqrt(f33) ~ N^(2/3)
        out = {"f11": f[0], "f22": f[1], "f23": f[2] * n13}
        if self._f33:
            out["f33"] = f[3] * f[3]
        return out

    def _scaled_rows(self, kc, d):
        """The geometry's creep rows times the coefficients' factors: (4, 2, ...) for f11, f22, f23, sqrt(f33)."""
        s = self._scales[d]
        kc = kc.reshape((4, 2) + kc.shape[1:])
        if self._f33:
            return s * kc
        return s[:3] * kc[:3]

    def _evaluate(self, q, qd, eta, v):
        y, psi = q[..., self.iy], q[..., self.ipsi]
        yd, psid = qd[..., self.iy], qd[..., self.ipsi]
        return self._kernel(y, psi, yd, psid, eta[..., self.ieta], v)

    def _kernel(self, y, psi, yd, psid, eta_w, v):
        """The hot path: arrays of shape (2, ..., n_wheelset), row 0 the left wheel, row 1 the right."""
        if not isinstance(v, float):
            v = np.asarray(v, dtype=float)
            if v.ndim:
                v = v[..., None]
        creepages, normal_force, contact_forces = self.formulation
        u = y if eta_w is None else y - eta_w
        g, extra, kc = self.geometry.point(u)  # r_L, r_R, delta_L, delta_R; e_L, e_R, d roll / du; creep rows
        r, d = g[:2], g[2:]
        c, sn = np.cos(d), np.sin(d)
        side = self._side[u.ndim]
        if extra is None:
            e_c, e_o, roll_rate = self.e, self.e, 0.0
        else:
            e_c, roll_rate = extra[:2], extra[2] * yd
            e_o = e_c[::-1].copy()
        # the other wheel's quantities, contiguous (a reversed view would slow every operation on it)
        r_o, c_o, sn_o = r[::-1].copy(), c[::-1].copy(), sn[::-1].copy()
        Q = self._Q2 if u.ndim == 1 else self.Q
        spin = self.yaw_spin if self._spin else 0.0
        xi_x, xi_y, phi = creepages(side, v, yd, psi, psid, roll_rate, r, c, sn, e_c, self.r0, spin)
        opts = self.law_options
        if self.law == "polach" and opts.get("friction_ratio", 1.0) != 1.0:
            opts = {**opts, "speed": float(np.mean(v))}
        law = LAWS[self.law]
        N = self.Q / c  # the first guess: the static load along each normal
        vary = self._vary
        if vary:
            sk = self._scaled_rows(kc, u.ndim)
            coefficients = self._point_coefficients(sk, N)
        else:
            coefficients = self._law_coefficients
        again = vary or self.law != "linear"  # the law depends on N: through the coefficients or the saturation
        if self.law == "polach":  # its N-independent part once; the balance needs only F_y
            opts = {**opts, "creepage": polach_creepage(xi_x, xi_y, phi, opts.get("semi_axes"))}
            first = {**opts, "lateral_only": True}
        else:
            first = opts
        Fx, Fy, Mz = law(xi_x, xi_y, phi, N, mu=self.mu, **coefficients, **(first if again else opts))
        for _ in range(int(self.normal_iterations) if again else 1):
            sF = side * Fy  # the wheels stacked: the other wheel's quantities are the same arrays reversed
            N = normal_force(Q, sF, sF[::-1].copy(), r, r_o, c, sn, c_o, sn_o, e_c, e_o)
            if again:  # the law sees the normal forces it is combined with: |F| <= mu N holds
                if vary:
                    coefficients = self._point_coefficients(sk, N)
                Fx, Fy, Mz = law(xi_x, xi_y, phi, N, mu=self.mu, **coefficients, **opts)
        side_force, yaw_moment = contact_forces(side, N, Fx, Fy, Mz, c, sn, e_c)
        if self.flange == "spring":
            over = np.abs(u) - self.flange_clearance
            flange = -np.sign(u) * self.flange_stiffness * np.maximum(over, 0.0)
            side_force = side_force.copy()
            side_force[0] += np.where(u > 0, flange, 0.0)
            side_force[1] += np.where(u < 0, flange, 0.0)
        yaw = yaw_moment[0] + yaw_moment[1]
        if self._kpsi:
            yaw = yaw - self.yaw_stiffness * psi
        return u, side_force, yaw, Fx, Fy, N, d

    def state_forces(self, x, eta, v):
        """:meth:`forces` at states x = [q, q'] (..., 2n), with one gather of the wheelsets' coordinates.

        ``eta`` None stands for a perfect track (all inputs zero).
        """
        w = x[..., self._xidx]
        w = w.reshape(w.shape[:-1] + (4, self.iy.size))
        eta_w = None if eta is None else eta[..., self.ieta]
        _, side, yaw, *_ = self._kernel(w[..., 0, :], w[..., 1, :], w[..., 2, :], w[..., 3, :], eta_w, v)
        return side[0] + side[1], yaw

    def forces(self, q, qd, eta, v):
        """The generalized forces on the wheelsets' lateral and yaw coordinates, each of shape (..., n_wheelset).

        Parameters
        ----------
        q, qd : numpy.ndarray
            Coordinates and their rates (..., n), SI.
        eta : numpy.ndarray
            Track inputs (..., n_inputs), m.
        v : float or numpy.ndarray
            Speed, m/s (one per leading index, or a scalar).

        Returns
        -------
        lateral, yaw : numpy.ndarray
            Lateral force (N) and yaw moment (N m) of the rails on each wheelset.
        """
        _, side, yaw, *_ = self._evaluate(q, qd, eta, v)
        return side[0] + side[1], yaw

    def contact(self, q, qd, eta, v):
        """Every contact quantity at states ``q``, ``qd`` (..., n) and inputs ``eta`` (..., n_inputs)."""
        u, side, yaw, Fx, Fy, N, d = self._evaluate(q, qd, eta, v)
        return {
            "u": u,
            "lateral": side[0] + side[1],
            "yaw": yaw,
            "Y_left": -side[0],
            "Y_right": -side[1],
            "Fx_left": Fx[0],
            "Fx_right": Fx[1],
            "Fy_left": Fy[0],
            "Fy_right": Fy[1],
            "N_left": N[0],
            "N_right": N[1],
            "delta_left": d[0],
            "delta_right": d[1],
        }

    def generalized(self, q, qd, eta, v) -> np.ndarray:
        """The generalized wheel-rail forces on every coordinate, shape of ``q``."""
        c = self.contact(q, qd, eta, v)
        F = np.zeros(np.shape(q))
        F[..., self.iy] = c["lateral"]
        F[..., self.ipsi] = c["yaw"]
        return F

    def outside_table(self, u) -> bool:
        lo, hi = self.geometry.y_range
        return bool(np.any(u < lo) or np.any(u > hi))
