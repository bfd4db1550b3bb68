"""The wheel-rail kernel's hand-written runtime arithmetic, compiled by Numba: the one implementation.

The creep laws (:mod:`railhunt.nonlinear.creepkernel`), the coefficients at the contact point
(:mod:`railhunt.nonlinear.pointcoefficients`) and the contact geometry's interpolation
(:mod:`railhunt.nonlinear.contactgeometry`) call these functions; the generated modules stay NumPy. Each function
takes flat contiguous float64 arrays of one length (the callers broadcast and flatten), so a function has one
signature whatever the operands' shape, and the results do not depend on it. The operations are the NumPy code's,
in its order, element by element, with the same C library functions (``hypot``, ``atan``, ``cbrt``, ``exp``,
``sin``, ``cos``), without fast-math and with NumPy's error model (a division by zero gives inf or NaN), so the
numbers are the same bits as NumPy's element-wise operations give (``np.maximum``/``np.minimum`` propagate NaN:
:func:`_max`, :func:`_min` do as well; only a NaN's sign bit may differ).

Importing this module imports Numba; the callers import it on first use (:func:`railhunt.nonlinear.creepkernel.
compiled`), so the linear analyses never load it. Numba caches the machine code beside this file (``__pycache__``,
as Python its bytecode), or where that is not writable, in its user cache directory (``~/.cache/numba``;
``NUMBA_CACHE_DIR`` overrides both); where neither is writable, each process compiles again (:func:`_compiled`).
"""

from __future__ import annotations

import math
import sys

import numpy as np
from numba import njit, types


def _compiled(fn, cache: bool = True):
    """``numba.njit`` with NumPy's error model, its machine code cached on disk where Numba finds a writable place
    (beside this file, else its user cache directory); where it finds none, or with ``cache`` False, compiled in
    each process."""
    if cache:
        try:
            return njit(cache=True, error_model="numpy")(fn)
        except RuntimeError as err:  # "cannot cache function ...: no locator available"
            if "cannot cache" not in str(err):
                raise
    return njit(error_model="numpy")(fn)


_FORMULATIONS: dict = {}


def formulation(fns) -> tuple:
    """The generated wheel-rail functions ``fns`` (``wheelrail_creepages``, ``wheelrail_normal_force``,
    ``wheelrail_forces`` of a generated module) compiled as they are, element-wise NumPy expressions: the same
    operations in the same order, so the same numbers as the module's NumPy calls give on arrays. One difference
    from NumPy called with a float: there ``v ** -1.0`` is the C library's ``pow`` (within 0.52 ulp), compiled (as
    on NumPy arrays) it is the correctly rounded ``1 / v``; so a right-hand side at one speed in about 1400 differs
    from the NumPy kernel's in its last bits, and now agrees with the linearisation's (which passes its speeds as
    an array).

    Numba caches each function's machine code beside its generated module (as :func:`_compiled`), keyed by that
    file: a model regenerated after an edit is compiled again. A module loaded from its path
    (``load_model("my_models/wagon.py")``) is not importable by its name, and Numba's cache cannot load its
    functions again (it looks for the module by name). Where such a function's code is the shipped coach17's (the
    derivation emits the same formulation into every module), coach17's compiled function serves; otherwise it is
    compiled in each process (a few seconds each). Nothing is written beside the user's file. One compiled tuple
    per tuple of functions, shared by every vehicle of the model in the process.
    """
    key = tuple(fns)
    out = _FORMULATIONS.get(key)
    if out is None:
        out = tuple(_compiled_function(fn) for fn in key)
        _FORMULATIONS[key] = out
    return out


def _compiled_function(fn):
    if _importable(fn):
        return _compiled(fn)
    import railhunt.generated.coach17 as shipped

    same = getattr(shipped, fn.__name__, None)
    if same is not None and _same_code(fn.__code__, same.__code__):
        return formulation((same,))[0]
    return _compiled(fn, cache=False)


