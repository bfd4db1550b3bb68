"""Wheel-rail forces of a vehicle's wheelsets: contact geometry, creepages, normal forces, flange.

For each wheelset (lateral ``y``, yaw ``psi``, on the track alignment ``eta``) at speed ``v``,
with ``u = y - eta`` its displacement relative to the track and wheel 1 ("left") on the ``+y``
side, the creepages of the paper's eq. (3), written for any contact geometry, are

    xi_x,L = -(r_L - r0)/r0 - e psi'/v,   xi_x,R = -(r_R - r0)/r0 + e psi'/v,
    xi_y,i = (y'/v - psi) / cos delta_i,  phi_L = -sin(delta_L)/r0,  phi_R = +sin(delta_R)/r0

(the spin is the wheelset's angular velocity v/r0 about the contact normal; the yaw-rate spin and
the track's curvature are left out, as in the paper). ``delta_i`` is the contact angle of wheel i,
positive when the contact plane tilts towards that wheel's flange. The normal forces carry the
static wheel load, ``N_i = Q / cos delta_i``, so their lateral resultant is the gravitational
force ``-Q (tan delta_L - tan delta_R)`` (eq. 5 of the paper, C = c_g y when linear). The creep law
gives the tangential forces (:mod:`railhunt.nonlinear.creep`); their lateral components
``F_y,i cos delta_i``, the yaw moment of the longitudinal forces at ``+-e`` and the spin moments
make the generalized forces on ``y`` and ``psi``. Conical contact with Kalker's linear law gives
back exactly the paper's eq. (10).

Flange contact: with a contact table the flange is in the geometry (the contact angle jumps);
``flange="spring"`` adds a linear spring beyond a clearance (both, for either geometry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.creep import LAWS

__all__ = ["Geometry", "conical_geometry", "table_geometry", "WheelRail", "wheelset_list", "FLANGE_MODES"]

FLANGE_MODES = ("geometry", "spring", "off")


@dataclass(frozen=True, eq=False)
class Geometry:
    """Rigid contact geometry against the relative lateral displacement u (m).

    ``columns`` holds, on the grid ``y``, the rolling radii and contact angles of both wheels
    (left = the +y side); ``conical`` geometries are evaluated in closed form instead.
    """

    name: str
    r0: float
    y: np.ndarray | None = None
    columns: np.ndarray | None = None  # (4, n): r_left, r_right, delta_left, delta_right
    gamma: float = 0.0
    angle_slope: float = 0.0  # d tan(delta_L)/du of the conical geometry

    def __post_init__(self):
        uniform = False
        if self.y is not None:
            d = np.diff(self.y)
            uniform = bool(np.allclose(d, d[0], rtol=1e-9, atol=0))
            c = np.asarray(self.columns, dtype=float)
            object.__setattr__(self, "_slopes", np.diff(c, axis=1))  # per grid interval
            object.__setattr__(self, "_inv_h", (self.y.size - 1) / (self.y[-1] - self.y[0]))
        object.__setattr__(self, "uniform", uniform)

    def __call__(self, u):
        """(r_left, r_right, delta_left, delta_right) at u, as one array (4, *u.shape).

        Beyond a table's range, its end values. One interpolation serves all four columns.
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
        y = self.y
        m = y.size - 1
        if self.uniform:
            x = np.minimum(np.maximum((u - y[0]) * self._inv_h, 0.0), float(m))
            k = np.minimum(x.astype(np.intp), m - 1)
            w = x - k
        else:
            k = np.clip(np.searchsorted(y, u) - 1, 0, m - 1)
            w = np.clip((u - y[k]) / (y[k + 1] - y[k]), 0.0, 1.0)
        return self.columns[:, k] + self._slopes[:, k] * w

    @property
    def y_range(self) -> tuple[float, float]:
        return (-math.inf, math.inf) if self.y is None else (float(self.y[0]), float(self.y[-1]))


