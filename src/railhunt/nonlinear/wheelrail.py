"""Wheel-rail forces of a vehicle's wheelsets: contact geometry, creep law, and the generated formulation.

The formulation is derived once, symbolically, in ``derivation/wheelrail.py`` and emitted into every
generated module (``wheelrail_creepages``, ``wheelrail_normal_force``, ``wheelrail_forces``,
``contact_parameters``): rigid contact with the wheelset's lift and roll following the geometry (True &
Jensen, 1994; Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics*, 2006), creepages in the contact
plane with the spin of the rolling and (for Kalker's law) of the yaw rate (Shen, Hedrick & Elkins, 1983;
Kalker, 1967/1990), normal forces from the wheelset's vertical and roll equilibrium with the vertical
components of the creep forces. This module takes what the formulation needs as functions of the
relative lateral displacement ``u = y - eta`` from the contact geometry (rolling radii, contact angles and,
from a table that has them, the lateral contact positions and the roll), calls the creep law
(:mod:`railhunt.nonlinear.creep`) between the generated creepages and normal forces, and adds the flange
spring. Wheel 1 ("left") is on the ``+y`` side; contact angles are positive towards each wheel's flange.

The N <-> creep-force coupling: the linear law's forces do not depend on N, so its normal forces are
exact. A saturating law takes ``normal_iterations`` fixed-point steps (default one) from the static load
along each normal, Q / cos delta: the normal forces of the equilibrium with the creep forces of the
previous step, then the law again at those normal forces; the forces are that last pair (N, F), so
|F| <= mu N holds, and the equilibrium is met up to the change of the last step.

Kalker's coefficients at the contact point follow it on a table geometry with the contact ellipse
(``coefficient_mode``, :mod:`railhunt.nonlinear.pointcoefficients`); Polach's spin term keeps its constant
semi-axes. The contact geometry is :mod:`railhunt.nonlinear.contactgeometry` (its names are importable from here).

Conical contact with Kalker's linear law linearises to each model's own linear contact law (the paper's
eq. 10, or Kalker's with the yaw-rate spin): the derivation checks it symbolically for every wheelset.

Flange contact: with a contact table the flange is in the geometry (the contact angle jumps);
``flange="spring"`` adds a linear spring beyond a clearance (both, for either geometry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.contactgeometry import Geometry, conical_geometry, table_geometry
from railhunt.nonlinear.creep import LAWS
from railhunt.nonlinear.creepkernel import compiled
from railhunt.nonlinear.lawcall import law_call
from railhunt.nonlinear.pointcoefficients import (
    COEFFICIENT_MODES,
    contact_coefficients,
    point_coefficients,
    varies,
)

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
_LEFT_AGAIN = np.array([0, 1, 0])  # the wheels left, right, left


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
        nw = np.size(self.iy)
        object.__setattr__(self, "_nw", nw)
        # the wheelsets' y, psi, y', psi' once per wheel (2 rows), and their inputs: (quantity, wheel, wheelset)
        idx = np.concatenate([self.iy, self.ipsi, self.n + self.iy, self.n + self.ipsi])
        object.__setattr__(self, "_xidx", np.tile(idx.reshape(4, 1, nw), (1, 2, 1)).reshape(-1))
        object.__setattr__(self, "_qidx", np.tile(np.stack([self.iy, self.ipsi])[:, None], (1, 2, 1)).reshape(-1))
        object.__setattr__(self, "_eidx", np.tile(np.asarray(self.ieta), 2))
        object.__setattr__(self, "_spin", bool(np.any(np.asarray(self.yaw_spin) != 0)))
        object.__setattr__(self, "_kpsi", bool(np.any(np.asarray(self.yaw_stiffness) != 0)))
        law_coefficients = dict(self.coefficients)
        if "f33" in law_coefficients and not np.any(law_coefficients["f33"]):
            del law_coefficients["f33"]  # the laws skip a spin stiffness of 0.0
        object.__setattr__(self, "_law_coefficients", law_coefficients)
        object.__setattr__(self, "_call", law_call(self.law, self.law_options, self.mu))
        # the generated functions compiled as they are (railhunt.nonlinear.compiled.formulation)
        object.__setattr__(self, "_formulation", compiled().formulation(self.formulation))
        object.__setattr__(self, "_constants_by_shape", {})
        object.__setattr__(self, "_perturbed", [None])  # the last perturbations of state_forces, gathered
        self._setup_coefficients()

    def _setup_coefficients(self):
        """The coefficients at the contact point (:mod:`railhunt.nonlinear.pointcoefficients`), where they vary."""
        vary = varies(self.coefficient_mode, self.geometry)
        object.__setattr__(self, "_vary", False)
        if not vary:
            return
        N0 = self._kernel(np.zeros((4, 2, self._nw)), None, 1.0)[5]  # (2, nw): the normal forces at rest, centred
        point = point_coefficients(self.coefficient_mode, self.geometry, self.coefficients, N0)
        object.__setattr__(self, "_point", point)
        object.__setattr__(self, "_vary", True)

    def _constants(self, shape):
        """The kernel's constant arrays at the shape (2, ..., n_wheelset) of its operands, built once per shape.

        NumPy's operations on these small arrays cost mostly their call, and more when an operand broadcasts or is a
        Python scalar: every constant is given at the operands' own shape.
        """
        const = self._constants_by_shape.get(shape)
        if const is not None:
            return const

        def full(a):
            return np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), shape))

        side = np.array([1.0, -1.0]).reshape((2,) + (1,) * (len(shape) - 1))
        const = {
            "side": full(side),
            "side3": np.concatenate([full(side), full(side)[:1]]),
            "Q": full(self.Q),
            "r0": full(self.r0),
            "spin": full(self.yaw_spin if self._spin else 0.0),
            "e": full(self.e),
            "zero": full(0.0),
            "coefficients": {k: full(c) for k, c in self._law_coefficients.items()},
            "law": self._call.constants(shape),
        }
        if int(np.prod(shape)) <= 4096:  # the integrator's and the linearisation's shapes (not a long trajectory's)
            self._constants_by_shape[shape] = const
        return const

    def _gather(self, x, idx, k):
        """``x[..., idx]`` as (k, 2, ..., n_wheelset): each wheelset's quantities once per wheel."""
        w = x[..., idx]
        if w.ndim == 1:
            return w.reshape(k, 2, self._nw)
        lead = w.ndim - 1
        w = w.reshape(w.shape[:-1] + (k, 2, self._nw))
        return np.ascontiguousarray(w.transpose((lead, lead + 1, *range(lead), lead + 2)))

    def _evaluate(self, q, qd, eta, v):
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        w = np.concatenate([self._gather(q, self._qidx, 2), self._gather(qd, self._qidx, 2)])
        return self._kernel(w, self._gather(np.asarray(eta, dtype=float), self._eidx, 1)[0], v)

    def _kernel(self, w, eta_w, v):
        """The hot path: ``w`` (4, 2, ..., n_wheelset) the wheelsets' y, psi, y', psi' once per wheel (row 0 the left
        wheel, row 1 the right), ``eta_w`` (2, ..., n_wheelset) their inputs or None."""
        if not isinstance(v, float):
            v = np.asarray(v, dtype=float)
            if v.ndim:
                v = v[..., None]
        creepages, normal_force, contact_forces = self._formulation
        y, psi, yd, psid = w
        if eta_w is None:
            u2 = y
        else:  # inputs that broadcast against a batch of states (one track for every row)
            u2 = y - (
                eta_w if eta_w.ndim == y.ndim else eta_w.reshape((2,) + (1,) * (y.ndim - eta_w.ndim) + eta_w.shape[1:])
            )
        u = u2[0]
        k = self._constants(u2.shape)
        # r_L, r_R, r_L; delta_L, delta_R, delta_L; e_L, e_R, e_L, d roll / du twice; creep rows: the own wheel's
        # quantities rows 0-1, the other wheel's rows 1-2 (contiguous slices, no copies)
        g, extra, kc, c3, s3 = self.geometry.wheels_trig(u)  # and cos, sin of delta_L, delta_R, delta_L
        r, c, sn = g[:2], c3[:2], s3[:2]
        if extra is None:
            e_c = e_o = k["e"]
            roll_rate = k["zero"]
        else:
            e_c, e_o, roll_rate = extra[:2], extra[1:3], extra[3:] * yd
        Q = k["Q"]
        xi_x, xi_y, phi = creepages(k["side"], v, yd, psi, psid, roll_rate, r, c, sn, e_c, k["r0"], k["spin"])
        call, lc = self._call, k["law"]  # the law with its options bound (railhunt.nonlinear.lawcall)
        N = Q / c  # the first guess: the static load along each normal
        vary = self._vary
        if vary:
            coefficients = self._point.bind(self._point.rows(kc, u.ndim))  # (the law takes them at its N)
        else:
            coefficients = k["coefficients"]
        again = vary or self.law != "linear"  # the law depends on N: through the coefficients or the saturation
        prepared = call.prepare(xi_x, xi_y, phi, lc, v, coefficients)  # (the operands, Polach's N-free part: once)
        Fx, Fy, Mz = call(xi_x, xi_y, phi, N, coefficients, lc, prepared, again)  # again: the balance needs F_y only
        side3 = k["side3"]
        for _ in range(int(self.normal_iterations) if again else 1):
            sF = side3 * Fy.take(_LEFT_AGAIN, axis=0)  # side times F_y of the left, right, left wheel
            N = normal_force(Q, sF[:2], sF[1:], r, g[1:3], c, sn, c3[1:], s3[1:], e_c, e_o)
            if again:  # the law sees the normal forces it is combined with: |F| <= mu N holds
                Fx, Fy, Mz = call(xi_x, xi_y, phi, N, coefficients, lc, prepared, False)
        side_force, yaw_moment = contact_forces(k["side"], N, Fx, Fy, Mz, c, sn, e_c)
        if self.flange == "spring":
            over = np.abs(u) - self.flange_clearance
            flange = -np.sign(u) * self.flange_stiffness * np.maximum(over, 0.0)
            side_force = side_force.copy()
            side_force[0] += np.where(u > 0, flange, 0.0)
            side_force[1] += np.where(u < 0, flange, 0.0)
        # the generalized forces stacked, (2, ..., n_wheelset): lateral force and yaw moment on each wheelset
        F = np.empty(side_force.shape)
        np.add(side_force[0], side_force[1], out=F[0])
        np.add(yaw_moment[0], yaw_moment[1], out=F[1])
        if self._kpsi:
            F[1] -= self.yaw_stiffness * psi[0]
        return u, side_force, F, Fx, Fy, N, g[3:5]

    def state_forces(self, x, eta, v, perturbations=None):
        """:meth:`forces` at states x = [q, q'] (..., 2n), with one gather of the wheelsets' coordinates, stacked.

        ``eta`` None stands for a perfect track (all inputs zero). With ``perturbations`` D (rows, 2n) and one state
        x, the forces at the states x + D[i] (as those states give them; the sums formed on the gathered entries
        only). Returns one array (2, ..., n_wheelset): the lateral forces (N) and the yaw moments (N m) on the
        wheelsets (``lateral, yaw = wr.state_forces(...)``).
        """
        eta_w = None if eta is None else self._gather(eta, self._eidx, 1)[0]
        w = self._gather(x, self._xidx, 4)
        if perturbations is not None:
            last = self._perturbed[0]  # (D, D gathered (4, 2, rows, n_wheelset)), replaced as one pair
            if last is None or last[0] is not perturbations:
                last = (perturbations, self._gather(perturbations, self._xidx, 4))
                self._perturbed[0] = last
            w = w[:, :, None, :] + last[1]
        return self._kernel(w, eta_w, v)[2]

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
        lateral, yaw = self._evaluate(q, qd, eta, v)[2]
        return lateral, yaw

    def contact(self, q, qd, eta, v):
        """Every contact quantity at states ``q``, ``qd`` (..., n) and inputs ``eta`` (..., n_inputs)."""
        u, side, (lateral, yaw), Fx, Fy, N, d = self._evaluate(q, qd, eta, v)
        return {
            "u": u,
            "lateral": lateral,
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
