"""The creep laws' arithmetic on arrays: the one implementation behind :mod:`railhunt.nonlinear.creep`'s laws.

:mod:`railhunt.nonlinear.creep`'s public laws convert their operands and call these functions with the scalars
:data:`SCALARS`; the wheel-rail kernel (:mod:`railhunt.nonlinear.lawcall`) calls them on its arrays with the same
scalars as arrays of the operands' shape (:func:`law_constants`): the same operations on the same values, so the
same numbers, at a lower cost per NumPy call. The formulas and their sources are the laws' (Kalker 1991; Shen,
Hedrick & Elkins 1983; Polach 1999, 2005), documented in :mod:`railhunt.nonlinear.creep`.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["SCALARS", "law_constants", "kalker_kernel", "saturate", "she_kernel", "polach_spin_factor", "polach_kernel"]


def kalker_kernel(xi_x, xi_y, phi, f11, f22, f23, f33, lateral_only=False):
    """Kalker's linear forces of arrays, without conversions (:func:`~railhunt.nonlinear.creep.kalker_linear`'s).

    Parameters
    ----------
    xi_x, xi_y, phi, f11, f22, f23, f33 : numpy.ndarray or float
        As :func:`~railhunt.nonlinear.creep.kalker_linear` (``f33`` 0.0: no spin stiffness).
    lateral_only : bool, optional
        Fx and Fy only (``Mz`` None).

    Returns
    -------
    Fx, Fy, Mz : numpy.ndarray
    """
    Fx = -f11 * xi_x
    Fy = -(f22 * xi_y + f23 * phi)
    if lateral_only:
        return Fx, Fy, None
    Mz = f23 * xi_y
    if not (isinstance(f33, float) and f33 == 0.0):  # (the paper's law has no spin stiffness: skip it)
        Mz = Mz - f33 * phi
    return Fx, Fy, Mz


#: The scalars of the laws' arithmetic (:func:`law_constants` gives them as arrays of the operands' shape).
SCALARS = {
    "zero": 0.0,
    "one": 1.0,
    "three": 3.0,
    "ninth_of_third": 1.0 / 27.0,
    "third": 1.0 / 3.0,
    "inf": np.inf,
    "quarter_pi": 0.25 * np.pi,
    "tiny": 1e-300,
}


def law_constants(shape, mu: float, semi_axes=None) -> dict:
    """The laws' scalars (and ``mu``, Polach's ``a`` and spin factor) as arrays of ``shape``: the same values, so the
    same results, for the wheel-rail kernel, whose small operands cost NumPy more beside a Python scalar.

    Parameters
    ----------
    shape : tuple of int
        The shape of the kernel's operands.
    mu : float
        Coefficient of friction.
    semi_axes : (float, float), optional
        Polach's semi-axes of the contact ellipse, m.

    Returns
    -------
    dict
        Arrays of ``shape`` by name.
    """
    values = dict(SCALARS, mu=mu)
    if semi_axes is not None:
        a, factor = polach_spin_factor(semi_axes)
        values.update(a=a, spin_factor=factor)
    return {name: np.full(shape, value, dtype=float) for name, value in values.items()}


def polach_spin_factor(semi_axes):
    """Polach's a and 8 / (3 k_M a) of the semi-axes (a, b), k_M = 1 + 6.3 (1 - exp(-a/b)) (Polach 1999, eq. 16).

    Parameters
    ----------
    semi_axes : (float, float)
        Semi-axes a (rolling direction) and b of the contact ellipse, m.

    Returns
    -------
    a, factor : float
        a (m) and 8 / (3 k_M a) (1/m).
    """
    a, b = float(semi_axes[0]), float(semi_axes[1])
    k_m = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
    return a, 8.0 / (3.0 * k_m * a)


def saturate(Fx, Fy, Mz, N, mu, c=SCALARS):
    """SHE's factor: 1 - beta/3 + beta^2/27 below beta = 3, 1/beta beyond; written as p(min(beta, 3)) 3/max(beta, 3)
    (p(3) = 1/3), which is the same function without a branch.

    Parameters
    ----------
    Fx, Fy, Mz : numpy.ndarray
        Kalker's linear forces (N) and spin moment (N m); ``Mz`` None: only F_y is wanted.
    N : numpy.ndarray
        Normal force, N (a lifted wheel, N <= 0, is not saturated).
    mu : float or numpy.ndarray
        Coefficient of friction.
    c : dict, optional
        :data:`SCALARS` or :func:`law_constants` at the operands' shape.

    Returns
    -------
    Fx, Fy, Mz : numpy.ndarray
        The saturated forces (Fx and Mz None when ``Mz`` is None).
    """
    limit = mu * N
    beta = np.hypot(Fx, Fy) / np.where(limit > c["zero"], limit, c["inf"])  # a lifted wheel (N <= 0): no saturation
    three = c["three"]
    b = np.minimum(beta, three)
    reduced = (c["one"] + b * (b * c["ninth_of_third"] - c["third"])) * three / np.maximum(beta, three)
    if Mz is None:  # (only F_y wanted)
        return None, Fy * reduced, None
    return Fx * reduced, Fy * reduced, Mz * reduced


def she_kernel(xi_x, xi_y, phi, N, f11, f22, f23, f33, c, lateral_only=False):
    """Shen-Hedrick-Elkins of arrays with the scalars ``c`` (:func:`~railhunt.nonlinear.creep.shen_hedrick_elkins`'s).

    Parameters
    ----------
    xi_x, xi_y, phi, N, f11, f22, f23, f33 : numpy.ndarray or float
        As :func:`~railhunt.nonlinear.creep.shen_hedrick_elkins` (``f23``, ``f33`` may be 0.0).
    c : dict
        :func:`law_constants` at the operands' shape.
    lateral_only : bool, optional
        Compute only ``Fy`` (``Fx`` and ``Mz`` are None), the same numbers.

    Returns
    -------
    Fx, Fy, Mz : numpy.ndarray
    """
    if not lateral_only:
        Fx, Fy, Mz = kalker_kernel(xi_x, xi_y, phi, f11, f22, f23, f33)
        return saturate(Fx, Fy, Mz, N, c["mu"], c)
    Fx, Fy, _ = kalker_kernel(xi_x, xi_y, phi, f11, f22, f23, f33, True)
    return saturate(Fx, Fy, None, N, c["mu"], c)


def polach_kernel(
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
    creepage,
    friction_ratio,
    friction_decay,
    speed,
    lateral_only,
    c,
):
    """Polach's law of arrays, its options positional (:func:`~railhunt.nonlinear.creep.polach`'s arithmetic).

    Parameters
    ----------
    xi_x, xi_y, phi, N, f11, f22, f23, f33 : numpy.ndarray or float
        As :func:`~railhunt.nonlinear.creep.polach`.
    mu, k_a, k_s, friction_ratio, friction_decay, speed, lateral_only :
        As :func:`~railhunt.nonlinear.creep.polach` (``mu`` may be an array of the operands' shape).
    creepage : tuple or None
        :func:`~railhunt.nonlinear.creep.polach_creepage` at the semi-axes, or None without the spin formula.
    c : dict
        The law's scalars, :data:`SCALARS` or :func:`law_constants` at the operands' shape.

    Returns
    -------
    Fx, Fy, Mz : numpy.ndarray
    """
    falling = friction_ratio != 1.0 and friction_decay != 0.0
    spin_formula = creepage is not None
    gx = f11 * xi_x
    s_c = None
    if spin_formula:
        sy_c, s_c, spin_scale = creepage
        gy = f22 * xi_y
    else:
        num = f23 * phi  # an unloaded wheel (N = 0, so f22 = 0 with the point coefficients) has no spin creepage
        sy_c = xi_y + np.divide(num, f22, out=np.zeros(np.broadcast(num, f22).shape), where=f22 != 0)
        gy = f22 * sy_c
    linear = np.hypot(gx, gy)  # = f s of Polach, f the coefficient along the creepage
    mu_eff = mu
    if falling:
        if s_c is None:
            s_c = np.hypot(xi_x, sy_c)
        mu_eff = mu * ((1.0 - friction_ratio) * np.exp(-friction_decay * s_c * float(speed)) + friction_ratio)
    limit = mu_eff * N
    # F / (f s) as a function of eps alone, (k_a eps / (1 + (k_a eps)^2) + arctan(k_s eps)) / (2 eps): finite
    # (its limit (k_a + k_s) / 2) at zero creepage, so no case distinction is needed
    eps = np.maximum(linear * c["quarter_pi"] / limit, c["tiny"])
    ke = eps if k_a == 1.0 else k_a * eps
    scale = (ke / (c["one"] + ke * ke) + np.arctan(eps if k_s == 1.0 else k_s * eps)) / (eps + eps)
    Fy = scale * gy
    if spin_formula:
        Fy = Fy + _polach_spin(spin_scale, phi, limit, f23, c["one"])
    Fy = -Fy  # -(scale gy + F_spin): the force opposes the creepage
    if lateral_only:
        return None, Fy, None
    Fx = -(scale * gx)
    Mz = f23 * xi_y
    if not (isinstance(f33, float) and f33 == 0.0):
        Mz = Mz - np.asarray(f33) * phi
    return Fx, Fy, Mz * scale


def _polach_spin(spin_scale, phi, limit, f23, one=1.0):
    """Polach's (1999, eq. 12-16) additional lateral force from spin, with the sign reversed, written with
    f23 = G (ab)^(3/2) c23 and ``spin_scale = s_c 8 / (3 k_M a)`` (:func:`~railhunt.nonlinear.creep.polach_creepage`).

    Polach's ``F_yS = -(9/16) a mu N k_M [eps_M (-d^3/3 + d^2/2 - 1/6) + sqrt((1 - d^2)^3)/3] phi / s_c``,
    ``d = (eps_M^2 - 1)/(eps_M^2 + 1)``, ``eps_M = 8 f23 s_c / (3 k_M a mu N)``, ``k_M = 1 + 6.3 (1 - exp(-a/b))``,
    simplifies exactly: with ``w = 1/(1 + eps_M^2)``, ``d = 1 - 2w`` and ``1 - d^2 = 4 eps_M^2 w^2``, the bracket
    is ``eps_M (2/3) w^2``, so that ``F_yS = -f23 phi / (1 + eps_M^2)^2``: Kalker's linear spin force, reduced as
    the creepage saturates the contact (no division by s_c; a test checks it against Polach's form). Returns
    ``-F_yS``.
    """
    e = spin_scale * f23 / limit
    P = one + e * e
    return (f23 * phi) / (P * P)
