"""Kalker's coefficients at the contact point, from the contact ellipse of a table geometry.

A table geometry with the contact ellipse (from the profiles' curvatures, or a table file's ellipse columns;
:mod:`railhunt.contact.pointwise`) carries, per node and wheel, f11 / N^(2/3), f22 / N^(2/3), f23 / N and
a b / N^(2/3) of the Hertz ellipse and Kalker's c_ij (Kalker 1967, 1990; the practice of Shen, Hedrick & Elkins
1983 and of Iwnicki (ed.) 2006, ch. 7), interpolated with the geometry in the same gather
(:class:`railhunt.nonlinear.contactgeometry.Geometry`). Hertz's a b grows as N^(2/3) at a fixed a/b, so at the
normal force N of the evaluation f11, f22 ~ N^(2/3), f23 ~ N and f33 = G (ab)^2 c33 ~ N^(4/3) (c33 held at its
centred value: railhunt has no c33). The mode says what is applied (``COEFFICIENT_MODES``):

- ``"scaled"`` (the default): f_ij(u, N) = f_ij,given f_ij,HK(u, N) / f_ij,HK(0, N0), N0 the normal forces at
  rest in the centred position: the model's (or the given) coefficients there, the Hertz-Kalker variation
  elsewhere. At rest the centred wheels already creep (spin from the contact angle, and r(0) != r0), so the
  linearisation at the centre gains the terms (d f / du) xi_0: on S1002/60E1 the Hopf point moves from 35.86
  to 36.46 m/s. On conical wheels (no ellipse) nothing changes and the linear model is exact;
- ``"absolute"``: the Hertz-Kalker values themselves (``--coefficients contact``, a table with G);
- ``"constant"``: the given coefficients everywhere (before issue 22 item 1).

A wheel with N <= 0 has no ellipse (its coefficients are zero).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railhunt.errors import RailhuntError
from railhunt.nonlinear.contactgeometry import Geometry
from railhunt.nonlinear.creepkernel import AtRows, compiled

__all__ = ["COEFFICIENT_MODES", "PointCoefficients", "varies", "point_coefficients", "contact_coefficients"]

#: How Kalker's coefficients follow the contact point: ``scaled`` (the given centred coefficients times the
#: Hertz-Kalker variation), ``absolute`` (the Hertz-Kalker values of the table), ``constant`` (the given ones).
COEFFICIENT_MODES = ("scaled", "absolute", "constant")


def varies(mode: str, geometry: Geometry) -> bool:
    """Whether the coefficients follow the contact point in ``mode`` on ``geometry`` (a mode it cannot give refused).

    Parameters
    ----------
    mode : str
        One of ``COEFFICIENT_MODES``.
    geometry : Geometry
        The contact geometry.

    Returns
    -------
    bool
        True where the geometry has the ellipse and the mode is not ``"constant"``.
    """
    if mode not in COEFFICIENT_MODES:
        raise RailhuntError(f"unknown coefficient mode {mode!r}; modes: {', '.join(COEFFICIENT_MODES)}")
    if mode == "absolute" and not (geometry.creep is not None and geometry.creep_absolute):
        raise RailhuntError(
            f"contact {geometry.name}: the coefficients at the contact point need the ellipse and a shear modulus "
            "(--wheel/--rail, or --contact-table with a_*, b_*, c11_* ... and --shear-modulus)"
        )
    return mode != "constant" and geometry.creep is not None


@dataclass(frozen=True, eq=False)
class PointCoefficients:
    """The factors of the coefficients at the contact point: f_ij = s_ij k_ij(u) N^p (module docstring).

    Attributes
    ----------
    scales : numpy.ndarray
        (4, 2, n_wheelset): the factors s of f11, f22, f23 and sqrt(f33), left and right wheel.
    spin : bool
        Whether any f33 is nonzero (else the laws get none).
    """

    scales: np.ndarray
    spin: bool

    def __post_init__(self):
        object.__setattr__(self, "_scales", np.ascontiguousarray(self.scales, dtype=float))

    def rows(self, kc, ndim: int) -> np.ndarray:
        """The geometry's creep rows ``kc`` (8, ...) times the factors: (4 or 3, 2, ...) for f11, f22, f23, sqrt(f33).

        Parameters
        ----------
        kc : numpy.ndarray
            :meth:`Geometry.creeps` at u of ``ndim`` dimensions, the wheelset last.
        ndim : int
            Dimensions of u (1: one state, 2: a batch).

        Returns
        -------
        numpy.ndarray
            The scaled rows (without sqrt(f33) where no f33 is nonzero).
        """
        K = 4 if self.spin else 3
        shape = kc.shape[1:]
        kc = np.ascontiguousarray(kc, dtype=float).reshape(8, -1)
        return compiled().rows(kc, self._scales, K).reshape((K, 2) + shape)

    def at(self, rows, N) -> dict:
        """f11, f22, f23 (and f33) at the contact point and normal forces ``N``; ``rows`` from :meth:`rows`.

        Parameters
        ----------
        rows : numpy.ndarray
            :meth:`rows` at the contact point.
        N : numpy.ndarray
            Normal forces (2, ...), N.

        Returns
        -------
        dict
            The creep law's coefficients, N, N m and N m^2.
        """
        return self.bind(rows).coefficients(N)

    def bind(self, rows) -> AtRows:
        """The rows of :meth:`rows` as the laws' call takes them (the coefficients at its normal forces)."""
        return AtRows(rows.reshape(rows.shape[0], -1), self.spin)