def conical_geometry(gamma: float, r0: float, angle_slope: float) -> Geometry:
    """Conical wheels: r = r0 +- gamma u and tan(delta_L) = -tan(delta_R) = angle_slope u (linear).

    With ``angle_slope = c_g / (2 Q)`` the gravitational force is ``-c_g u``, as in the paper's eq. (5).

    Parameters
    ----------
    gamma : float
        Equivalent conicity (dimensionless).
    r0 : float
        Centred rolling radius, m.
    angle_slope : float
        d tan(delta) / du, 1/m.

    Returns
    -------
    Geometry
        The conical contact geometry.
    """
    return Geometry(name="conical", r0=float(r0), gamma=float(gamma), angle_slope=float(angle_slope))


def table_geometry(table, r0: float | None = None, name: str = "table") -> Geometry:
    """A geometry from a contact table (``railhunt.contact.ContactTable`` or anything with its arrays).

    Reads ``y``, ``rolling_radius_left/right`` and ``contact_angle_left/right`` (SI; left wheel on
    the +y side, angles positive towards each wheel's flange). ``r0`` defaults to the mean rolling
    radius at y = 0.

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
    return Geometry(name=name, r0=float(r0), y=y, columns=cols)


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
    its input; ``Q``, ``e``, ``r0`` per wheelset (wheel load N, half gauge m, nominal radius m).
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

    def __post_init__(self):
        if self.law not in LAWS:
            raise RailhuntError(f"unknown creep law {self.law!r}; laws: {', '.join(LAWS)}")
        if self.flange not in FLANGE_MODES:
            raise RailhuntError(f"unknown flange mode {self.flange!r}; modes: {', '.join(FLANGE_MODES)}")
        if not (self.mu > 0 and math.isfinite(self.mu)):
            raise RailhuntError(f"friction coefficient must be positive, got {self.mu!r}")

    def _evaluate(self, q, qd, eta, v):
        """The hot path: arrays of shape (2, ..., n_wheelset), row 0 the left wheel, row 1 the right."""
        y, psi = q[..., self.iy], q[..., self.ipsi]
        yd, psid = qd[..., self.iy], qd[..., self.ipsi]
        v = np.asarray(v, dtype=float)
        if v.ndim:
            v = v[..., None]
        rv = 1.0 / v
        u = y - eta[..., self.ieta]
        g = self.geometry(u)  # r_L, r_R, delta_L, delta_R
        d = g[2:]
        c = np.cos(d)
        s = np.sin(d)
        inv_r0 = 1.0 / self.r0
        xi_x = (self.r0 - g[:2]) * inv_r0
        ep = (self.e * rv) * psid
        xi_x[0] -= ep
        xi_x[1] += ep
        phi = s * inv_r0
        np.negative(phi[0], out=phi[0])
        N = self.Q / c
        opts = self.law_options
        if self.law == "polach" and opts.get("friction_ratio", 1.0) != 1.0:
            opts = {**opts, "speed": float(np.mean(v))}
        Fx, Fy, Mz = LAWS[self.law](xi_x, (yd * rv - psi) / c, phi, N, mu=self.mu, **self.coefficients, **opts)
        # lateral forces of the rails on each wheel: creep, and the normal force -Q tan(delta_L), +Q tan(delta_R)
        side = Fy * c
        t = s / c
        side[0] -= self.Q * t[0]
        side[1] += self.Q * t[1]
        if self.flange == "spring":
            over = np.abs(u) - self.flange_clearance
            flange = -np.sign(u) * self.flange_stiffness * np.maximum(over, 0.0)
            side[0] += np.where(u > 0, flange, 0.0)
            side[1] += np.where(u < 0, flange, 0.0)
        Mc = Mz * c
        yaw = self.e * (Fx[1] - Fx[0]) + Mc[0] + Mc[1]
        return u, side, yaw, Fx, Fy, N, d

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
