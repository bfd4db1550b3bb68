"""Creep laws: the tangential force of one wheel-rail contact from its creepages.

Every law takes the creepages of a contact (longitudinal ``xi_x``, lateral ``xi_y``, both
dimensionless, and spin ``phi`` in 1/m), the normal force ``N`` (N) and Kalker's linear
coefficients ``f11``, ``f22`` (N), ``f23`` (N m), ``f33`` (N m^2), and returns the force the
rail exerts on the wheel, opposing the creep, as ``(Fx, Fy, Mz)`` in N, N, N m:

    Kalker linear:  Fx = -f11 xi_x,  Fy = -f22 xi_y - f23 phi,  Mz = f23 xi_y - f33 phi

(Kalker, *Wheel-rail rolling contact theory*, Wear 144 (1991); the signs of Garg & Dukkipati,
*Dynamics of Railway Vehicle Systems*, 1984, ch. 5). The saturating laws reduce to this one for
small creepages. Inputs broadcast.
"""

from __future__ import annotations

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.creepkernel import (
    compiled,
    kalker_kernel,
    operands,
    polach_kernel,
    polach_spin_factor,
    saturate,
)

__all__ = ["LAWS", "kalker_linear", "shen_hedrick_elkins", "polach", "polach_creepage", "creep_forces"]


def kalker_linear(xi_x, xi_y, phi, N=None, *, f11, f22, f23=0.0, f33=0.0, mu=None):
    """Kalker's linear creep forces (no saturation).

    Parameters
    ----------
    xi_x, xi_y : array_like
        Longitudinal and lateral creepage (1).
    phi : array_like
        Spin creepage (1/m).
    N : array_like, optional
        Normal force (N); unused, accepted so that every law has the same signature.
    f11, f22, f23, f33 : float or array_like
        Kalker's coefficients: longitudinal, lateral (N), lateral/spin (N m), spin (N m^2).
    mu : float, optional
        Unused (no saturation).

    Returns
    -------
    Fx, Fy, Mz : ndarray
        Force on the wheel (N) and spin moment (N m), opposing the creepages.

    Examples
    --------
    >>> kalker_linear(1e-3, 0.0, 0.0, f11=1e7, f22=1e7)[0]
    array(-10000.)
    """
    xi_x, xi_y, phi = np.asarray(xi_x, dtype=float), np.asarray(xi_y, dtype=float), np.asarray(phi, dtype=float)
    Fx, Fy, Mz = kalker_kernel(xi_x, xi_y, phi, f11, f22, f23, f33)
    return np.asarray(Fx), np.asarray(Fy), np.asarray(Mz)


def shen_hedrick_elkins(xi_x, xi_y, phi, N, *, f11, f22, f23=0.0, f33=0.0, mu=0.3):
    """Kalker's linear forces saturated to the friction limit by Shen, Hedrick and Elkins.

    With the linear resultant ``F = |(Fx, Fy)|`` and ``beta = F / (mu N)``, the resultant becomes
    ``mu N (beta - beta^2/3 + beta^3/27)`` for ``beta < 3`` and ``mu N`` beyond, and both
    components (and the spin moment) are scaled by the same factor (Shen, Hedrick & Elkins,
    *A comparison of alternative creep force models for rail vehicle dynamic analysis*,
    Proc. 8th IAVSD Symposium, 1983). So ``|F| <= mu N`` always, and the law equals
    Kalker's to first order in the creepages.

    Parameters
    ----------
    xi_x, xi_y, phi, N, f11, f22, f23, f33 :
        As :func:`kalker_linear`; ``N`` is the normal force (N).
    mu : float
        Coefficient of friction.

    Returns
    -------
    Fx, Fy, Mz : ndarray

    Examples
    --------
    >>> Fx, Fy, Mz = shen_hedrick_elkins(0.1, 0.0, 0.0, 5e4, f11=1e7, f22=1e7, mu=0.3)
    >>> float(-Fx) == 0.3 * 5e4
    True
    """
    Fx, Fy, Mz = kalker_linear(xi_x, xi_y, phi, f11=f11, f22=f22, f23=f23, f33=f33)
    return saturate(Fx, Fy, Mz, np.asarray(N, dtype=float), mu)


def polach_creepage(xi_x, xi_y, phi, semi_axes=None):
    """The parts of Polach's law that do not depend on the normal force: its lateral and total creepage.

    With the semi-axes (Polach's spin formula) the lateral creepage is the spin-corrected ``xi_y + a phi``
    where it is not larger than ``xi_y`` in magnitude, else ``xi_y``, and the total creepage their resultant with
    ``xi_x``; computed once, they serve every evaluation of :func:`polach` at the same creepages (``creepage=``).

    Parameters
    ----------
    xi_x, xi_y, phi : numpy.ndarray
        As :func:`kalker_linear`.
    semi_axes : (float, float), optional
        Semi-axes a, b of the contact ellipse, m (None: no spin formula, nothing to compute).

    Returns
    -------
    tuple or None
        ``(sy_c, s_c, s_c 8 / (3 k_M a))`` (the last the spin formula's eps_M times mu N / f23, see
        the spin force in :func:`~railhunt.nonlinear.creepkernel.polach_kernel`), or None without the semi-axes.
    """
    if semi_axes is None:
        return None
    a, factor = polach_spin_factor(semi_axes)
    shape, ops = operands(xi_x, xi_y, phi)
    sy_c, s_c, spin_scale = compiled().polach_creepage(*ops, a, factor)
    return sy_c.reshape(shape), s_c.reshape(shape), spin_scale.reshape(shape)