def point_coefficients(mode: str, geometry: Geometry, coefficients: dict, N0) -> PointCoefficients:
    """The coefficients' factors of ``mode`` on a geometry with the ellipse, given the centred normal forces at rest.

    Parameters
    ----------
    mode : str
        ``"scaled"`` or ``"absolute"``.
    geometry : Geometry
        A table geometry with its creep rows.
    coefficients : dict
        The given f11, f22, f23, f33 per wheelset (N, N m, N m^2).
    N0 : numpy.ndarray
        (2, n_wheelset): the normal forces at rest in the centred position, N.

    Returns
    -------
    PointCoefficients
        The factors.
    """
    nw = N0.shape[-1]
    k0 = geometry.creeps(np.zeros(1))[:, 0]  # (8,) at the centred position
    n0 = N0 ** (2.0 / 3.0)
    f = {k: np.broadcast_to(np.asarray(coefficients.get(k, 0.0), float), (nw,)) for k in ("f11", "f22", "f23", "f33")}
    if mode == "scaled":  # the model's coefficients at rest in the centred position
        s11 = f["f11"] / (k0[0:2, None] * n0)
        s22 = f["f22"] / (k0[2:4, None] * n0)
        s23 = f["f23"] / (k0[4:6, None] * N0)
    else:
        s11 = s22 = s23 = np.ones((2, nw))
    s33 = np.sqrt(f["f33"]) / (k0[6:8, None] * n0)  # f33 = G (ab)^2 c33, c33 held at the centre's
    return PointCoefficients(scales=np.stack([s11, s22, s23, s33]), spin=bool(np.any(f["f33"] != 0)))


def contact_coefficients(geometry: Geometry, wheel_load) -> dict:
    """Kalker's f11, f22, f23 of a geometry's ellipse at the centred position under the static load, per wheelset.

    The mean of the two wheels at u = 0 under N = Q / cos(delta) (the centred coefficients of
    ``--coefficients contact --coefficient-variation constant``).

    Parameters
    ----------
    geometry : Geometry
        A table geometry with its ellipse and a shear modulus.
    wheel_load : numpy.ndarray
        Static wheel load Q per wheelset, N.

    Returns
    -------
    dict
        ``f11``, ``f22`` (N) and ``f23`` (N m), arrays over the wheelsets.
    """
    if geometry.creep is None or not geometry.creep_absolute:
        raise RailhuntError(f"contact {geometry.name}: no contact ellipse with a shear modulus for its coefficients")
    k0 = geometry.creeps(np.zeros(1))[:, 0]
    N0 = np.asarray(wheel_load, float) / np.cos(geometry(np.zeros(1))[2:, 0])[:, None]
    n0 = N0 ** (2.0 / 3.0)
    return {
        "f11": (k0[0:2, None] * n0).mean(axis=0),
        "f22": (k0[2:4, None] * n0).mean(axis=0),
        "f23": (k0[4:6, None] * N0).mean(axis=0),
    }
