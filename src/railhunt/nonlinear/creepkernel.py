"""The creep laws' arithmetic on arrays: the one implementation behind :mod:`railhunt.nonlinear.creep`'s laws.

These functions broadcast their operands to one shape and call the laws' compiled arithmetic
(:mod:`railhunt.nonlinear.compiled`, imported with Numba on first use by :func:`compiled`) on them flat; the
wheel-rail kernel (:mod:`railhunt.nonlinear.lawcall`) calls the compiled laws directly, with its operands packed once
per evaluation. The formulas and their sources are the laws' (Kalker 1991; Shen, Hedrick & Elkins 1983; Polach 1999,
2005), documented in :mod:`railhunt.nonlinear.creep`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

__all__ = [
    "AtRows",
    "compiled",
    "law_constants",
    "kalker_kernel",
    "saturate",
    "polach_spin_factor",
    "polach_kernel",
]


_COMPILED = None
_F8 = np.dtype(float)
#: The rows argument of the compiled laws when the coefficients are given (no rows).
NO_ROWS = np.empty((0, 0))


class AtRows(NamedTuple):
    """The coefficients at the contact point as the laws' call takes them: the rows (K, L) of
    :meth:`~railhunt.nonlinear.pointcoefficients.PointCoefficients.rows`, flat, the law evaluating f11 ... at its
    normal forces N (:func:`railhunt.nonlinear.compiled.at`) in the same call.

    Attributes
    ----------
    rows : numpy.ndarray
        (3 or 4, L): the scaled rows of f11, f22, f23 (and sqrt(f33)) of the L contacts.
    spin : bool
        Whether the rows include f33's.
    """

    rows: np.ndarray
    spin: bool

    def coefficients(self, N) -> dict:
        """f11, f22, f23 (and f33) at the normal forces N by name, N.shape each."""
        shape = N.shape
        f = compiled().at(self.rows, flat(N, shape), self.spin)
        out = {"f11": f[0].reshape(shape), "f22": f[1].reshape(shape), "f23": f[2].reshape(shape)}
        if self.spin:
            out["f33"] = f[3].reshape(shape)
        return out


def compiled():
    """:mod:`railhunt.nonlinear.compiled`, imported (with Numba) on first use: the linear analyses never load it."""
    global _COMPILED
    if _COMPILED is None:
        from railhunt.nonlinear import compiled as module

        _COMPILED = module
    return _COMPILED


def flat(a, shape):
    """``a`` broadcast to ``shape`` as a flat, contiguous, writable float64 array (a view of ``a`` where it is one):
    the compiled functions' one operand type."""
    if type(a) is np.ndarray and a.shape == shape and a.dtype is _F8 and a.flags.carray:
        return a.reshape(-1)
    return np.array(np.broadcast_to(np.asarray(a, dtype=float), shape), dtype=float).reshape(-1)


def operands(*arrays):
    """The common shape of ``arrays`` and each as :func:`flat` of it (views where the arrays are the kernel's)."""
    a0 = arrays[0]
    shape = a0.shape if type(a0) is np.ndarray else np.shape(a0)
    out = []
    for a in arrays:  # the kernel's operands: float64 arrays of one shape, contiguous (flags.carray: and writable)
        if type(a) is not np.ndarray or a.shape != shape or a.dtype is not _F8 or not a.flags.carray:
            break
        out.append(a.reshape(-1))
    else:
        return shape, out
    shape = np.broadcast_shapes(*(np.shape(b) for b in arrays))
    return shape, [flat(a, shape) for a in arrays]


def _shaped(a, shape):
    """A compiled function's flat result at the operands' shape (a NumPy scalar for 0-d operands, as NumPy's
    arithmetic of 0-d arrays gives)."""
    return a.reshape(shape) if shape else a[0]


def _spin_stiffness(f33) -> bool:
    return not (isinstance(f33, float) and f33 == 0.0)  # (the paper's law has no spin stiffness: skip it)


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
        At the operands' broadcast shape.
    """
    spin = _spin_stiffness(f33)
    shape, ops = operands(xi_x, xi_y, phi, f11, f22, f23, f33 if spin else xi_x)  # (xi_x: unused)
    Fx, Fy, Mz = compiled().kalker(*ops[:3], ops[0], *ops[3:], spin, bool(lateral_only), False, NO_ROWS)
    return _shaped(Fx, shape), _shaped(Fy, shape), (None if lateral_only else _shaped(Mz, shape))


def law_constants(shape, mu: float) -> dict:
    """The friction coefficient ``mu`` as an array of ``shape`` (``{"mu": ...}``): the kernel's operands are arrays of
    one shape.

    Parameters
    ----------
    shape : tuple of int
        The shape of the kernel's operands.
    mu : float
        Coefficient of friction.

    Returns
    -------
    dict
        ``mu`` at ``shape``.
    """
    return {"mu": np.full(shape, mu, dtype=float)}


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


def saturate(Fx, Fy, Mz, N, mu):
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

    Returns
    -------
    Fx, Fy, Mz : numpy.ndarray
        The saturated forces (Fx and Mz None when ``Mz`` is None).
    """
    lateral_only = Mz is None
    shape, ops = operands(Fx, Fy, Fy if lateral_only else Mz, N, mu)
    ox, oy, om = compiled().saturate(*ops, lateral_only)
    if lateral_only:  # (only F_y wanted)
        return None, _shaped(oy, shape), None
    return _shaped(ox, shape), _shaped(oy, shape), _shaped(om, shape)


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

    Returns
    -------
    Fx, Fy, Mz : numpy.ndarray
    """
    falling = friction_ratio != 1.0 and friction_decay != 0.0
    spin = _spin_stiffness(f33)
    spin_formula = creepage is not None
    parts = creepage if spin_formula else ()
    shape, ops = operands(xi_x, xi_y, phi, N, f11, f22, f23, f33 if spin else xi_x, mu, *parts)  # (xi_x: unused)
    if not spin_formula:
        ops += ops[:3]  # (unused)
    ox, oy, om = compiled().polach(
        *ops[:9], float(k_a), float(k_s), spin_formula, *ops[9:], falling, float(friction_ratio),
        float(friction_decay), float(speed) if falling else 0.0, spin, bool(lateral_only), False, NO_ROWS,
    )  # fmt: skip
    if lateral_only:
        return None, _shaped(oy, shape), None
    return _shaped(ox, shape), _shaped(oy, shape), _shaped(om, shape)
