"""The nonlinear vehicle: the generated model's suspension and inertia plus the wheel-rail forces.

    M q'' + C_D q' + K_V q = F_wr(q, q', eta, v)

``M``, ``C_D`` (Hessian of the dissipation function: the dampers) and ``K_V`` (Hessian of the
potential: the springs) come from the generated module; the wheel-rail forces ``F_wr`` replace
the linear model's creep terms ``(C - C_D) q' + (K - K_V) q - B eta`` (a test checks that they
linearise to exactly those at the centred position).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.wheelrail import WheelRail, conical_geometry, table_geometry, wheelset_list

__all__ = ["Vehicle", "vehicle", "suspension_matrices", "check_linearisation"]


def suspension_matrices(model, params):
    """M, C_D, K_V of ``model`` at ``params``; C_D is C0 for modules generated before C_D existed.

    Parameters
    ----------
    model : Model
        The vehicle model (second-order states only, with K_V in its generated module).
    params : Parameters
        Its parameter values.

    Returns
    -------
    M, C_D, K_V : numpy.ndarray
        Mass matrix (kg, kg m^2), suspension damping matrix (N s/m, ...) and suspension stiffness
        matrix (N/m, ...) without the creep terms, in the model's coordinates.
    """
    mats = model.module.matrices(params)
    C_D = getattr(mats, "C_D", None)
    if C_D is None:
        C_D = mats.C0
    K_V = getattr(mats, "K_V", None)
    if K_V is None:
        raise RailhuntError(f"model {model.name!r}: its generated module has no K_V (regenerate it)")
    system = model.system(params)
    if getattr(system, "n_states", 2 * system.n) != 2 * system.n:
        raise RailhuntError(
            f"model {model.name!r} has first-order states: the nonlinear analysis needs M, C_D, K_V only"
        )
    return np.asarray(mats.M, float), np.asarray(C_D, float), np.asarray(K_V, float)


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A vehicle ready to integrate: x = [q, q'], x' = f(t, x) with the wheel-rail forces."""

    model: object
    params: object
    M: np.ndarray
    C_D: np.ndarray
    K_V: np.ndarray
    wheelrail: WheelRail
    positions: np.ndarray  # input positions, m ahead of the body centre

    @property
    def n(self) -> int:
        return self.M.shape[0]

    def __post_init__(self):
        n = self.n
        wr = self.wheelrail
        Minv = np.linalg.inv(self.M)
        object.__setattr__(self, "_A", -np.hstack([Minv @ self.K_V, Minv @ self.C_D]))
        object.__setattr__(self, "_Minv", Minv)
        object.__setattr__(self, "_Minv_y", np.ascontiguousarray(Minv[:, wr.iy]))
        object.__setattr__(self, "_Minv_psi", np.ascontiguousarray(Minv[:, wr.ipsi]))
        object.__setattr__(self, "_n", n)
        # the columns of x = [q, q'] the wheel-rail forces depend on: wheelset k's y, psi, y', psi'
        # (variable j of wheelset k at j * n_wheelset + k)
        cols = np.concatenate([wr.iy, wr.ipsi, n + wr.iy, n + wr.ipsi])
        object.__setattr__(self, "_jac_cols", cols)
        J0 = np.zeros((2 * n, 2 * n))
        J0[:n, n:] = np.eye(n)
        J0[n:] = self._A
        object.__setattr__(self, "_J0", J0)

    def accelerations(self, q, qd, eta, v) -> np.ndarray:
        """q'' at states q, qd (..., n), inputs eta (..., n_inputs), speed v."""
        F = self.wheelrail.generalized(q, qd, eta, v)
        return np.einsum("ij,...j->...i", self._Minv, F - qd @ self.C_D.T - q @ self.K_V.T)

    def rhs(self, x, eta, v) -> np.ndarray:
        """x' for one state x = [q, q'] (fast path of the integrator); ``eta`` None is a perfect track."""
        n = self._n
        lat, yaw = self.wheelrail.state_forces(x, eta, v)
        out = np.empty(2 * n)
        out[:n] = x[n:]
        out[n:] = self._A @ x + self._Minv_y @ lat + self._Minv_psi @ yaw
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
            State [q, q'] (2n,), SI.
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
            x' (2n,).
        J : numpy.ndarray
            d x'/d x (2n, 2n): the suspension part exact, the wheel-rail part by one-sided differences.
        f_t : numpy.ndarray or None
            d x'/dt at fixed state (None without ``later``).
        """
        n = self._n
        wr = self.wheelrail
        rows = 6 if later is not None else 5
        X = np.repeat(x[None, :], rows, axis=0)
        steps = np.array([h, 0.1 * h, h * v, 0.1 * h * v])
        X[1, wr.iy] += steps[0]
        X[2, wr.ipsi] += steps[1]
        X[3, n + wr.iy] += steps[2]
        X[4, n + wr.ipsi] += steps[3]
        if later is None:
            E, V = eta, v
        else:
            E = None  # a perfect track
            if eta is not None:
                E = np.repeat(np.asarray(eta, dtype=float)[None, :], rows, axis=0)
                E[5] = later[1]
            V = np.full(rows, float(v))
            V[5] = later[2]
        lat, yaw = wr.state_forces(X, E, V)  # (rows, nw)
        My, Mp = self._Minv_y, self._Minv_psi
        # d x''/d (variable j of wheelset k) = M^-1 [e_y(k) d lat_k + e_psi(k) d yaw_k], j*nw + k as in _jac_cols
        dlat = (lat[1:5] - lat[0]) / steps[:, None]
        dyaw = (yaw[1:5] - yaw[0]) / steps[:, None]
        cols = My[:, None, :] * dlat + Mp[:, None, :] * dyaw  # (n, 4, nw)
        J = self._J0.copy()
        J[n:, self._jac_cols] += cols.reshape(n, -1)
        f0 = np.empty(2 * n)
        f0[:n] = x[n:]
        f0[n:] = self._A @ x + My @ lat[0] + Mp @ yaw[0]
        ft = None
        if later is not None:
            ft = np.zeros(2 * n)
            ft[n:] = (My @ (lat[5] - lat[0]) + Mp @ (yaw[5] - yaw[0])) / later[0]
        return f0, J, ft


def vehicle(
    model,
    params,
    *,
    contact="conical",
    creep: str = "linear",
    friction: float = 0.3,
    flange: str = "off",
    flange_stiffness: float = 14.6e6,
    flange_clearance: float = 9.1e-3,
    law_options: dict | None = None,
    coefficients: dict | None = None,
    wheelsets=None,
    check: bool = True,
) -> Vehicle:
    """The nonlinear vehicle of ``model`` at ``params``.

    Parameters
    ----------
    model, params :
        A :class:`~railhunt.model.Model` and its parameters.
    contact : "conical" or a contact table
        ``"conical"``: the model's conicity ``gamma`` and gravitational stiffness ``cg``
        (tan delta = +-cg u / (2 Q)); or a ``ContactTable`` (or any object with its arrays).
    creep : {"linear", "she", "polach"}
        Creep law (:mod:`railhunt.nonlinear.creep`); coefficients are the model's:
        f11 = f22 = chi Q, f23 = chi_s Q r0, f33 = 0 (the paper's eq. 1 and 4).
    friction : float
        Coefficient of friction for the saturating laws.
    flange : {"off", "geometry", "spring"}
        ``geometry``: what the contact table holds; ``spring``: plus a spring beyond the clearance.
    flange_stiffness, flange_clearance : float
        Flange spring (N/m) and clearance (m); the defaults are the flange of True's and
        Cooperrider's bogie model (k0 = 14.6 MN/m, delta = 9.1 mm).
    law_options : dict, optional
        Extra arguments of the creep law (Polach's ``k_a``, ``k_s``, ``semi_axes``, ...).
    coefficients : dict, optional
        Kalker's ``f11``, ``f22``, ``f23``, ``f33`` per wheel instead of the model's (e.g. from the
        Hertz ellipse of the contact, :func:`railhunt.contact.linear.centred_contact`).
    wheelsets : list of dict, optional
        Wheelset metadata (see :func:`~railhunt.nonlinear.wheelrail.wheelset_list`).
    check : bool
        Check that the conical, linear-creep limit of these forces is the model's linear system
        (:func:`check_linearisation`); a model with another contact law is refused.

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
    own_coefficients = coefficients is None
    M, C_D, K_V = suspension_matrices(model, params)
    p = params

    def val(name):
        try:
            return float(p[name])
        except KeyError:
            raise RailhuntError(f"model {model.name!r}: wheelset metadata names unknown parameter {name!r}") from None

    Q = np.array([val(w["wheel_load"]) for w in ws])
    e = np.array([val(w["half_gauge"]) for w in ws])
    r0 = np.array([val(w["rolling_radius"]) for w in ws])
    if isinstance(contact, str):
        if contact != "conical":
            raise RailhuntError(f"unknown contact {contact!r}: 'conical' or a contact table")
        geometry = conical_geometry(val("gamma"), float(r0[0]), val("cg") / (2.0 * float(Q[0])))
    else:
        geometry = table_geometry(contact, r0=float(r0[0]), name=getattr(contact, "name", "table"))
    if "chi" in p:  # the paper's law: f11 = f22 = chi Q, f23 = chi_s Q r0
        chis = val("chis") if "chis" in p else 0.0
        model_coefficients = {"f11": val("chi") * Q, "f22": val("chi") * Q, "f23": chis * Q * r0, "f33": 0.0 * Q}
    elif {"f11", "f22"} <= set(p):  # a model with Kalker's coefficients as parameters
        model_coefficients = {k: (val(k) if k in p else 0.0) + 0.0 * Q for k in ("f11", "f22", "f23", "f33")}
    elif coefficients is None:
        raise RailhuntError(f"model {model.name!r} has no creep coefficients (chi or f11, f22): give coefficients=")
    else:
        model_coefficients = {k: 0.0 * Q for k in ("f11", "f22", "f23", "f33")}
    if coefficients is not None:
        unknown = set(coefficients) - set(model_coefficients)
        if unknown:
            raise RailhuntError(f"unknown creep coefficient(s) {', '.join(sorted(unknown))}: f11, f22, f23, f33")
        model_coefficients.update({k: float(v) + 0.0 * Q for k, v in coefficients.items()})
    coefficients = model_coefficients
    wr = WheelRail(
        n=M.shape[0],
        names=tuple(w.get("name", w["lateral"]) for w in ws),
        iy=np.array([model.coordinates.index(w["lateral"]) for w in ws]),
        ipsi=np.array([model.coordinates.index(w["yaw"]) for w in ws]),
        ieta=np.array([model.inputs.index(w["input"]) for w in ws]),
        Q=Q,
        e=e,
        r0=r0,
        geometry=geometry,
        law=creep,
        coefficients=coefficients,
        mu=float(friction),
        law_options=dict(law_options or {}),
        flange=flange,
        flange_stiffness=float(flange_stiffness),
        flange_clearance=float(flange_clearance),
    )
    positions = np.asarray(model.module.input_positions(params), dtype=float)
    veh = Vehicle(model=model, params=params, M=M, C_D=C_D, K_V=K_V, wheelrail=wr, positions=positions)
    if check and own_coefficients:
        conical = veh if isinstance(contact, str) else vehicle(model, params, wheelsets=wheelsets, check=False)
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
    n = veh.n
    worst = 0.0
    for v in speeds:
        J = veh.jacobian(np.zeros(2 * n), np.zeros(len(veh.model.inputs)), v)
        A = system.state_matrix(v)
        if A.shape != J.shape:
            raise RailhuntError(f"model {veh.model.name!r}: its state has {A.shape[0]} entries, not [q, q']")
        worst = max(worst, float(np.abs(J - A).max() / np.abs(A).max()))
    if worst > tol:
        raise RailhuntError(
            f"model {veh.model.name!r}: its linear contact terms are not the linearisation of railhunt's "
            f"wheel-rail forces (relative difference {worst:.2g}); the nonlinear analysis supports the paper's "
            "creep law (chi, chi_s) and Kalker's f11, f22, f23 without gyroscopic terms"
        )
    return worst
