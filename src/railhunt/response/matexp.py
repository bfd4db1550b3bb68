"""The matrix exponential by scaling and squaring with the degree-13 Pade approximant, in NumPy alone.

Higham, "The scaling and squaring method for the matrix exponential revisited", SIAM J. Matrix
Anal. Appl. 26 (2005) 1179-1193, Algorithm 2.3 with m = 13 for every norm (theta_13 = 5.371920351148152,
the coefficients b_0..b_13 of Table 2.2's approximant): A is scaled by 2**-s so that its 1-norm is at
most theta_13, r_13(A) = (V - U)^-1 (V + U) is formed from the even and odd parts, and squared s times.
The time-response solvers use it so that a simulation does not import SciPy.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["expm"]

_THETA_13 = 5.371920351148152
_B = (
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
)


def expm(A: np.ndarray) -> np.ndarray:
    """e^A of a square real or complex matrix.

    Parameters
    ----------
    A : numpy.ndarray
        Square matrix, n x n.

    Returns
    -------
    numpy.ndarray
        The matrix exponential, to about the accuracy of :func:`scipy.linalg.expm`.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(expm(np.array([[0.0, 1.0], [-1.0, 0.0]])), 12).tolist()  # a rotation by 1 rad
    [[0.540302305868, 0.841470984808], [-0.841470984808, 0.540302305868]]
    """
    A = np.asarray(A)
    n = A.shape[0]
    norm = float(np.abs(A).sum(axis=0).max()) if n else 0.0
    s = max(0, math.ceil(math.log2(norm / _THETA_13))) if norm > _THETA_13 else 0
    A = A / 2.0**s
    eye = np.eye(n)
    A2 = A @ A
    A4 = A2 @ A2
    A6 = A2 @ A4
    b = _B
    U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2) + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
    V = A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye
    R = np.linalg.solve(V - U, V + U)
    for _ in range(s):
        R = R @ R
    return R