def polach(
    xi_x,
    xi_y,
    phi,
    N,
    *,
    f11,
    f22,
    f23=0.0,
    f33=0.0,
    mu=0.3,
    k_a=1.0,
    k_s=1.0,
    semi_axes=None,
    friction_ratio=1.0,
    friction_decay=0.0,
    speed=None,
    creepage=None,
    lateral_only=False,
):
    """Polach's creep forces: a closed-form approximation of the saturated tangential force.

    The resultant of the longitudinal and lateral forces is (Polach, *A fast wheel-rail forces
    calculation computer code*, Vehicle System Dynamics 33 suppl. (1999) 728-739, eq. 7-10;
    with the reduction factors of Polach, *Creep forces in simulations of traction vehicles
    running on adhesion limit*, Wear 258 (2005) 992-1000, eq. 14-17)

        F = (2 mu N / pi) [k_a eps / (1 + (k_a eps)^2) + arctan(k_s eps)],
        eps = pi f s / (4 mu N),

    with ``f s = |(f11 xi_x, f22 xi_y)|``, the magnitude of Kalker's linear force (Polach's
    ``G pi a b c_jj s / 4`` written with Kalker's coefficients ``f_jj = G a b c_jj``). railhunt directs
    the force along Kalker's linear force (Polach: along the creepage; the same when f11 = f22), so
    that the law is exactly Kalker's for small creepages. With ``k_a = k_s = 1`` the initial
    slope is Kalker's; ``k_s <= k_a <= 1`` lower it (Polach 2005 fits them to measurements).
    The optional falling friction is
    ``mu(w) = mu [(1 - A) exp(-B w) + A]`` with ``A = friction_ratio``, ``B = friction_decay`` (s/m)
    and the slip velocity ``w = s * speed`` (Polach 2005, eq. 19).

    Spin: with ``semi_axes = (a, b)`` (m) of the contact ellipse, the lateral force from spin is
    Polach's (1999, eq. 12-16), written with ``f23 = G (ab)^(3/2) c23``; without them, the spin enters
    as the lateral creepage that gives Kalker's ``f23 phi`` (``xi_y + f23 phi / f22``), which keeps the
    linear limit exact. The spin moment is Kalker's, scaled by the same saturation as the forces.

    Parameters
    ----------
    xi_x, xi_y, phi, N, f11, f22, f23, f33 :
        As :func:`kalker_linear`.
    mu : float
        Coefficient of friction (at zero slip velocity).
    k_a, k_s : float
        Polach's reduction factors in the areas of adhesion and of slip (1 = Kalker's slope).
    semi_axes : (float, float), optional
        Semi-axes a (rolling direction) and b of the contact ellipse, m.
    friction_ratio, friction_decay : float
        A and B of the falling friction (1 and 0: constant friction).
    speed : float, optional
        Running speed (m/s), needed only with falling friction.
    creepage : tuple, optional
        :func:`polach_creepage` of the same creepages and semi-axes, computed once for several normal forces.
    lateral_only : bool, optional
        Compute only ``Fy`` (``Fx`` and ``Mz`` are None): the normal-force balance needs no more.

    Returns
    -------
    Fx, Fy, Mz : ndarray

    Examples
    --------
    >>> Fx, _, _ = polach(1e-6, 0.0, 0.0, 5e4, f11=1e7, f22=1e7)
    >>> round(float(-Fx / (1e7 * 1e-6)), 6)
    1.0
    """
    if not (type(xi_x) is type(xi_y) is type(phi) is type(N) is np.ndarray):  # (the kernel's are: no conversion)
        xi_x, xi_y, phi, N = (np.asarray(a, dtype=float) for a in (xi_x, xi_y, phi, N))
    if not (type(f11) is type(f22) is np.ndarray):
        f11, f22 = np.asarray(f11, dtype=float), np.asarray(f22, dtype=float)
    if type(f23) is not np.ndarray:
        f23 = np.asarray(f23, dtype=float)
    falling = friction_ratio != 1.0 and friction_decay != 0.0
    if falling and speed is None:
        raise RailhuntError("polach: falling friction needs the running speed (speed=...)")
    if semi_axes is None:
        creepage = None  # (no spin formula without the semi-axes)
    elif creepage is None:
        creepage = polach_creepage(xi_x, xi_y, phi, semi_axes)
    return polach_kernel(
        xi_x, xi_y, phi, N, f11, f22, f23, f33, mu, k_a, k_s, creepage, friction_ratio, friction_decay, speed,
        lateral_only,
    )  # fmt: skip


#: The creep laws by name (the CLI's ``--creep``).
LAWS = {"linear": kalker_linear, "she": shen_hedrick_elkins, "polach": polach}


def creep_forces(law: str, xi_x, xi_y, phi, N, **coefficients):
    """Forces of the law named ``law`` (``linear``, ``she``, ``polach``); see :data:`LAWS`.

    Parameters
    ----------
    law : str
        ``"linear"``, ``"she"`` (Shen-Hedrick-Elkins) or ``"polach"``.
    xi_x, xi_y : array_like
        Longitudinal and lateral creepages (dimensionless).
    phi : array_like
        Spin creepage, 1/m.
    N : array_like
        Normal force, N.
    **coefficients
        The law's keyword arguments (Kalker's f11, f22 in N, f23 in N m, f33 in N m^2, friction ``mu``, ...).

    Returns
    -------
    Fx, Fy, Mz : numpy.ndarray
        Longitudinal and lateral creep forces, N, and spin moment, N m.
    """
    try:
        fn = LAWS[law]
    except KeyError:
        raise RailhuntError(f"unknown creep law {law!r}; laws: {', '.join(LAWS)}") from None
    return fn(xi_x, xi_y, phi, N, **coefficients)