def _importable(fn) -> bool:
    """Whether ``fn``'s module is the one imported under its name (so that Numba's cache can find it again)."""
    module = sys.modules.get(getattr(fn, "__module__", None) or "")
    return module is not None and getattr(module, "__dict__", None) is fn.__globals__


def _same_code(a, b) -> bool:
    """The same function body: bytecode, constants, names and arguments."""
    return all(
        getattr(a, k) == getattr(b, k)
        for k in ("co_code", "co_consts", "co_names", "co_varnames", "co_argcount", "co_kwonlyargcount")
    )


#: The C library's cube root, as NumPy's ``np.cbrt`` calls it (Numba's own np.cbrt is a power under fast-math).
_cbrt = types.ExternalFunction("cbrt", types.float64(types.float64))

QUARTER_PI = 0.25 * np.pi
TINY = 1e-300
NINTH_OF_THIRD = 1.0 / 27.0
THIRD = 1.0 / 3.0
_EMPTY = np.empty(0)


@_compiled
def _max(a, b):
    """``np.maximum`` of two floats: NaN if either is NaN."""
    return a if (a >= b or a != a) else b


@_compiled
def _min(a, b):
    """``np.minimum`` of two floats: NaN if either is NaN."""
    return a if (a <= b or a != a) else b


# ---- the coefficients at the contact point (PointCoefficients) --------------------------------------------------


@_compiled
def rows(kc, scales, K):
    """The creep rows ``kc`` (8, L), L = (2 ...) n_wheelset flattened with the wheelset last, times the factors
    ``scales`` (4, 2, n_wheelset): (K, 2, L / 2 ...) flattened as (K, L)."""
    L = kc.shape[1]
    nw = scales.shape[2]
    out = np.empty((K, 2, L))
    for q in range(K):
        for w in range(2):
            for i in range(L):
                out[q, w, i] = scales[q, w, i % nw] * kc[2 * q + w, i]
    return out


@_compiled
def _at(rw, i, n, spin):
    """f11, f22, f23, f33 of contact i at the normal force n from the rows ``rw`` (K, L) (f33 0.0 without spin)."""
    n13 = _cbrt(_max(n, 0.0))  # a lifted wheel has no ellipse
    n2 = n13 * n13
    f33 = 0.0
    if spin:
        f = rw[3, i] * n2
        f33 = f * f
    return rw[0, i] * n2, rw[1, i] * n2, (rw[2, i] * n2) * n13, f33


@_compiled
def at(rw, N, spin):
    """f11, f22, f23 (and f33) at the normal forces N (L,) from the rows ``rw`` (K, L): (K, L)."""
    K, L = rw.shape
    out = np.empty((K, L))
    for i in range(L):
        f11, f22, f23, f33 = _at(rw, i, N[i], spin)
        out[0, i], out[1, i], out[2, i] = f11, f22, f23
        if spin:
            out[3, i] = f33
    return out


@_compiled
def _coefficients(i, n, f11, f22, f23, f33, point, rw, spin):
    """Contact i's f11, f22, f23, f33: given, or with ``point`` at the normal force n from the rows ``rw``."""
    if point:
        return _at(rw, i, n, spin)
    return f11[i], f22[i], f23[i], f33[i]


# ---- the creep laws (creepkernel) --------------------------------------------------------------------------------


@_compiled
def kalker(xi_x, xi_y, phi, N, f11, f22, f23, f33, spin_stiffness, lateral_only, point, rw):
    """Kalker's linear forces: (Fx, Fy, Mz), Mz empty with ``lateral_only``; with ``point`` the coefficients at N
    from the rows ``rw`` (:func:`at`), else f11 ... f33."""
    L = xi_x.size
    Fx = np.empty(L)
    Fy = np.empty(L)
    Mz = np.empty(0 if lateral_only else L)
    for i in range(L):
        c11, c22, c23, c33 = _coefficients(i, N[i], f11, f22, f23, f33, point, rw, spin_stiffness)
        Fx[i] = -c11 * xi_x[i]
        Fy[i] = -(c22 * xi_y[i] + c23 * phi[i])
        if not lateral_only:
            m = c23 * xi_y[i]
            if spin_stiffness:
                m = m - c33 * phi[i]
            Mz[i] = m
    return Fx, Fy, Mz


