"""Wheel-rail contact laws of a wheelset: the paper's (eq. 1-5, 10) and Kalker's linear theory.

A law adds the generalized forces of the contact on a wheelset's lateral and yaw coordinates and
records the wheelset's metadata (:meth:`derivation.spec.Model.wheelset`). Laws are chosen by name
(:data:`LAWS`) in :func:`add_contact_law`; each one's forces are printed in the LaTeX like any other.

``paper``
    Eq. (10) of the paper: one creep coefficient chi Q for longitudinal and lateral creep and the
    spin term chi_s::

        Q_y   = -2 chi Q (y'/v - psi) - c_g (1 - chi_s)(y - eta)
        Q_psi = -2 chi Q e [gamma/r0 (y - eta) + e/v psi'] + 2 chi_s Q r0 (y'/v - psi)

``kalker``
    Kalker's linear theory as Wickens (*Fundamentals of Rail Vehicle Dynamics*, ch. 2-3) and Garg &
    Dukkipati (*Dynamics of Railway Vehicle Systems*, ch. 5) write it for a coned wheelset: per wheel
    F_x = -f11 xi_x, F_y = -f22 xi_y - f23 omega, M_z = f23 xi_y - f33 omega, with the lateral creepage
    xi_y = y'/v - psi, the spin omega = psi'/v, the longitudinal creepages -+(e psi'/v + gamma (y - eta)/r0),
    and the gravitational stiffnesses k_gy (lateral) and k_gpsi (yaw, negative for coned wheels)::

        Q_y   = -2 f22 (y'/v - psi) - 2 f23 psi'/v - k_gy (y - eta)
        Q_psi = -2 f11 e (e psi'/v + gamma/r0 (y - eta)) + 2 f23 (y'/v - psi) - 2 f33 psi'/v - k_gpsi psi
                + 2 f33 a/r0 (y - eta),   a = k_gy / (2 (Q - f23/r0))

    k_gy is the net lateral stiffness of the contact (gravitational less the spin's), and may be
    negative. The last term is the spin moment of the contact-angle spin (zero for f33 = 0), which
    the linearisation of railhunt's nonlinear forces has (:mod:`derivation.wheelrail`).

Each law is checked when the model is derived to be the linearisation of the nonlinear wheel-rail
forces of :mod:`derivation.wheelrail`, and records the wheelset's contact parameters by role
(``Wheelset.coefficients``), which the generated ``contact_parameters`` evaluates: the runtime looks
no parameter up by name.

Neither the paper nor Table 1 gives f11, f22, f23, f33: their defaults restate the paper's law
(f11 = f22 = chi Q, f23 = chi_s Q r0, f33 = 0); set them from Kalker's tables for a real contact.
The gravitational stiffnesses default to W lambda / e and -W e delta0 with W = 2Q and delta0 = gamma
(a coned wheel on a knife-edge rail, Wickens ch. 2).

A wheelset with roll (``roll=`` a coordinate) and spin inertia I_y (``spin_inertia=`` a parameter)
also has the gyroscopic couples of its spin Omega = v/r0: the yaw equation gains + I_y (v/r0) phi' and
the roll equation - I_y (v/r0) psi' (forces proportional to v, Wickens ch. 3).
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy as sp

from derivation import wheelrail
from derivation.errors import ModelError, suggest
from derivation.spec import Model

__all__ = [
    "LAWS",
    "declare_contact_parameters",
    "declare_kalker_parameters",
    "add_contact_law",
    "add_creep_forces",
    "add_kalker_forces",
    "add_gyroscopic_couples",
]

#: The contact laws a wheelset may use.
LAWS = ("paper", "kalker")

#: Each law's generalized forces on a wheelset (y, psi, track eta) as printed once in the LaTeX.
LAW_LATEX = {
    "paper": (
        r"(eq.~10): $Q_y = -2\chi Q\left(\frac{\dot y}{v} - \psi\right) - c_g (1 - \chi_s)(y - \eta)$, "
        r"$Q_\psi = -2\chi Q e\left[\frac{\gamma}{r_0}(y - \eta) + \frac{e}{v}\dot\psi\right]"
        r" + 2\chi_s Q r_0\left(\frac{\dot y}{v} - \psi\right)$."
    ),
    "kalker": (
        r"(Kalker's linear theory, creepages $\xi_y = \dot y / v - \psi$, spin $\omega = \dot\psi / v$): "
        r"$Q_y = -2 f_{22}\,\xi_y - 2 f_{23}\,\omega - k_{gy}(y - \eta)$, "
        r"$Q_\psi = -2 f_{11} e\left(e\,\omega + \frac{\gamma}{r_0}(y - \eta)\right) + 2 f_{23}\,\xi_y"
        r" - 2 f_{33}\,\omega - k_{g\psi}\psi + \frac{f_{33} k_{gy}}{r_0 (Q - f_{23}/r_0)}(y - \eta)$."
    ),
    "gyroscopic": (
        r"(spin $\Omega = v / r_0$ of a wheelset with spin inertia $I_y$ and roll $\varphi$): "
        r"$Q_\psi \mathrel{+}= -I_y \frac{v}{r_0}\dot\varphi$, $Q_\varphi \mathrel{+}= I_y \frac{v}{r_0}\dot\psi$."
    ),
}


def declare_contact_parameters(model: Model) -> None:
    """Declare the wheel, rail and creep parameters shared by every model (Table 1)."""
    model.parameter("r0", "m", "wheel tread radius", "Table 1", 0.460, latex="r_0")
    model.parameter("e", "m", "half the track gauge (Table 1 gives 2e = 1.435 m)", "Table 1", 1.435 / 2, latex="e")
    Q = model.parameter("Q", "N", "load on one wheel", "Table 1", 51250.0, latex="Q")
    model.parameter(
        "chi", "1", "creepage coefficient (longitudinal = lateral)", "Table 1, eq. (1)", 190.0, latex=r"\chi"
    )
    model.parameter(
        "chis", "1", "spin creepage coefficient", "Table 1, eq. (1)", 0.83, latex=r"\chi_s", constraint="nonnegative"
    )
    gamma = model.parameter("gamma", "1", "effective wheel conicity", "Table 1", 0.14, latex=r"\gamma")
    e = model.symbol("e")
    model.parameter(
        "cg",
        "N/m",
        "gravitational stiffness of a wheelset, C = c_g y (eq. 5); not in Table 1, "
        "default 2 Q gamma / e (coned wheel on knife-edge rail, W lambda / a with W = 2Q)",
        "eq. (5); default is railhunt's",
        None,
        latex="c_g",
        constraint="nonnegative",
        derived=2 * Q * gamma / e,
    )


def declare_kalker_parameters(model: Model) -> None:
    """Declare Kalker's coefficients f11, f22, f23, f33 and the gravitational stiffnesses k_gy, k_gpsi.

    Needs the parameters of :func:`declare_contact_parameters` (their defaults are derived from them).
    """
    s = model.symbol
    Q, chi, chis, r0, e, gamma = (s(n) for n in ("Q", "chi", "chis", "r0", "e", "gamma"))
    nonneg = {"constraint": "nonnegative", "source": "Kalker's linear theory; default restates the paper's law"}
    model.parameter(
        "f11",
        "N",
        "longitudinal creep coefficient (default chi Q)",
        default=None,
        latex="f_{11}",
        derived=chi * Q,
        **nonneg,
    )
    model.parameter(
        "f22", "N", "lateral creep coefficient (default chi Q)", default=None, latex="f_{22}", derived=chi * Q, **nonneg
    )
    model.parameter(
        "f23",
        "N*m",
        "lateral/spin creep coefficient (default chi_s Q r0)",
        default=None,
        latex="f_{23}",
        derived=chis * Q * r0,
        **nonneg,
    )
    model.parameter("f33", "N*m^2", "spin creep coefficient (default 0)", default=0.0, latex="f_{33}", **nonneg)
    model.parameter(
        "kgy",
        "N/m",
        "net lateral contact stiffness of a wheelset, gravitational less the spin's, may be negative "
        "(default W lambda / e = 2 Q gamma / e)",
        "Wickens ch. 2; default is railhunt's",
        None,
        latex="k_{gy}",
        constraint="real",
        derived=2 * Q * gamma / e,
    )
    model.parameter(
        "kgpsi",
        "N*m/rad",
        "gravitational yaw stiffness of a wheelset (default -W e delta0 = -2 Q e gamma, negative)",
        "Wickens ch. 2; default is railhunt's",
        None,
        latex=r"k_{g\psi}",
        constraint="real",
        derived=-2 * Q * e * gamma,
    )


def _namer(model: Model, params: Mapping[str, str] | None):
    rename = dict(params or {})
    return lambda name: model.symbol(rename.get(name, name))


def _creepage(model: Model, y: sp.Symbol, psi: sp.Symbol) -> sp.Expr:
    """The lateral creepage y'/v - psi, printed in that order (eq. 10)."""
    return model.ordered(model.dot(y) / model.v, -psi)


