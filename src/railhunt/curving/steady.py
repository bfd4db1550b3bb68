"""Steady-state curving: the quasi-static equilibrium of a vehicle in a circular curve at a speed.

In the track-following frame (:mod:`railhunt.curving.frame`, derived in ``derivation/curving.py``) a
vehicle running at speed v through a curve of constant curvature kappa = 1/R and cant theta is at
rest: q' = q'' = 0, and its coordinates q solve

    F_wr(q, psi' = v kappa) - K_S(v) q + kappa G_0 - A M u = 0,    A = v^2 kappa cos theta - g sin theta sgn kappa

with F_wr the wheel-rail forces (the frame's yaw rate v kappa in every wheelset's creepages), K_S the
stiffness of every force but the contact, G_0 the suspension's force per unit curvature and M u the
lateral inertia; the model's nonlinear suspension laws (bump stops, ...) add their forces beyond the linear
elements at the strokes of q + kappa offsets, the coordinates relative to the tangent at the vehicle's
centre (G_0 = -K_S offsets is the same for the linear elements). This is the quasi-static curving of
Newland (1968) and Boocock (1969) for linear creep and conical wheels, and of Elkins & Gostling (1977)
with nonlinear creep and profile geometry; GENSYS's QUASI solves the same balance (Iwnicki (ed.),
*Handbook of Railway Vehicle Dynamics*, 2006, ch. 9, eq. 9.1-9.9).

Two methods:

* ``linear``: conical wheels and Kalker's linear creep; the balance is linear, K(v) q = F, one solve
  (the curvature's yaw rate enters through the creep damping: -C_c[:, psi] kappa);
* ``nonlinear``: the nonlinear vehicle (profiles or a contact table with flange contact, or conical
  wheels with a flange spring, any creep law), solved with SciPy's ``root`` (Powell's hybrid method)
  on the vehicle's Jacobian, from the linear solution. No equilibrium (the flange cannot give the
  guiding force asked for; the wheelset rides off the table) ends as :class:`FlangeClimb` with the
  quantities at the last iterate.

The per wheel and per wheelset quantities are those of :mod:`railhunt.curving.quantities`.
"""

from __future__ import annotations

import math

import numpy as np

from railhunt.curving.frame import curving_terms
from railhunt.curving.quantities import FlangeClimb, SteadyCurving, wheelset_quantities
from railhunt.curving.track import CANT_BASE, cant_angle, cant_deficiency, check_curve, lateral_acceleration
from railhunt.errors import RailhuntError

__all__ = ["METHODS", "steady_curving"]

#: The solution methods.
METHODS = ("linear", "nonlinear")


def _continuation(veh, residual_at, q0, speed, tol, *, laws=None, steps: int = 4, smallest: float = 1.0 / 1024):
    """Solve residual_at(q, 1) = 0 by continuation in the fraction of the curve's terms.

    From the straight track (fraction 0, q = 0) in steps, each solved with SciPy's ``root`` (Powell's
    hybrid method on the vehicle's Jacobian) from the last equilibrium scaled to the new fraction (the
    linear solution ``q0`` scaled, first); a step that fails is halved, down to ``smallest``. Returns the
    last equilibrium, its rates and the fraction reached (1: solved).
    """
    from scipy.optimize import root

    n = veh.n
    eta = np.zeros(len(veh.model.inputs))
    scale = float(np.max(veh.wheelrail.Q))
    done, q = 0.0, np.zeros(n)
    step = 1.0
    while done < 1.0:
        target = min(1.0, done + step)

        def f(x, target=target):
            return residual_at(x, target)[0]

        def jac(x, target=target):
            rate = residual_at(x, target)[1]
            J = veh.linearise(np.concatenate([x, rate]), eta, speed)[1]
            return veh.M @ J[n:, :n] + (0.0 if laws is None else laws.jacobian_correction(x, rate, target))

        guess = q0 * target if done == 0.0 else q * (target / done)
        sol = root(f, guess, jac=jac, method="hybr", options={"xtol": 1e-12})
        ok = bool(np.all(np.isfinite(sol.x))) and not veh.wheelrail.outside_table(sol.x[veh.wheelrail.iy])
        if ok and float(np.max(np.abs(f(sol.x)))) <= tol * scale:
            q, done = sol.x, target
            step = min(2 * step, 1.0 / steps) if step < 1.0 else step
        else:
            step = min(step, 1.0 / steps) if step == 1.0 else step / 2
            if step < smallest:
                break
    return q, residual_at(q, done)[1], done