@_compiled
def _reduction(fx, fy, n, mu):
    """SHE's factor at Kalker's linear force (fx, fy), normal force n and friction mu (creepkernel.saturate)."""
    limit = mu * n
    beta = math.hypot(fx, fy) / (limit if limit > 0.0 else math.inf)  # a lifted wheel: no saturation
    b = _min(beta, 3.0)
    return (1.0 + b * (b * NINTH_OF_THIRD - THIRD)) * 3.0 / _max(beta, 3.0)


@_compiled
def saturate(Fx, Fy, Mz, N, mu, lateral_only):
    """SHE's saturation of Kalker's forces: (Fx, Fy, Mz), Fx and Mz empty with ``lateral_only``."""
    L = Fy.size
    m = 0 if lateral_only else L
    ox, oy, om = np.empty(m), np.empty(L), np.empty(m)
    for i in range(L):
        r = _reduction(Fx[i], Fy[i], N[i], mu[i])
        oy[i] = Fy[i] * r
        if not lateral_only:
            ox[i] = Fx[i] * r
            om[i] = Mz[i] * r
    return ox, oy, om


@_compiled
def she(xi_x, xi_y, phi, N, f11, f22, f23, f33, mu, spin_stiffness, lateral_only, point, rw):
    """Shen-Hedrick-Elkins: Kalker's forces saturated, (Fx, Fy, Mz), Fx and Mz empty with ``lateral_only``; the
    coefficients as :func:`kalker`'s."""
    L = xi_x.size
    m = 0 if lateral_only else L
    ox, oy, om = np.empty(m), np.empty(L), np.empty(m)
    for i in range(L):
        c11, c22, c23, c33 = _coefficients(i, N[i], f11, f22, f23, f33, point, rw, spin_stiffness)
        fx = -c11 * xi_x[i]
        fy = -(c22 * xi_y[i] + c23 * phi[i])
        r = _reduction(fx, fy, N[i], mu[i])
        oy[i] = fy * r
        if not lateral_only:
            mz = c23 * xi_y[i]
            if spin_stiffness:
                mz = mz - c33 * phi[i]
            ox[i] = fx * r
            om[i] = mz * r
    return ox, oy, om


@_compiled
def polach_creepage(xi_x, xi_y, phi, a, factor):
    """Polach's N-independent part: (sy_c, s_c, s_c factor) (creep.polach_creepage)."""
    L = xi_x.size
    sy, sc, ss = np.empty(L), np.empty(L), np.empty(L)
    for i in range(L):
        s = xi_y[i] + phi[i] * a
        if not (abs(s) <= abs(xi_y[i])):
            s = xi_y[i]
        sy[i] = s
        sc[i] = math.hypot(xi_x[i], s)
        ss[i] = sc[i] * factor
    return sy, sc, ss