def add_creep_forces(
    model: Model, y: sp.Symbol, psi: sp.Symbol, eta: sp.Symbol, *, params: Mapping[str, str] | None = None
) -> tuple:
    """Add the generalized forces of eq. (10) (the ``paper`` law) on a wheelset with coordinates ``y``, ``psi``.

    Q_y   = -2 chi Q (y'/v - psi) - c_g (1 - chi_s)(y - eta)
    Q_psi = -2 chi Q e [gamma/r0 (y - eta) + e/v psi'] + 2 chi_s Q r0 (y'/v - psi)

    Returns ``((Q_y, Q_psi), roles, names)``: the forces, the wheelset's contact parameters by role
    (:data:`derivation.wheelrail.ROLES`) and the law's parameter names.
    """
    s = _namer(model, params)
    r0, e, Q, chi, chis, gamma, cg = (s(n) for n in ("r0", "e", "Q", "chi", "chis", "gamma", "cg"))
    v = model.v
    lateral_creepage, offset = _creepage(model, y, psi), model.ordered(y, -eta)  # y'/v - psi, y - eta as eq. 10
    label = "contact law: paper"
    Qy = -2 * chi * Q * lateral_creepage - cg * (1 - chis) * offset
    bracket = model.ordered(gamma / r0 * offset, e / v * model.dot(psi))
    Qpsi = -2 * chi * Q * e * bracket + 2 * chis * Q * r0 * lateral_creepage
    model.force(y, Qy, label=label)
    model.force(psi, Qpsi, label=label)
    model.laws.setdefault("contact law: paper", LAW_LATEX["paper"])
    roles = {"wheel_load": Q, "half_gauge": e, "rolling_radius": r0, "conicity": gamma}
    roles.update(f11=chi * Q, f22=chi * Q, f23=chis * Q * r0, f33=sp.Integer(0))
    roles.update(lateral_stiffness=cg * (1 - chis), yaw_stiffness=sp.Integer(0), yaw_spin=sp.Integer(0))
    names = {"chi": chi.name, "chis": chis.name, "gamma": gamma.name, "cg": cg.name}
    return (Qy, Qpsi), roles, names