class _SuspensionInCurve:
    """The model's nonlinear suspension laws in the curve (none: zero forces).

    Their strokes are those of the coordinates relative to the tangent at the vehicle's centre,
    q + kappa x offsets (x^2 / 2 laterally, x in yaw: the curving terms' ``offsets``), as the linear
    elements' are (their force per unit curvature is G_0 = -K_S offsets), at rest (q' = 0 in the frame).
    The vehicle's Jacobian takes the laws at q and the frame's yaw rate; ``jacobian_correction`` replaces
    that part with theirs at the curve's strokes, by the same forward differences.
    """

    def __init__(self, veh, offsets, h: float = 1e-7):
        self.law, self.offsets, self.h, self.n = veh.suspension, offsets, h, veh.n

    def forces(self, q, fraction):
        if self.law is None:
            return 0.0
        return self.law(q + fraction * self.offsets, np.zeros(self.n))

    def _jacobian(self, q, qd):
        X = q + np.vstack([np.zeros(self.n), self.h * np.eye(self.n)])
        F = self.law(X, np.broadcast_to(qd, X.shape))
        return ((F[1:] - F[0]) / self.h).T

    def jacobian_correction(self, q, rate, fraction):
        if self.law is None:
            return 0.0
        return self._jacobian(q + fraction * self.offsets, np.zeros(self.n)) - self._jacobian(q, rate)


def _linear_balance(model, params, v, kappa, A, terms):
    """K(v), the stiffness K_S(v) of every force but the contact, and q of the linear balance.

    K(v) is the linear system's (:meth:`~railhunt.model.system.LinearSystem.stiffness_matrix`, the one sum
    of its K_k), K_S(v) = K(v) - K_c with K_c the contact's linear stiffness
    (:func:`~railhunt.nonlinear.vehicle.contact_linearisation`): the split the nonlinear vehicle makes of
    the same system. The linear balance is K(v) q = kappa (G_0 - C_c[:, psi] 1) - A M u.
    """
    from railhunt.nonlinear.vehicle import contact_linearisation
    from railhunt.nonlinear.wheelrail import wheelset_list

    system = model.system(params)
    n = system.n
    K = system.stiffness_matrix(v)[:n, :n]
    Cc, Kc, _ = contact_linearisation(model, params)
    ipsi = [model.coordinates.index(w["yaw"]) for w in wheelset_list(model)]
    F = terms.force(kappa, A)[:n] - kappa * Cc[:, ipsi].sum(axis=1)
    try:
        q = np.linalg.solve(K, F)
    except np.linalg.LinAlgError:
        raise RailhuntError(
            f"model {model.name!r}: its stiffness matrix is singular at {v:g} m/s (a body held by nothing "
            "laterally): no quasi-static curving"
        ) from None
    return K, K - Kc, q


