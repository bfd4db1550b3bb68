"""The nonlinear wheel-rail forces of a wheelset, derived once, symbolically, for every model.

One formulation serves every wheelset of every model: rigid contact, the wheelset's lift and roll
following the contact geometry (True & Jensen, 1994; Iwnicki (ed.), *Handbook of Railway Vehicle
Dynamics*, 2006, ch. 4 and 7). The contact-point quantities are functions of the wheelset's lateral
displacement u = y - eta relative to the track that the runtime supplies (a contact table or the
conical closed form): rolling radii r_i, contact angles delta_i (positive towards wheel i's
flange), lateral contact positions e_i from the wheelset centre and the wheelset's roll rate.
Each wheel i has a side sigma_i (+1 for the left wheel on the +y side, -1 for the right).

Creepages in the contact plane (Shen, Hedrick & Elkins, 1983, eq. 1-3; Garg & Dukkipati, *Dynamics
of Railway Vehicle Systems*, 1984, eq. 5.67-5.69; Kalker, 1967/1990)::

    xi_x,i = (r0 - r_i) / r0 - sigma_i e_i psi' / v
    xi_y,i = ((y' + r_i phi') / v - psi) / cos delta_i
    phi_i  = s psi' cos delta_i / v - sigma_i sin delta_i / r0

The lateral creepage is the lateral slip velocity y' + r phi' - v psi projected into the contact
plane with the vertical slip velocity that rigid contact implies (the relative velocity of the
coincident points has no normal component, so its vertical part is tan delta times its lateral
part): hence 1/cos delta. An elastic-contact code without that vertical velocity would have
cos delta instead. The spin is the wheelset's angular velocity about the contact normal: the
rolling Omega = v / r0 tilted by delta, and (s = 1) the yaw rate; the paper's eq. (10) leaves the
yaw-rate spin out (s = 0), and so does railhunt for the ``paper`` law, so that its linear model
stays the paper's.

Normal forces from the wheelset's vertical and roll equilibrium, with the vertical components of
the lateral creep forces: the force of the rail on wheel i is N_i n_i + F_y,i t_i, with the normal
n_i = (-sigma_i sin delta_i, cos delta_i) and the lateral tangent t_i = (cos delta_i, sigma_i
sin delta_i) in (y, z up); so its vertical component is Z_i = N_i cos delta_i + sigma_i F_y,i sin
delta_i and its lateral one Y_i = -sigma_i N_i sin delta_i + F_y,i cos delta_i. The axle load 2 Q
is carried (Z_L + Z_R = 2 Q) and the contact forces have no roll moment about the axle centre
(sum of sigma_i e_i Z_i + r_i Y_i = 0: the suspension loads are symmetric and the net lateral
force is reacted at axle height). Railhunt departs from a full equilibrium of the wheelset in
leaving out its roll and vertical inertia (quasi-static, as rigid contact implies) and the roll
moment of the suspension. The coupling N <-> F_y is exact for the linear law (its forces do not
depend on N); for the saturating laws the runtime takes fixed-point steps from N_i = Q / cos delta_i
(one by default: the equilibrium with the first creep forces, then the law again at those normal forces).

Generalized forces on the wheelset's lateral and yaw coordinates::

    Q_y   = sum_i Y_i
    Q_psi = sum_i (-sigma_i e_i F_x,i + M_z,i cos delta_i) - k_gpsi psi

The spin moment M_z is kept: Kalker's linear theory has it (M_z = f23 xi_y - f33 phi) and it is the
term 2 chi_s Q r0 (y'/v - psi) of the paper's eq. (10); dropping it would change the paper's linear
model. The gravitational yaw stiffness k_gpsi of the ``kalker`` law (a geometric effect of the
yawed wheelset the contact table does not describe) is kept as its linear term.

The linear law of each wheelset (:mod:`derivation.contact`) is checked, when the model is derived,
to be the linearisation of these forces at the centred position with conical geometry
(r_i = r0 + sigma_i gamma u, tan delta_i = sigma_i a u, e_i = e, no roll) and Kalker's linear creep:
:func:`check_linearisation`. The conical geometry's angle slope a follows from the law's net
lateral stiffness k_y (the gravitational stiffness less the spin's): k_y = 2 a (Q - f23 / r0).
"""

from __future__ import annotations

import functools

import sympy as sp

from derivation.errors import ModelError

__all__ = ["ROLES", "Formulation", "formulation", "check_linearisation", "angle_slope"]

#: The contact parameters of a wheelset, per role (the generated ``contact_parameters`` returns them).
ROLES = (
    "wheel_load",
    "half_gauge",
    "rolling_radius",
    "conicity",
    "f11",
    "f22",
    "f23",
    "f33",
    "lateral_stiffness",
    "yaw_stiffness",
    "yaw_spin",
    "angle_slope",
)

_R = dict(real=True)