def add_kalker_forces(
    model: Model, y: sp.Symbol, psi: sp.Symbol, eta: sp.Symbol, *, params: Mapping[str, str] | None = None
) -> tuple:
    """Add Kalker's linear creep forces and the gravitational stiffnesses (the ``kalker`` law).

    Returns ``((Q_y, Q_psi), roles, names)`` as :func:`add_creep_forces`.
    """
    s = _namer(model, params)
    r0, e, gamma = s("r0"), s("e"), s("gamma")
    f11, f22, f23, f33, kgy, kgpsi = (s(n) for n in ("f11", "f22", "f23", "f33", "kgy", "kgpsi"))
    lateral, spin, offset = _creepage(model, y, psi), model.dot(psi) / model.v, model.ordered(y, -eta)
    Q = s("Q")
    label = "contact law: kalker"
    Qy = -2 * f22 * lateral - 2 * f23 * spin - kgy * offset
    longitudinal = model.ordered(e * spin, gamma / r0 * offset)
    Qpsi = -2 * f11 * e * longitudinal + 2 * f23 * lateral - 2 * f33 * spin - kgpsi * psi
    a = wheelrail.angle_slope(Q, f23, r0, kgy)
    Qpsi = Qpsi + sp.cancel(2 * f33 * a / r0) * offset  # the contact-angle spin's moment (zero for f33 = 0)
    model.force(y, Qy, label=label)
    model.force(psi, Qpsi, label=label)
    model.laws.setdefault(label, LAW_LATEX["kalker"])
    roles = {"wheel_load": Q, "half_gauge": e, "rolling_radius": r0, "conicity": gamma}
    roles.update(f11=f11, f22=f22, f23=f23, f33=f33, lateral_stiffness=kgy, yaw_stiffness=kgpsi, yaw_spin=sp.Integer(1))
    names = {"f11": f11.name, "f22": f22.name, "f23": f23.name, "f33": f33.name}
    names.update(kgy=kgy.name, kgpsi=kgpsi.name, gamma=gamma.name)
    return (Qy, Qpsi), roles, names


