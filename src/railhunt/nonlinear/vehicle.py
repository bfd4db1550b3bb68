"""The nonlinear vehicle: the generated model's inertia, suspension and other forces plus the wheel-rail forces.

    M q'' + sum_k v^k C_S,k q' + sum_k v^k K_S,k q = F_wr(q, q', eta, v)

The suspension part (``C_D``, ``K_V`` at v^0, and any other power of v such as the gyroscopic couples
of a spinning wheelset, ``speed_terms``) is the model's linear system less the linearisation of its
contact law; the derivation checks symbolically that each wheelset's linear contact law is the
linearisation of the generated wheel-rail formulation (``derivation/wheelrail.py``), so the split is
exact and a model with any force besides the contact keeps it. The contact parameters are the model's
by metadata (the generated ``contact_parameters``): no parameter is looked up by name.

The state is the linear system's, ``x = [q, q', z]`` (:attr:`Vehicle.n_states` = 2n + n_z), z the massless
first-order coordinates (e.g. the node between a yaw damper and its series spring; none for most
models). The non-contact part is put in state form by :class:`~railhunt.model.system.LinearSystem` (the
one assembler of A(v) = sum_k v^k A_k), with the generalized forces as its inputs: the wheel-rail forces,
which act on the wheelsets' q only, enter q'' through M^-1; z' = C_zz^-1 (-K_zq q - C_zq q' - K_zz z)
carries no contact force.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.model.system import LinearSystem
from railhunt.model.system import state_matrix as sum_of_terms
from railhunt.nonlinear.wheelrail import (
    WheelRail,
    conical_geometry,
    contact_coefficients,
    table_geometry,
    wheelset_list,
)

__all__ = [
    "Vehicle",
    "vehicle",
    "suspension_matrices",
    "wheelset_parameters",
    "contact_linearisation",
    "check_linearisation",
]


def suspension_matrices(model, params):
    """M, C_D, K_V of ``model`` at ``params``: the v^0 damping and stiffness of every force but the contact.

    Parameters
    ----------
    model : Model
        The vehicle model.
    params : Parameters
        Its parameter values.

    Returns
    -------
    M, C_D, K_V : numpy.ndarray
        Mass matrix (n, n; kg, kg m^2), damping matrix (N s/m, ...) and stiffness matrix (N/m, ...) without
        the contact terms, over the generalized coordinates [q, z] (n + n_z; for coach17, the Hessians
        of D and V).
    """
    M, terms = _noncontact(model, params)
    C, K = terms.get(0, (None, None))
    return M, C, K


def wheelset_parameters(model, params) -> dict[str, np.ndarray]:
    """Each wheelset's contact parameters by role (the generated ``contact_parameters``), one value per wheelset.

    A module generated before the wheelset metadata named its law's parameters falls back to the
    parameter names of the paper's law (``chi``, ``chis``, ``gamma``, ``cg``), or Kalker's
    (``f11`` ... ``kgpsi``), as before.

    Parameters
    ----------
    model : Model
        The vehicle model.
    params : Parameters
        Its parameter values.

    Returns
    -------
    dict
        Role (``wheel_load``, ``half_gauge``, ``rolling_radius``, ``conicity``, ``f11``, ``f22``,
        ``f23``, ``f33``, ``lateral_stiffness``, ``yaw_stiffness``, ``yaw_spin``, ``angle_slope``) ->
        array over the wheelsets (SI).
    """
    fn = getattr(model.module, "contact_parameters", None)
    if fn is not None:
        try:
            return {k: np.asarray(x, dtype=float) for k, x in fn(params).items()}
        except KeyError as exc:
            raise RailhuntError(f"model {model.name!r}: its wheelset metadata names unknown parameter {exc}") from None
    ws = wheelset_list(model)

    def val(name):
        if name not in params:
            raise RailhuntError(f"model {model.name!r}: no wheelset metadata and no parameter {name!r} (regenerate it)")
        return float(params[name])

    Q = np.array([val(w["wheel_load"]) for w in ws])
    e = np.array([val(w["half_gauge"]) for w in ws])
    r0 = np.array([val(w["rolling_radius"]) for w in ws])
    one = np.ones(len(ws))
    if "chi" in params:
        chis = val("chis") if "chis" in params else 0.0
        f = {"f11": val("chi") * Q, "f22": val("chi") * Q, "f23": chis * Q * r0, "f33": 0 * one}
        k, kpsi, spin = val("cg") * (1 - chis) * one, 0 * one, 0 * one
    else:
        f = {n: val(n) * one if n in params else 0 * one for n in ("f11", "f22", "f23", "f33")}
        k, kpsi, spin = val("kgy") * one, val("kgpsi") * one, one
    out = {"wheel_load": Q, "half_gauge": e, "rolling_radius": r0, "conicity": val("gamma") * one, **f}
    out.update(lateral_stiffness=k, yaw_stiffness=kpsi, yaw_spin=spin, angle_slope=k / (2 * (Q - f["f23"] / r0)))
    return out


def _formulation(model):
    mod = model.module
    names = ("wheelrail_creepages", "wheelrail_normal_force", "wheelrail_forces")
    fns = tuple(getattr(mod, n, None) for n in names)
    if any(f is None for f in fns):
        import railhunt.generated.coach17 as reference  # the formulation is the same in every generated module

        fns = tuple(getattr(reference, n) for n in names)
    return fns


def _wheelrail(model, params, ws, cp, geometry, **kwargs) -> WheelRail:
    return WheelRail(
        n=len(model.coordinates),  # the second-order coordinates q (Model.coordinates has no z)
        names=tuple(w.get("name", w["lateral"]) for w in ws),
        iy=np.array([model.coordinates.index(w["lateral"]) for w in ws]),
        ipsi=np.array([model.coordinates.index(w["yaw"]) for w in ws]),
        ieta=np.array([model.inputs.index(w["input"]) for w in ws]),
        Q=cp["wheel_load"],
        e=cp["half_gauge"],
        r0=cp["rolling_radius"],
        geometry=geometry,
        yaw_spin=cp["yaw_spin"],
        yaw_stiffness=cp["yaw_stiffness"],
        formulation=_formulation(model),
        **kwargs,
    )


def _conical(cp):
    return conical_geometry(cp["conicity"], cp["rolling_radius"], cp["angle_slope"])


def _coefficients(cp):
    return {k: cp[k] for k in ("f11", "f22", "f23", "f33")}


def contact_linearisation(model, params, h: float = 1e-6):
    """The linear contact forces of ``model``: C_c (at 1/v), K_c and B_c with F_wr = -C_c q'/v - K_c q + B_c eta.

    Central differences of the wheel-rail forces (conical geometry, Kalker's linear law, the model's
    coefficients) at the centred position: exact in the rates and the yaw (the forces are linear in
    them there), to O(h^2) in the displacements.

    Parameters
    ----------
    model, params :
        A :class:`~railhunt.model.Model` and its parameters.
    h : float, optional
        Step of the lateral displacements, m (yaw the same in rad, rates the same per second).

    Returns
    -------
    C_c, K_c, B_c : numpy.ndarray
        (n, n), (n, n) and (n, n_inputs), SI.
    """
    ws = wheelset_list(model)
    cp = wheelset_parameters(model, params)
    wr = _wheelrail(model, params, ws, cp, _conical(cp), coefficients=_coefficients(cp), flange="off")
    n, m = wr.n, len(model.inputs)
    C, K, B = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, m))
    k = np.arange(len(ws))
    for target, cols, is_rate in ((K, (wr.iy, wr.ipsi), False), (C, (wr.iy, wr.ipsi), True)):
        for idx in cols:
            q = np.zeros((2, n))
            qd = np.zeros((2, n))
            (qd if is_rate else q)[0, idx] = h
            (qd if is_rate else q)[1, idx] = -h
            lat, yaw = wr.forces(q, qd, np.zeros((2, m)), 1.0)
            target[wr.iy, idx] = -(lat[0] - lat[1]) / (2 * h)
            target[wr.ipsi, idx] = -(yaw[0] - yaw[1]) / (2 * h)
    eta = np.zeros((2, m))
    eta[0, wr.ieta] = h
    eta[1, wr.ieta] = -h
    lat, yaw = wr.forces(np.zeros((2, n)), np.zeros((2, n)), eta, 1.0)
    B[wr.iy, wr.ieta[k]] = (lat[0] - lat[1]) / (2 * h)
    B[wr.ipsi, wr.ieta[k]] = (yaw[0] - yaw[1]) / (2 * h)
    return C, K, B


def _suspension(model, params):
    """The generated nonlinear suspension laws of ``model`` as (q, qd) -> forces, or None when it has none."""
    module = model.module
    if not getattr(module, "SUSPENSION_LAWS", ()):
        return None
    return functools.partial(module.suspension_forces, params)


def _noncontact(model, params):
    """M and {k: (C_k, K_k)} of every force but the contact (the model's linear system less its contact law).

    C_k and K_k are over the generalized coordinates [q, z]; the contact acts on q alone.
    """
    system = model.system(params)
    n = system.n
    Cq, Kq, _ = contact_linearisation(model, params)
    size = n + len(system.first_order)
    Cc, Kc = np.zeros((size, size)), np.zeros((size, size))
    Cc[:n, :n], Kc[:n, :n] = Cq, Kq
    C_terms = {k: np.array(c, dtype=float) for k, c in system.C_terms.items()}
    K_terms = {k: np.array(c, dtype=float) for k, c in system.K_terms.items()}
    C_terms[-1] = C_terms.get(-1, np.zeros_like(Cc)) - Cc
    K_terms[0] = K_terms.get(0, np.zeros_like(Kc)) - Kc
    # what is left of the creep damping and contact stiffness is round-off (the derivation checks the split)
    for terms, c in ((C_terms, Cc), (K_terms, Kc)):
        for k in list(terms):
            scale = max(float(np.abs(c).max()), 1.0)
            terms[k][np.abs(terms[k]) < 1e-9 * scale] = 0.0
    powers = sorted(set(C_terms) | set(K_terms) | {0})
    zero = np.zeros_like(Cc)
    out = {k: (C_terms.get(k, zero), K_terms.get(k, zero)) for k in powers}
    out = {k: ck for k, ck in out.items() if k == 0 or np.any(ck[0]) or np.any(ck[1])}
    return np.asarray(system.M, dtype=float), out


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A vehicle ready to integrate: x = [q, q', z], x' = f(t, x) with the wheel-rail forces.

    Attributes
    ----------
    model : Model
        The generated model.
    params : Parameters
        Its parameter set.
    M : numpy.ndarray
        Mass matrix of the second-order coordinates q, (n, n), kg and kg m**2.
    C_D : numpy.ndarray
        Damping matrix of the suspension (the contact's creep damping left out), over the generalized
        coordinates [q, z], (n + n_z, n + n_z), SI.
    K_V : numpy.ndarray
        Stiffness matrix of the suspension (the contact's stiffness left out), as ``C_D``, SI.
    wheelrail : WheelRail
        The wheel-rail forces of every wheelset.
    positions : numpy.ndarray
        Position of each track input ahead of the vehicle's centre, m.
    speed_terms : dict or None
        k -> (C_k, K_k): the non-contact forces at v**k, k != 0 (e.g. gyroscopic terms).
    suspension : callable or None
        (q, qd) -> the generalized forces of the nonlinear suspension laws beyond their linear
        elements (the generated ``suspension_forces``), or None.
    """

    model: object
    params: object
    M: np.ndarray
    C_D: np.ndarray
    K_V: np.ndarray
    wheelrail: WheelRail
    positions: np.ndarray  # input positions, m ahead of the body centre
    speed_terms: dict | None = None  # k -> (C_k, K_k) of the non-contact forces at v**k, k != 0
    suspension: object = None  # (q, qd) -> generalized forces of the nonlinear suspension laws (generated)

    @property
    def n(self) -> int:
        """Number of second-order coordinates q."""
        return self.M.shape[0]

    @property
    def first_order(self) -> tuple[str, ...]:
        """The massless coordinates z (first-order states), last in the state."""
        return tuple(getattr(self.model, "first_order", ()))

    @property
    def n_states(self) -> int:
        """Size of the state x = [q, q', z]: 2 n + n_z."""
        return self._S

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states: the coordinates, their rates (``name_dot``), the massless coordinates."""
        coords = tuple(self.model.coordinates)
        return (*coords, *(f"{c}_dot" for c in coords), *self.first_order)

    def __post_init__(self):
        n, nz = self.n, len(self.first_order)
        N = n + nz
        wr = self.wheelrail
        C = {0: np.asarray(self.C_D, dtype=float)}
        K = {0: np.asarray(self.K_V, dtype=float)}
        for k, (Ck, Kk) in (self.speed_terms or {}).items():
            C[int(k)], K[int(k)] = np.asarray(Ck, dtype=float), np.asarray(Kk, dtype=float)
        if C[0].shape != (N, N):
            raise RailhuntError(
                f"model {self.model.name!r}: suspension matrices of {C[0].shape}, expected {(N, N)} ([q, z])"
            )
        # the state form of the non-contact forces, with the generalized forces on [q, z] as its inputs:
        # x' = A(v) x + P F (railhunt's one state-form assembler, which factorises M and C_zz once, here)
        names = (*self.model.coordinates, *self.first_order)
        form = LinearSystem(
            M=np.asarray(self.M, dtype=float),
            C0=C[0],
            C1=np.zeros((N, N)),
            K=K[0],
            B=np.eye(N),
            K_V=K[0],
            coordinates=names,
            inputs=names,
            model=self.model.name,
            C_terms=C,
            K_terms=K,
            first_order=self.first_order,
        )
        terms = {k: np.ascontiguousarray(a) for k, a in form.A_terms.items()}
        P = np.ascontiguousarray(form.G[n:])  # (n + n_z of the rows below the identity block, N)
        object.__setattr__(self, "_n", n)
        object.__setattr__(self, "_S", 2 * n + nz)
        object.__setattr__(self, "_terms", terms)
        object.__setattr__(self, "_P", P)
        object.__setattr__(self, "_P_y", np.ascontiguousarray(P[:, wr.iy]))
        object.__setattr__(self, "_P_psi", np.ascontiguousarray(P[:, wr.ipsi]))
        object.__setattr__(self, "_A_v", [None, None])  # the last speed and its A(v): summed once per speed
        object.__setattr__(self, "_Acols_v", [None])  # the last speed and A(v) in the wheel-rail columns
        object.__setattr__(self, "_steps", [None, None])  # the last (v, h) and the linearisation's steps there
        # the columns of x the wheel-rail forces depend on: wheelset k's y, psi, y', psi'
        # (variable j of wheelset k at j * n_wheelset + k)
        cols = np.concatenate([wr.iy, wr.ipsi, n + wr.iy, n + wr.ipsi])
        object.__setattr__(self, "_jac_cols", cols)
        # their entries in the rows below the identity block, as indices of the flattened Jacobian
        object.__setattr__(self, "_jac_flat", (np.arange(n, 2 * n + nz)[:, None] * (2 * n + nz) + cols).ravel())
        nw = wr.iy.size
        object.__setattr__(self, "_P_y4", np.ascontiguousarray(np.tile(P[:, wr.iy], 4)))
        object.__setattr__(self, "_P_psi4", np.ascontiguousarray(np.tile(P[:, wr.ipsi], 4)))
        object.__setattr__(self, "_nw", nw)
        if nz and self.suspension is not None:
            raise RailhuntError(
                f"model {self.model.name!r}: nonlinear suspension laws beside first-order states "
                f"({', '.join(self.first_order)}) are not supported (the laws' rates would need z')"
            )

    def state_matrix(self, v) -> np.ndarray:
        """A(v) of the non-contact forces, (n_states, n_states): the v**k terms summed once per speed."""
        terms = self._terms
        if len(terms) == 1:
            return terms[0]
        cache = self._A_v
        v = float(v)
        if cache[0] != v:
            cache[1] = sum_of_terms(terms, v)
            cache[0] = v
        return cache[1]

    def _A_cols(self, v: float, A: np.ndarray) -> np.ndarray:
        """A(v)'s entries in the Jacobian's wheel-rail columns (flattened as ``_jac_flat``), once per speed."""
        last = self._Acols_v[0]  # (v, the entries), replaced as one pair
        if last is None or last[0] != v:
            last = (v, A.reshape(-1)[self._jac_flat])
            self._Acols_v[0] = last
        return last[1]

    def _perturbations(self, v: float, h: float):
        """The linearisation's perturbations of x (5, n_states), the same with a row of zeros (6, n_states) and its
        steps per column, cached per (v, h).

        The steps: h in the lateral displacements, 0.1 h in the yaws, h v and 0.1 h v in their rates.
        """
        cache = self._steps
        if cache[0] != (v, h):
            wr, n = self.wheelrail, self._n
            steps = np.array([h, 0.1 * h, h * v, 0.1 * h * v])
            D = np.zeros((5, self._S))
            D[1, wr.iy], D[2, wr.ipsi], D[3, n + wr.iy], D[4, n + wr.ipsi] = steps
            cache[1] = (D, np.vstack([D, np.zeros(self._S)]), steps[:, None])
            cache[0] = (v, h)
        return cache[1]

    def _generalized(self, F):
        """The wheel-rail forces (..., n) on [q, z] (..., n + n_z)."""
        nz = self._S - 2 * self._n
        if not nz:
            return F
        return np.concatenate([F, np.zeros(F.shape[:-1] + (nz,))], axis=-1)

    def accelerations(self, q, qd, eta, v, z=None) -> np.ndarray:
        """q'' at states q, qd (..., n), massless coordinates z (..., n_z), inputs eta (..., n_inputs), speed v."""
        n, S = self._n, self._S
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        if z is None:
            if S != 2 * n:
                raise RailhuntError(f"model {self.model.name!r}: its accelerations need the first-order states z")
            z = np.zeros(q.shape[:-1] + (0,))
        F = self._generalized(self.wheelrail.generalized(q, qd, eta, v))
        if self.suspension is not None:  # the nonlinear suspension laws (derivation/suspension.py)
            F = F + self.suspension(q, qd)
        x = np.concatenate([q, qd, np.asarray(z, dtype=float)], axis=-1)
        w = np.asarray(v, dtype=float)[..., None]
        out = np.einsum("ij,...j->...i", self._P[:n], F)
        for k, A in self._terms.items():
            out = out + (w**k if k else 1.0) * np.einsum("ij,...j->...i", A[n : 2 * n], x)
        return out

    def rhs(self, x, eta, v) -> np.ndarray:
        """x' for one state x = [q, q', z] (fast path of the integrator); ``eta`` None is a perfect track."""
        n = self._n
        F = self.wheelrail.state_forces(x, eta, v)  # (2, nw): lateral forces, yaw moments
        out = np.empty(self._S)
        out[:n] = x[n : 2 * n]
        # three products, summed in this order: one product with [A(v), P_y, P_psi] is 2e-16 apart, and
        # that moves the S1002/60E1 quasi-periodic hunting (its amplitude at the walk's lowest speed)
        out[n:] = self.state_matrix(v)[n:] @ x + self._P_y @ F[0] + self._P_psi @ F[1]
        if self.suspension is not None:  # the nonlinear suspension laws (derivation/suspension.py)
            out[n:] += self._P @ self.suspension(x[:n], x[n : 2 * n])
        return out

    def jacobian(self, x, eta, v, h: float = 1e-7) -> np.ndarray:
        """d x'/d x: the linear part exactly, the wheel-rail part by finite differences per wheelset.

        Each wheelset's forces depend only on its own y, psi, y', psi' (and its input), so four
        perturbations of all wheelsets at once give every nonzero entry; the four and the base state
        are evaluated in one vectorised call.
        """
        return self.linearise(x, eta, v, h=h)[1]

    def linearise(self, x, eta, v, *, h: float = 1e-7, later=None):
        """x', d x'/d x and (with ``later``) d x'/dt, in one vectorised force evaluation.

        Parameters
        ----------
        x : numpy.ndarray
            State [q, q', z] (n_states,), SI.
        eta : numpy.ndarray or None
            Track inputs (n_inputs,), m; None for a perfect track.
        v : float
            Speed, m/s.
        h : float, optional
            Finite-difference step of the lateral displacements, m (yaw 0.1 h rad, rates times v).
        later : (float, numpy.ndarray or None, float), optional
            ``(dt, eta2, v2)``: inputs and speed at t + dt; the time derivative of the wheel-rail forces
            at fixed state (track inputs, a speed ramp) is then their forward difference.

        Returns
        -------
        f : numpy.ndarray
            x' (n_states,).
        J : numpy.ndarray
            d x'/d x (n_states, n_states): the suspension part exact, the wheel-rail part by one-sided
            differences.
        f_t : numpy.ndarray or None
            d x'/dt at fixed state (None without ``later``).
        """
        n, S = self._n, self._S
        wr = self.wheelrail
        v = float(v)
        D, D6, steps = self._perturbations(v, float(h))
        # the states x + D: x, y + h, psi + 0.1 h, y' + h v, psi' + 0.1 h v (and x again at t + dt, with later)
        if later is None:
            E, V = eta, v
        else:
            D = D6
            E = None  # a perfect track
            if eta is not None:
                E = np.repeat(np.asarray(eta, dtype=float)[None, :], 6, axis=0)
                E[5] = later[1]
            V = np.full(6, float(v))
            V[5] = later[2]
        F = wr.state_forces(x, E, V, perturbations=D)  # (2, rows, nw): lateral forces, yaw moments
        lat, yaw = F
        # d x'/d (variable j of wheelset k) = P [e_y(k) d lat_k + e_psi(k) d yaw_k], j * nw + k as in _jac_cols
        dF = (F[:, 1:5] - F[:, :1]) / steps
        A = self.state_matrix(v)
        J = A.copy()
        J.reshape(-1)[self._jac_flat] = self._A_cols(v, A) + (
            self._P_y4 * dF[0].reshape(-1) + self._P_psi4 * dF[1].reshape(-1)
        ).reshape(-1)
        f0 = np.empty(S)
        f0[:n] = x[n : 2 * n]
        f0[n:] = A[n:] @ x + self._P_y @ F[0, 0] + self._P_psi @ F[1, 0]  # as rhs forms it, bit for bit
        if self.suspension is not None:  # the nonlinear suspension laws, their Jacobian by forward differences
            Xs = x + np.vstack([np.zeros(S), h * np.eye(S)])
            Fs = self.suspension(Xs[:, :n], Xs[:, n : 2 * n])
            f0[n:] += self._P @ Fs[0]
            J[n:] += self._P @ ((Fs[1:] - Fs[0]) / h).T
        ft = None
        if later is not None:
            ft = np.zeros(S)
            ft[n:] = (self._P_y @ (lat[5] - lat[0]) + self._P_psi @ (yaw[5] - yaw[0])) / later[0]
        return f0, J, ft


def _polach_semi_axes(creep, contact, cp, law_options):
    """``law_options`` with Polach's ``semi_axes`` from the centred Hertz ellipse of a profile table, unless given.

    Only where the table gives finite profile curvatures with a Hertz ellipse at the centre (a conical table's
    NaN curvatures, or a conformal centred contact, have none: the spin is then lateral creepage)."""
    options = dict(law_options or {})
    if creep != "polach" or "semi_axes" in options or not hasattr(contact, "curvature_wheel_left"):
        return options
    from railhunt.contact.linear import centred_contact

    try:
        hz, _ = centred_contact(contact, float(cp["wheel_load"][0]))
    except RailhuntError:  # no Hertz ellipse at the centre (conformal, or no curvatures)
        return options
    if np.isfinite(hz.a) and np.isfinite(hz.b) and hz.a > 0 and hz.b > 0:
        options["semi_axes"] = (hz.a, hz.b)
    return options


def vehicle(
    model,
    params,
    *,
    contact="conical",
    contact_table=None,
    shear_modulus: float | None = None,
    creep: str = "linear",
    friction: float = 0.3,
    flange: str = "off",
    flange_stiffness: float = 14.6e6,
    flange_clearance: float = 9.1e-3,
    law_options: dict | None = None,
    coefficients: dict | None = None,
    wheelsets=None,
    check: bool = False,
    normal_iterations: int = 1,
    coefficient_variation: str = "point",
    reference_radius: float | None = None,
) -> Vehicle:
    """The nonlinear vehicle of ``model`` at ``params``.

    Parameters
    ----------
    model, params :
        A :class:`~railhunt.model.Model` and its parameters.
    contact : "conical" or a contact table
        ``"conical"``: each wheelset's conicity and the contact angle slope of its law's net lateral
        stiffness k (tan delta = +-a u, k = 2 a (Q - f23 / r0); the paper's a = c_g / (2 Q)); or a
        ``ContactTable`` (or any object with its arrays).
    contact_table : str, pathlib.Path or ContactTableFile, optional
        A contact table file (``y,r_left,r_right,delta_left,delta_right[,...]``, the format of
        ``railhunt contact --out`` and the CLI's ``--contact-table``), read by
        :func:`railhunt.contact.tablefile.read_contact_table` with the leading wheelset's half gauge;
        instead of ``contact``. Where it gives the ellipse and Kalker's columns and ``shear_modulus``,
        its centred creep coefficients are the wheelsets' (unless ``coefficients`` is given).
    shear_modulus : float, optional
        G, Pa, with ``contact_table``: the creep coefficients G a b c11, G a b c22, G (ab)^1.5 c23.
    creep : {"linear", "she", "polach"}
        Creep law (:mod:`railhunt.nonlinear.creep`); coefficients are each wheelset's by metadata
        (the paper's law: f11 = f22 = chi Q, f23 = chi_s Q r0, f33 = 0, eq. 1 and 4).
    friction : float
        Coefficient of friction for the saturating laws.
    flange : {"off", "geometry", "spring"}
        ``geometry``: what the contact table holds; ``spring``: plus a spring beyond the clearance.
    flange_stiffness, flange_clearance : float
        Flange spring (N/m) and clearance (m); the defaults are the flange of True's and
        Cooperrider's bogie model (k0 = 14.6 MN/m, delta = 9.1 mm).
    law_options : dict, optional
        Extra arguments of the creep law (Polach's ``k_a``, ``k_s``, ``semi_axes``, ...). With Polach's law on a
        profile pair's table (one that gives the profiles' curvatures) ``semi_axes`` defaults to the Hertz
        ellipse of the centred contact under the leading wheelset's load
        (:func:`railhunt.contact.linear.centred_contact`; where the centre has none, a conical table's or a
        conformal contact, no default), so that the spin enters by Polach's spin formula, which linearises to
        Kalker's with k_a = k_s = 1; ``semi_axes=None`` takes the spin as lateral creepage inside the saturation
        instead.
    coefficients : dict or "contact", optional
        Kalker's ``f11``, ``f22``, ``f23``, ``f33`` per wheel at the centred position instead of the model's
        (e.g. from the Hertz ellipse of the contact, :func:`railhunt.contact.linear.centred_contact`), or
        ``"contact"``: the Hertz-Kalker coefficients of the table's ellipse itself.
    wheelsets : list of dict, optional
        Wheelset metadata (see :func:`~railhunt.nonlinear.wheelrail.wheelset_list`).
    check : bool
        Also check numerically that the conical, linear-creep limit of these forces is the model's
        linear system (:func:`check_linearisation`); off by default: the derivation checks it
        symbolically for every wheelset, and a test for every shipped model.
    normal_iterations : int
        Fixed-point steps of the normal forces for a saturating law or coefficients that follow N.
    coefficient_variation : {"point", "constant"}
        ``point``: with a table that has the contact ellipse, the coefficients follow the contact point and
        the normal force, f_ij(u, N) = f_ij,centre f_ij,HK(u, N) / f_ij,HK(0, N0) (conical wheels have no
        ellipse: there the model's linear system stays the linearisation at the centre), or the Hertz-Kalker
        values themselves with
        ``coefficients="contact"`` (:mod:`railhunt.nonlinear.wheelrail`); ``constant``: the centred values
        everywhere.
    reference_radius : float, optional
        The rolling radius r0 of the creepages on a contact table (the wheelset turns at v / r0), m. By
        default the table's centred rolling radius r(0), at which the centred wheelset rolls without
        longitudinal creep; a given value (e.g. the model's nominal radius, to compare with a code that
        uses it) makes the centred wheels creep by (r0 - r(0)) / r0. Conical wheels use the model's r0.

    Returns
    -------
    Vehicle

    Examples
    --------
    >>> import railhunt
    >>> m = railhunt.load_model("coach17")
    >>> veh = vehicle(m, m.parameters(), creep="she", flange="spring")
    >>> veh.wheelrail.names
    ('wheelset 1', 'wheelset 2', 'wheelset 3', 'wheelset 4')
    """
    ws = wheelset_list(model, wheelsets)
    cp = wheelset_parameters(model, params)
    if contact_table is not None:
        if not (isinstance(contact, str) and contact == "conical"):
            raise RailhuntError("contact_table: give either contact or contact_table, not both")
        contact = contact_table
        if isinstance(contact_table, (str, os.PathLike)):
            from railhunt.contact.tablefile import read_contact_table

            half_gauge = float(cp["half_gauge"][0])
            contact = read_contact_table(contact_table, half_gauge=half_gauge, shear_modulus=shear_modulus)
        if coefficients is None and getattr(contact, "coefficients", None) is not None:
            coefficients = {**contact.coefficients, "f33": 0.0}
    elif shear_modulus is not None:
        raise RailhuntError("shear_modulus: needs contact_table (a table with the ellipse and Kalker's columns)")
    M, terms = _noncontact(model, params)
    C_D, K_V = terms.pop(0)
    if isinstance(contact, str):
        if contact != "conical":
            raise RailhuntError(f"unknown contact {contact!r}: 'conical' or a contact table")
        geometry = _conical(cp)
    else:
        # The wheelset turns at v / r(0), the rolling radius of the centred wheels on this contact (the
        # equilibrium of the wheelset's free pitch rotation, which railhunt does not integrate: Wickens 2003,
        # Iwnicki (ed.) 2006 ch. 7). With the model's nominal r0 instead, a table whose r(0) differs from it
        # (S1002/60E1: 0.45991 m against 0.46 m) makes the centred wheels creep longitudinally at rest.
        geometry = table_geometry(contact, name=getattr(contact, "name", "table"))
        law_options = _polach_semi_axes(creep, contact, cp, law_options)
        r_ref = geometry.r0 if reference_radius is None else float(reference_radius)
        if not (np.isfinite(r_ref) and r_ref > 0):
            raise RailhuntError(f"reference_radius: must be a positive length in m, got {reference_radius!r}")
        cp = {**cp, "rolling_radius": np.full_like(np.asarray(cp["rolling_radius"], dtype=float), r_ref)}
    model_coefficients = _coefficients(cp)
    if coefficient_variation not in ("point", "constant"):
        raise RailhuntError(f"unknown coefficient variation {coefficient_variation!r}: point or constant")
    mode = "scaled" if coefficient_variation == "point" else "constant"
    if isinstance(coefficients, str):
        if coefficients != "contact":
            raise RailhuntError(f"coefficients {coefficients!r}: a dict of f11, f22, f23, f33 or 'contact'")
        coefficients = {**contact_coefficients(geometry, cp["wheel_load"]), "f33": 0.0}
        mode = "absolute" if coefficient_variation == "point" else "constant"
    if coefficients is not None:
        unknown = set(coefficients) - set(model_coefficients)
        if unknown:
            raise RailhuntError(f"unknown creep coefficient(s) {', '.join(sorted(unknown))}: f11, f22, f23, f33")
        model_coefficients.update({k: np.asarray(v, float) + 0.0 * cp["wheel_load"] for k, v in coefficients.items()})
    wr = _wheelrail(
        model,
        params,
        ws,
        cp,
        geometry,
        law=creep,
        coefficients=model_coefficients,
        mu=float(friction),
        law_options=dict(law_options or {}),
        flange=flange,
        flange_stiffness=float(flange_stiffness),
        flange_clearance=float(flange_clearance),
        normal_iterations=int(normal_iterations),
        coefficient_mode=mode,
    )
    positions = np.asarray(model.module.input_positions(params), dtype=float)
    veh = Vehicle(
        model=model,
        params=params,
        M=M,
        C_D=C_D,
        K_V=K_V,
        wheelrail=wr,
        positions=positions,
        speed_terms=terms or None,
        suspension=_suspension(model, params),
    )
    if check and coefficients is None:
        conical = veh if isinstance(contact, str) else vehicle(model, params, wheelsets=wheelsets)
        check_linearisation(conical)
    return veh


def check_linearisation(veh, speeds=(10.0, 40.0), tol: float = 1e-4) -> float:
    """Refuse a model whose linear creep terms are not the linearisation of these wheel-rail forces.

    With conical contact and the model's coefficients, the Jacobian of the nonlinear vehicle at the
    centred position must be the model's state matrix A(v) (a model with another contact law, e.g.
    gyroscopic or Kalker spin terms railhunt's forces do not contain, would be silently different).
    Returns the largest relative difference; raises RailhuntError above ``tol``.

    Parameters
    ----------
    veh : NonlinearVehicle
        The nonlinear vehicle.
    speeds : sequence of float, optional
        Speeds at which the Jacobian is compared, m/s.
    tol : float, optional
        Largest relative difference accepted (to the largest entry of A(v)).

    Returns
    -------
    float
        The largest relative difference found.
    """
    system = veh.model.system(veh.params)
    worst = 0.0
    for v in speeds:
        J = veh.jacobian(np.zeros(veh.n_states), np.zeros(len(veh.model.inputs)), v)
        A = system.state_matrix(v)
        worst = max(worst, float(np.abs(J - A).max() / np.abs(A).max()))
    if worst > tol:
        raise RailhuntError(
            f"model {veh.model.name!r}: its linear contact terms are not the linearisation of railhunt's "
            f"wheel-rail forces (relative difference {worst:.2g}); the nonlinear analysis supports the paper's "
            "creep law (chi, chi_s) and Kalker's f11, f22, f23 without gyroscopic terms"
        )
    return worst