@_compiled
def polach(
    xi_x,
    xi_y,
    phi,
    N,
    f11,
    f22,
    f23,
    f33,
    mu,
    k_a,
    k_s,
    spin_formula,
    sy_c,
    s_c,
    spin_scale,
    falling,
    friction_ratio,
    friction_decay,
    speed,
    spin_stiffness,
    lateral_only,
    point,
    rw,
):
    """Polach's law (creepkernel.polach_kernel): (Fx, Fy, Mz), Fx and Mz empty with ``lateral_only``.

    ``sy_c``, ``s_c``, ``spin_scale``: polach_creepage's with the spin formula (else unused); the coefficients as
    :func:`kalker`'s.

    The spin formula's lateral force is Polach's (1999, eq. 12-16), written with f23 = G (ab)^(3/2) c23 and
    ``spin_scale = s_c 8 / (3 k_M a)``: Polach's ``F_yS = -(9/16) a mu N k_M [eps_M (-d^3/3 + d^2/2 - 1/6) +
    sqrt((1 - d^2)^3)/3] phi / s_c``, ``d = (eps_M^2 - 1)/(eps_M^2 + 1)``, ``eps_M = 8 f23 s_c / (3 k_M a mu N)``,
    ``k_M = 1 + 6.3 (1 - exp(-a/b))``, simplifies exactly: with ``w = 1/(1 + eps_M^2)``, ``d = 1 - 2w`` and
    ``1 - d^2 = 4 eps_M^2 w^2``, the bracket is ``eps_M (2/3) w^2``, so that ``F_yS = -f23 phi / (1 + eps_M^2)^2``:
    Kalker's linear spin force, reduced as the creepage saturates the contact (no division by s_c; a test checks
    it against Polach's form)."""
    L = xi_x.size
    m = 0 if lateral_only else L
    ox, oy, om = np.empty(m), np.empty(L), np.empty(m)
    for i in range(L):
        c11, c22, c23, c33 = _coefficients(i, N[i], f11, f22, f23, f33, point, rw, spin_stiffness)
        gx = c11 * xi_x[i]
        if spin_formula:
            sy = sy_c[i]
            gy = c22 * xi_y[i]
        else:
            num = c23 * phi[i]  # an unloaded wheel (f22 = 0) has no spin creepage
            sy = xi_y[i] + (num / c22 if c22 != 0.0 else 0.0)
            gy = c22 * sy
        linear = math.hypot(gx, gy)
        mu_eff = mu[i]
        if falling:
            sc = s_c[i] if spin_formula else math.hypot(xi_x[i], sy)
            mu_eff = mu[i] * ((1.0 - friction_ratio) * math.exp(-friction_decay * sc * speed) + friction_ratio)
        limit = mu_eff * N[i]
        eps = _max(linear * QUARTER_PI / limit, TINY)
        ke = eps if k_a == 1.0 else k_a * eps
        scale = (ke / (1.0 + ke * ke) + math.atan(eps if k_s == 1.0 else k_s * eps)) / (eps + eps)
        fy = scale * gy
        if spin_formula:
            e = spin_scale[i] * c23 / limit
            P = 1.0 + e * e
            fy = fy + (c23 * phi[i]) / (P * P)
        oy[i] = -fy
        if not lateral_only:
            ox[i] = -(scale * gx)
            mz = c23 * xi_y[i]
            if spin_stiffness:
                mz = mz - c33 * phi[i]
            om[i] = mz * scale
    return ox, oy, om


# ---- the contact geometry (contactgeometry.Geometry) ---------------------------------------------------------------


@_compiled
def table(u, coef, uniform, y, inv_h, h, derivative, trig_from, trig_rows):
    """The rows of a table's cubics ``coef`` (4, rows, m + 1) at u (L,): (rows + 2 trig_rows, L).

    A uniform table locates u as (u - y_0) / h clamped to [0, m] (the padded interval m gives the end value),
    another by bisection, clamped to the table. ``derivative``: d/du of the rows (zero beyond the table);
    ``trig_rows`` > 0: the cosines and sines of rows ``trig_from`` ... appended."""
    nr = coef.shape[1]
    L = u.size
    m = y.size - 1
    y0, y1 = y[0], y[m]
    out = np.empty((nr + 2 * trig_rows, L))
    for i in range(L):
        ui = u[i]
        if uniform:
            x = ui - y0
            x *= inv_h
            x = _max(x, 0.0)
            x = _min(x, float(m))
            if x != x:  # NaN: no interval
                out[:, i] = np.nan
                continue
            kf = math.floor(x)  # x >= 0: np.modf's integer part (x - k is exact)
            s = x - kf
            s *= h
            k = int(kf)
        else:
            k = np.searchsorted(y, ui) - 1
            k = min(max(k, 0), m - 1)
            s = _min(_max(ui, y0), y1) - y[k]
        for r in range(nr):
            if derivative:
                d = (3.0 * coef[0, r, k] * s + 2.0 * coef[1, r, k]) * s + coef[2, r, k]
                out[r, i] = d if (ui >= y0 and ui <= y1) else 0.0
            else:
                v = coef[0, r, k] * s
                v += coef[1, r, k]
                v *= s
                v += coef[2, r, k]
                v *= s
                v += coef[3, r, k]
                out[r, i] = v
        for t in range(trig_rows):
            out[nr + t, i] = math.cos(out[trig_from + t, i])
            out[nr + trig_rows + t, i] = math.sin(out[trig_from + t, i])
    return out