def steady_curving(
    model,
    params,
    radius: float,
    cant: float,
    speed: float,
    *,
    method: str = "nonlinear",
    vehicle=None,
    tol: float = 1e-6,
) -> SteadyCurving:
    """The quasi-static equilibrium of ``model`` in a circular curve.

    Parameters
    ----------
    model, params :
        A :class:`~railhunt.model.Model` and its parameters.
    radius : float
        Curve radius, m (positive: curving to the left).
    cant : float
        Cant, m over 1.5 m.
    speed : float
        Speed, m/s.
    method : {"nonlinear", "linear"}
        ``linear``: conical wheels, linear creep, one linear solve; ``nonlinear``: the forces of
        ``vehicle`` (default: conical wheels, linear creep, the flange spring).
    vehicle : Vehicle, optional
        The nonlinear vehicle (:func:`railhunt.nonlinear.vehicle.vehicle`) of ``model`` at ``params``, for
        the nonlinear method (its wheel-rail forces; the stiffness of the other forces is the linear
        system's less the contact's, the split the vehicle makes); the linear method reports its
        quantities with the conical, linear-creep forces.
    tol : float, optional
        Relative tolerance of the nonlinear balance (to the largest wheel load).

    Returns
    -------
    SteadyCurving
        The equilibrium and its contact quantities.

    Raises
    ------
    FlangeClimb
        When the nonlinear balance has no solution within the contact geometry.

    Examples
    --------
    >>> import railhunt
    >>> m = railhunt.load_model("coach17")
    >>> r = steady_curving(m, m.parameters(), 2000.0, 0.05, 30.0, method="linear")
    >>> len(r.wheelsets)
    4
    """
    from railhunt.nonlinear.vehicle import vehicle as make_vehicle

    if method not in METHODS:
        raise RailhuntError(f"unknown curving method {method!r}; methods: {', '.join(METHODS)}")
    check_curve(radius, cant)
    if not (math.isfinite(speed) and speed > 0):
        raise RailhuntError(f"--speed must be a positive speed, got {speed:g} m/s")
    terms = curving_terms(model, params)
    kappa = 1.0 / radius
    theta = cant_angle(cant)
    A = speed**2 * kappa * math.cos(theta) - 9.80665 * math.sin(theta) * math.copysign(1.0, kappa)
    if method == "linear" or vehicle is None:
        lin_vehicle = make_vehicle(model, params, creep="linear", flange="off")
    veh = lin_vehicle if method == "linear" else (vehicle or make_vehicle(model, params, flange="spring"))
    if veh.first_order:  # the curving terms are over q: the massless nodes' curving forces are not derived
        raise RailhuntError(
            f"model {model.name!r}: curving does not support first-order states ({', '.join(veh.first_order)})"
        )
    n = veh.n
    m_inputs = len(model.inputs)
    eta = np.zeros(m_inputs)
    qd = np.zeros(n)
    qd[veh.wheelrail.ipsi] = speed * kappa  # the frame's yaw rate, seen by the creepages
    _, K, q0 = _linear_balance(model, params, speed, kappa, A, terms)  # K: K_S(v), the non-contact stiffness
    F_curve = terms.force(kappa, A)[:n]

    laws = _SuspensionInCurve(veh, kappa * np.asarray(terms.offsets[:n], dtype=float))

    def residual_at(q, fraction):
        """The balance at ``fraction`` of the curve's terms (curvature, yaw rate, lateral acceleration)."""
        rate = fraction * qd
        F = veh.wheelrail.generalized(q, rate, eta, speed) - K @ q + fraction * F_curve
        return F + laws.forces(q, fraction), rate

    def residual(q):
        return residual_at(q, 1.0)[0]

    notes = []
    if method == "linear":
        q = q0
    else:
        q, qd, fraction = _continuation(veh, residual_at, q0, speed, tol, laws=laws)
        if fraction < 1.0:
            wheelsets = wheelset_quantities(veh, terms, q, qd, eta, speed, kappa * fraction)
            worst_ws = max(wheelsets, key=lambda w: max(w.left["Y_Q"], w.right["Y_Q"]))
            yq = max(worst_ws.left["Y_Q"], worst_ws.right["Y_Q"])
            raise FlangeClimb(
                f"flange climb / derailment: no quasi-static equilibrium in R = {radius:g} m, cant "
                f"{cant * 1e3:g} mm at {speed * 3.6:.4g} km/h: the balance holds up to {fraction:.0%} of the curve's "
                f"forces, where {worst_ws.name} has lateral shift {worst_ws.lateral_shift * 1e3:.1f} mm, angle of "
                f"attack {worst_ws.angle_of_attack * 1e3:.2f} mrad, Y/Q {yq:.2f}, sum Y {worst_ws.sum_Y / 1e3:.1f} kN",
                [w.to_dict() for w in wheelsets],
            )
    worst = float(np.max(np.abs(residual(q))))
    wheelsets = wheelset_quantities(veh, terms, q, qd, eta, speed, kappa)
    # the equilibrium's own stability: the eigenvalues of the vehicle's Jacobian there (the suspension's
    # dampers see relative rates, so the frame's yaw rate enters through the creepages alone)
    lateral = np.array([mo == "lateral" for mo in model.module.COORDINATE_MOTIONS[:n]], dtype=float)
    J = veh.linearise(np.concatenate([q, qd]), eta, speed)[1]
    if laws.law is not None:  # the suspension laws at the curve's strokes
        J[n : 2 * n, :n] += np.linalg.solve(veh.M, laws.jacobian_correction(q, qd, 1.0))
    growth = float(np.max(np.linalg.eigvals(J).real))
    if growth > 0:
        notes.append(
            f"the equilibrium is unstable (growth rate {growth:.3g} 1/s): at {speed * 3.6:.4g} km/h the vehicle "
            "hunts about it in the curve (railhunt nonlinear critical-speed, railhunt curving --transition)"
        )
    return SteadyCurving(
        radius=float(radius),
        cant=float(cant),
        speed=float(speed),
        cant_deficiency=cant_deficiency(radius, cant, speed, CANT_BASE),
        lateral_acceleration=lateral_acceleration(radius, cant, speed, CANT_BASE),
        method=method,
        wheelsets=tuple(wheelsets),
        coordinates=tuple(model.coordinates[:n]),
        q=q,
        residual=worst,
        mass=float(terms.inertia[:n] @ lateral),
        growth_rate=growth,
        notes=tuple(notes),
    )
