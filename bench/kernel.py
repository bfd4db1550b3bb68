"""The parts of one evaluation of the nonlinear vehicle's wheel-rail forces, timed one by one (issue 22, item 7).

``bench_vehicle`` prints these rows below the right-hand side: where the time of one right-hand side goes. Each part
is called with the arguments the kernel (``railhunt.nonlinear.wheelrail.WheelRail._kernel``) gives it at the bench's
state; the parts run on arrays of the eight contact points (four wheelsets, two wheels), compiled by Numba
(:mod:`railhunt.nonlinear.compiled`), so their time is the calls' overhead more than their arithmetic.
"""

from __future__ import annotations

__all__ = ["kernel_parts"]


def kernel_parts(veh, x, v: float, timer) -> list[tuple[str, float, int]]:
    """The kernel's parts at state ``x`` and speed ``v``: (label, seconds per call, calls per evaluation).

    ``timer(fn)`` times one call of ``fn`` (s). Private attributes of the wheel-rail object are read here (a bench,
    not an API): the kernel's own arguments, so that each part is timed on arrays of the shapes it sees (the law
    and the coefficients after the first at the first guess N = Q / cos(delta), not at the solved normal forces:
    the same operations). Not timed here, and so in the rest: the track inputs' gather (the bench's are zero).
    """
    wr = veh.wheelrail
    creepages, normal_force, contact_forces = wr._formulation  # (compiled, as the kernel calls them)
    w = wr._gather(x, wr._xidx, 4)
    y, psi, yd, psid = w
    u = y[0]
    k = wr._constants(y.shape)
    g, extra, kc, c3, s3 = wr.geometry.wheels_trig(u)
    r, c, sn = g[:2], c3[:2], s3[:2]
    e_c, e_o, roll_rate = (k["e"], k["e"], k["zero"]) if extra is None else (extra[:2], extra[1:3], extra[3:] * yd)
    cargs = (k["side"], v, yd, psi, psid, roll_rate, r, c, sn, e_c, k["r0"], k["spin"])
    xi_x, xi_y, phi = creepages(*cargs)
    call, lc = wr._call, k["law"]
    N = k["Q"] / c
    coefficients = k["coefficients"]
    again = wr._vary or wr.law != "linear"  # the law depends on N: evaluated again at the normal forces
    later = int(wr.normal_iterations) if again else 0  # the fixed-point steps after the first guess
    parts = [("gather the wheelsets' states", lambda: wr._gather(x, wr._xidx, 4), 1)]
    parts.append(("contact geometry, the angles' cosines and sines", lambda: wr.geometry.wheels_trig(u), 1))
    parts.append(("creepages (generated)", lambda: creepages(*cargs), 1))
    if wr._vary:
        parts.append(("the coefficient table's rows", lambda: wr._point.rows(kc, u.ndim), 1))
        coefficients = wr._point.bind(wr._point.rows(kc, u.ndim))  # (the law evaluates them at its N)
    prepared = call.prepare(xi_x, xi_y, phi, lc, v, coefficients)
    parts.append(
        (
            "the law's operands packed, its part independent of N",
            lambda: call.prepare(xi_x, xi_y, phi, lc, v, coefficients),
            1,
        )
    )

    def law(lateral_only):
        return lambda: call(xi_x, xi_y, phi, N, coefficients, lc, prepared, lateral_only)

    if again:  # the first guess needs the lateral force only
        parts.append((f"creep law ({wr.law}), lateral force only", law(True), 1))
    parts.append((f"creep law ({wr.law})", law(False), max(1, later)))
    Fx, Fy, Mz = call(xi_x, xi_y, phi, N, coefficients, lc, prepared, False)
    sF = k["side3"] * Fy[[0, 1, 0]]
    nargs = (k["Q"], sF[:2], sF[1:], r, g[1:3], c, sn, c3[1:], s3[1:], e_c, e_o)
    parts.append(("normal forces (generated)", lambda: normal_force(*nargs), max(1, later)))
    fargs = (k["side"], N, Fx, Fy, Mz, c, sn, e_c)
    parts.append(("forces on the wheelsets (generated)", lambda: contact_forces(*fargs), 1))
    return [(label, timer(fn), calls) for label, fn, calls in parts]