@_compiled
def conical(u, r0, gamma, slope, trig):
    """Conical wheels at u (L,), r0, gamma, slope (L,): r_L, r_R, r_L, delta_L, delta_R, delta_L and, with ``trig``,
    the cosines and the sines of the three angles: (6 or 12, L)."""
    L = u.size
    out = np.empty((12 if trig else 6, L))
    for i in range(L):
        gu = gamma[i] * u[i]
        rl = r0[i] + gu
        d = math.atan(slope[i] * u[i])
        out[0, i] = rl
        out[1, i] = r0[i] - gu
        out[2, i] = rl
        out[3, i] = d
        out[4, i] = -d
        out[5, i] = d
        if trig:
            c, sn = math.cos(d), math.sin(d)
            cr, sr = math.cos(-d), math.sin(-d)
            out[6, i], out[7, i], out[8, i] = c, cr, c
            out[9, i], out[10, i], out[11, i] = sn, sr, sn
    return out


# ---- the kernel's entries: the operands shared by a law's calls at one state packed once ---------------------------


@_compiled
def pack(xi_x, xi_y, phi, f11, f22, f23, f33, mu, spin_formula, a, factor):
    """The operands of a law's calls at these creepages, (11, L): xi_x, xi_y, phi, f11, f22, f23, f33, mu and, with
    Polach's ``spin_formula``, :func:`polach_creepage`'s (sy_c, s_c, spin_scale) at a and ``factor`` (else zeros)."""
    L = xi_x.size
    P = np.zeros((11, L))
    P[0], P[1], P[2], P[3], P[4], P[5], P[6], P[7] = xi_x, xi_y, phi, f11, f22, f23, f33, mu
    if spin_formula:
        sy, sc, ss = polach_creepage(xi_x, xi_y, phi, a, factor)
        P[8], P[9], P[10] = sy, sc, ss
    return P


@_compiled
def polach_packed(P, N, rw, k_a, k_s, spin_formula, falling, friction_ratio, friction_decay, speed, spin_stiffness,
                  lateral_only, point):  # fmt: skip
    """:func:`polach` of the operands :func:`pack` packed."""
    return polach(
        P[0], P[1], P[2], N, P[3], P[4], P[5], P[6], P[7], k_a, k_s, spin_formula, P[8], P[9], P[10], falling,
        friction_ratio, friction_decay, speed, spin_stiffness, lateral_only, point, rw,
    )  # fmt: skip


@_compiled
def she_packed(P, N, rw, spin_stiffness, lateral_only, point):
    """:func:`she` of the operands :func:`pack` packed."""
    return she(P[0], P[1], P[2], N, P[3], P[4], P[5], P[6], P[7], spin_stiffness, lateral_only, point, rw)


@_compiled
def kalker_packed(P, N, rw, spin_stiffness, lateral_only, point):
    """:func:`kalker` of the operands :func:`pack` packed."""
    return kalker(P[0], P[1], P[2], N, P[3], P[4], P[5], P[6], spin_stiffness, lateral_only, point, rw)