def add_gyroscopic_couples(model: Model, psi: sp.Symbol, phi: sp.Symbol, spin_inertia: sp.Expr, r0: sp.Expr) -> None:
    """The spin's gyroscopic couples: yaw equation + I_y (v/r0) phi', roll equation - I_y (v/r0) psi'."""
    omega = model.v / r0
    label = "gyroscopic couple of the spin"
    model.force(psi, -spin_inertia * omega * model.dot(phi), label=label)
    model.force(phi, spin_inertia * omega * model.dot(psi), label=label)
    model.laws.setdefault(label, LAW_LATEX["gyroscopic"])


def add_contact_law(
    model: Model,
    law: str,
    y: sp.Symbol,
    psi: sp.Symbol,
    eta: sp.Symbol,
    *,
    name: str,
    roll: sp.Symbol | None = None,
    spin_inertia: str | None = None,
    params: Mapping[str, str] | None = None,
) -> None:
    """Add contact ``law`` (one of :data:`LAWS`) on wheelset ``name`` and record its metadata."""
    if law not in LAWS:
        raise ModelError(
            f"wheelset {name!r}: unknown contact law {law!r} (laws: {', '.join(LAWS)}){suggest(law, LAWS)}"
        )
    rename = dict(params or {})
    forces, roles, names = (add_creep_forces if law == "paper" else add_kalker_forces)(
        model, y, psi, eta, params=params
    )
    roles["angle_slope"] = wheelrail.angle_slope(
        roles["wheel_load"], roles["f23"], roles["rolling_radius"], roles["lateral_stiffness"]
    )
    if sp.cancel(roles["wheel_load"] - roles["f23"] / roles["rolling_radius"]) == 0:
        raise ModelError(f"wheelset {name!r}: Q = f23 / r0 leaves the contact angle of its conical geometry undefined")
    wheelrail.check_linearisation(model, name, y, psi, eta, forces, roles)
    if spin_inertia is not None:
        if roll is None:
            raise ModelError(f"wheelset {name!r}: a spin inertia needs a roll coordinate for its gyroscopic couple")
        add_gyroscopic_couples(
            model, psi, roll, model.symbol(rename.get(spin_inertia, spin_inertia)), model.symbol(rename.get("r0", "r0"))
        )
    body = next((c.body for c in model.coordinates if c.symbol == y), name)
    model.wheelset(
        name,
        body=body,
        lateral=y.name,
        yaw=psi.name,
        roll=roll.name if roll is not None else None,
        input=eta.name,
        wheel_load=rename.get("Q", "Q"),
        half_gauge=rename.get("e", "e"),
        rolling_radius=rename.get("r0", "r0"),
        law=law,
        parameters=names,
        coefficients=roles,
    )