def angle_slope(Q: sp.Expr, f23: sp.Expr, r0: sp.Expr, lateral_stiffness: sp.Expr) -> sp.Expr:
    """d tan(delta)/du of the conical geometry with net lateral stiffness ``lateral_stiffness``."""
    return sp.cancel(lateral_stiffness / (2 * (Q - f23 / r0)))


class Formulation:
    """The symbols and expressions of the formulation (one wheel: side ``sigma``; normal forces: both)."""

    def __init__(self):
        def S(name, **kw):  # the generated functions' argument names: "w_" keeps them clear of parameter names
            return sp.Symbol(f"w_{name}", **kw)

        self.sigma = S("side", **_R)
        self.v = S("v", positive=True)
        self.y_dot, self.psi, self.psi_dot, self.roll_rate = (
            S(n, **_R) for n in ("y_dot", "psi", "psi_dot", "roll_rate")
        )
        self.r, self.e_c = S("r", **_R), S("e_c", **_R)
        # cos and sin of the contact angle delta are arguments (computed once by the caller)
        self.cos, self.sin = S("cos_delta", **_R), S("sin_delta", **_R)
        self.r0, self.s = S("r0", **_R), S("yaw_spin", **_R)
        self.N, self.Fx, self.Fy, self.Mz = (S(n, **_R) for n in ("N", "Fx", "Fy", "Mz"))
        c, sn = self.cos, self.sin
        v, sg = self.v, self.sigma
        self.xi_x = (self.r0 - self.r) / self.r0 - sg * self.e_c * self.psi_dot / v
        self.xi_y = ((self.y_dot + self.r * self.roll_rate) / v - self.psi) / c
        self.phi = self.s * self.psi_dot * c / v - sg * sn / self.r0
        self.lateral = -sg * self.N * sn + self.Fy * c
        self.vertical = self.N * c + sg * self.Fy * sn
        self.yaw = -sg * self.e_c * self.Fx + self.Mz * c
        # normal forces of both wheels from vertical and roll equilibrium
        self.Q = S("Q", **_R)
        wheels = {}
        for side, tag in ((1, "left"), (-1, "right")):
            names = {k: S(f"{k}_{tag}", **_R) for k in ("N", "Fy", "r", "cos_delta", "sin_delta", "e_c")}
            sub = {self.N: names["N"], self.Fy: names["Fy"], self.r: names["r"]}
            sub.update({self.cos: names["cos_delta"], self.sin: names["sin_delta"]})
            sub[self.e_c] = names["e_c"]
            sub[self.sigma] = side
            wheels[tag] = (side, names, sub)
        self.wheels = wheels
        Z = [self.vertical.subs(sub) for _, _, sub in wheels.values()]
        Y = [self.lateral.subs(sub) for _, _, sub in wheels.values()]
        moment = sum(side * n["e_c"] * z + n["r"] * y for (side, n, _), z, y in zip(wheels.values(), Z, Y))
        NL, NR = wheels["left"][1]["N"], wheels["right"][1]["N"]
        sol = sp.solve([sp.Add(*Z) - 2 * self.Q, moment], [NL, NR], dict=True)[0]
        unit = {}  # cos^2 + sin^2 = 1
        for _, n, _ in wheels.values():
            unit[n["sin_delta"] ** 2] = 1 - n["cos_delta"] ** 2
        self.normal = tuple(sp.factor(sp.expand(sp.together(sol[N])).subs(unit)) for N in (NL, NR))
        self.normal_wheel = self._normal_wheel(S)

    def _normal_wheel(self, S):
        """One wheel's normal force in the form of its own and the other wheel's quantities (mirror symmetry).

        The wheelset mirrored in its vertical centre plane swaps the wheels and reverses lateral forces, so
        N_right is N_left with left and right swapped and F_y -> -F_y. Written with each wheel's signed lateral
        force sigma_i F_y,i (``w_side_Fy``), one expression gives both wheels' normal forces from arrays that
        stack the wheels (the other wheel's quantities: the same arrays reversed); checked here to be both.
        """
        left, right = self.wheels["left"][1], self.wheels["right"][1]
        own = {"Fy": S("side_Fy", **_R), "r": self.r, "cos_delta": self.cos, "sin_delta": self.sin, "e_c": self.e_c}
        other = {k: S(f"{k}_other", **_R) for k in ("r", "cos_delta", "sin_delta", "e_c")}
        other["Fy"] = S("side_Fy_other", **_R)
        sub = {left[k]: own[k] for k in own} | {right[k]: other[k] for k in other}
        sub[left["Fy"]], sub[right["Fy"]] = own["Fy"], -other["Fy"]
        expr = self.normal[0].subs(sub, simultaneous=True)
        for side, tag, mate in ((1, "left", "right"), (-1, "right", "left")):
            back = {own[k]: self.wheels[tag][1][k] for k in own} | {other[k]: self.wheels[mate][1][k] for k in other}
            back[own["Fy"]] = side * self.wheels[tag][1]["Fy"]
            back[other["Fy"]] = -side * self.wheels[mate][1]["Fy"]
            target = self.normal[0 if side == 1 else 1]
            if sp.cancel(expr.subs(back, simultaneous=True) - target) != 0:
                raise ModelError(f"the normal force of one wheel is not the {tag} wheel's (mirror symmetry)")
        return expr


@functools.cache
def formulation() -> Formulation:
    """The one formulation (built once per process)."""
    return Formulation()


@functools.cache
def _generic_linearisation() -> tuple[dict, tuple[sp.Expr, sp.Expr]]:
    """Q_y, Q_psi of the formulation with conical geometry and Kalker's linear law, linearised at 0,
    in generic symbols (the roles of :data:`ROLES` and the state); built once per process."""
    F = formulation()
    g = {name: sp.Symbol(f"g_{name}", **_R) for name in ROLES if name != "angle_slope"}
    st = {name: sp.Symbol(f"g_{name}", **_R) for name in ("y", "psi", "eta", "y_dot", "psi_dot")}
    eps = sp.Symbol("eps", positive=True)
    u = st["y"] - st["eta"]
    Q, r0, e, gamma = g["wheel_load"], g["rolling_radius"], g["half_gauge"], g["conicity"]
    a = angle_slope(Q, g["f23"], r0, g["lateral_stiffness"])
    normals, per_wheel = {F.Q: Q}, {}
    for tag, (side, names, _) in F.wheels.items():
        delta = sp.atan(side * a * u)
        geo = {F.r: r0 + side * gamma * u, F.cos: sp.cos(delta), F.sin: sp.sin(delta), F.e_c: e}
        geo.update({F.sigma: side, F.roll_rate: 0})
        state = {F.y_dot: st["y_dot"], F.psi: st["psi"], F.psi_dot: st["psi_dot"], F.r0: r0, F.s: g["yaw_spin"]}
        xi_x, xi_y, phi = (expr.subs(geo).subs(state) for expr in (F.xi_x, F.xi_y, F.phi))
        Fx = -g["f11"] * xi_x
        Fy = -g["f22"] * xi_y - g["f23"] * phi
        Mz = g["f23"] * xi_y - g["f33"] * phi
        per_wheel[tag] = (geo, Fx, Fy, Mz)
        normals.update({names["Fy"]: Fy, names["r"]: geo[F.r], names["e_c"]: e})
        normals.update({names["cos_delta"]: geo[F.cos], names["sin_delta"]: geo[F.sin]})
    N = dict(zip(("left", "right"), (n.subs(normals) for n in F.normal)))
    lat, yaw = sp.Integer(0), -g["yaw_stiffness"] * st["psi"]
    for tag, (geo, Fx, Fy, Mz) in per_wheel.items():
        sub = {**geo, F.N: N[tag], F.Fx: Fx, F.Fy: Fy, F.Mz: Mz}
        lat += F.lateral.subs(sub)
        yaw += F.yaw.subs(sub)
    # first order in the state: scale every state variable by eps and take d/d eps at 0
    scale = {s: eps * s for s in st.values()}
    out = tuple(sp.expand(sp.cancel(sp.diff(f.xreplace(scale), eps).subs(eps, 0))) for f in (lat, yaw))
    return {**g, **st}, out


def _linear_forces(y, psi, eta, y_dot, psi_dot, v, coeffs: dict) -> tuple[sp.Expr, sp.Expr]:
    """Q_y and Q_psi of the formulation with conical geometry and Kalker's linear law, linearised at 0."""
    symbols, forces = _generic_linearisation()
    values = {"y": y, "psi": psi, "eta": eta, "y_dot": y_dot, "psi_dot": psi_dot}
    values.update({k: coeffs[k] for k in ROLES if k != "angle_slope"})
    sub = {symbols[k]: sp.sympify(x) for k, x in values.items()}
    sub[formulation().v] = v
    return tuple(sp.expand(f.xreplace(sub)) for f in forces)


def check_linearisation(model, wheelset, y, psi, eta, law_forces: tuple[sp.Expr, sp.Expr], coeffs: dict) -> None:
    """Refuse a contact law whose linear forces are not the linearisation of the formulation.

    ``law_forces`` are the law's (Q_y, Q_psi) on the wheelset; ``coeffs`` the role -> expression of
    its contact parameters (:data:`ROLES`).
    """
    lin = _linear_forces(y, psi, eta, model.dot(y), model.dot(psi), model.v, coeffs)
    for what, mine, theirs in zip(("lateral", "yaw"), lin, law_forces):
        if sp.cancel(sp.expand(mine - theirs)) != 0:
            raise ModelError(
                f"model {model.name!r}: wheelset {wheelset!r}: the {what} force of its contact law is not the "
                f"linearisation of railhunt's wheel-rail forces (difference {sp.cancel(sp.expand(mine - theirs))})"
            )
