"""Blocks of the inverse of the bialternate sum 2A (.) I from one eigen-decomposition of A.

The map
-------
In the basis e_p ^ e_q (p > q, :func:`numpy.tril_indices` order) of
:mod:`railhunt.stability.bialternate`, 2A (.) I is the matrix of the map X -> A X + X A^T on
antisymmetric n x n matrices X, the coordinates of X being its entries X[p, q], p > q
(e_p ^ e_q = e_p e_q^T - e_q e_p^T). Solving (2A (.) I) z = vec(E) is therefore the Lyapunov-like
equation A X + X A^T = E. With A = V diag(lambda) V^-1 and U = V^-1,

    X = V [(U E U^T)_ab / (lambda_a + lambda_b)] V^T,

and for E = x ^ y the middle matrix is (U x)(U y)^T - (U y)(U x)^T. Only the rows of X at a few
states S are wanted (the pairs that touch the speed-dependent states), so the batch of the about
|S| n right-hand sides e_p ^ e_q with p in S costs O(|S|^2 n^3), as two matrix products, against
the O(N^3) = O(n^6) of factoring the matrix of order N = n(n-1)/2 (for coach17, |S| = 8 and
n = 34: 6 million real multiply-adds, against 59 million for the LU alone). The eigenvalues
come in conjugate pairs and X is real, so the sum over the second eigen-index runs over one
eigenvalue of each pair (twice the real part), and only real parts of the products are formed.

Accuracy
--------
In the e_p ^ e_q coordinates the map X -> V X V^T is the second compound C2(V) (its entries the
2 x 2 minors of V), so 2A (.) I = C2(V) diag(lambda_a + lambda_b) C2(V)^-1. The singular values of
C2(V) are the products sigma_i sigma_j of V's, so its condition number is sigma_1 sigma_2 /
(sigma_{n-1} sigma_n) <= cond(V)^2, and cond(2A (.) I) <= cond(V)^2 max|lambda_a + lambda_b| /
min|lambda_a + lambda_b| (a != b, 2-norm). :func:`pair_inverse` refuses A when that bound exceeds
``max_cond`` (the LU path's gate, 1e11, by default), and the caller then factors the bialternate sum
itself (:func:`lu_inverse_block`, an LU of order N). The square of cond(V), not the compound's
smaller condition number, also covers the error of reconstructing A from V: a defective A (V
singular, or its condition number of order 1/sqrt(eps)) and a pair summing to zero (a singular
bialternate sum) are always refused. Measured against iteratively refined LU solutions on 100
random coach17 designs, the eigen path's relative error was 8e-11 at most (1e-12 median), the LU
path's own 3e-10 (1e-11 median); tests/lyapunov_test.py checks the agreement on every shipped model.

Reference: the Bartels-Stewart idea for A X + X B = C with diagonalizable A (Golub & Van Loan,
*Matrix Computations*, 4th ed., section 7.6.3); Govaerts (SIAM 2000), section 2.4, for the
bialternate sum as this map.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

__all__ = ["PairInverse", "pair_inverse", "inverse_block", "reduced_term", "lu_inverse_block"]

_EPS = np.finfo(float).eps


@dataclass(frozen=True)
class PairInverse:
    """The eigen-decomposition of A that solves A X + X A^T = E on antisymmetric X (see the module)."""

    eigenvalues: np.ndarray  # of A, complex
    V: np.ndarray  # right eigenvectors, complex n x n
    U: np.ndarray  # V^-1
    G: np.ndarray  # 1 / (lambda_a + lambda_b), symmetric
    half: np.ndarray  # the eigen-indices b summed: one of each conjugate pair, and the real ones
    weight: np.ndarray  # 2 for a pair, 1 for a real eigenvalue
    error: float  # eps times the bound cond(V)^2 max|lambda_a + lambda_b| / min|lambda_a + lambda_b|

    def to_dict(self) -> dict:
        """The eigenvalues and the error bound (the arrays are working data).

        Returns
        -------
        dict
            ``eigenvalues`` (as [re, im] pairs) and ``error``.
        """
        lam = self.eigenvalues
        return {"eigenvalues": [[float(z.real), float(z.imag)] for z in lam], "error": float(self.error)}


def pair_inverse(A: np.ndarray, max_cond: float = 1e11) -> PairInverse | None:
    """Factor the map X -> A X + X A^T by A's eigen-decomposition, or None when that is not accurate.

    Parameters
    ----------
    A : numpy.ndarray
        Real square matrix, n x n.
    max_cond : float
        Largest accepted cond(V)^2 max|lambda_a + lambda_b| / min|lambda_a + lambda_b| (a != b, 2-norm
        condition number of the unit eigenvector matrix V), a bound on the condition number of
        2A (.) I (see the module). The default is the LU path's gate in :mod:`railhunt.stability.crossings`.

    Returns
    -------
    PairInverse or None
        None when A is defective to rounding, two eigenvalues sum to (nearly) zero, or the bound
        exceeds ``max_cond``.

    Examples
    --------
    >>> import numpy as np
    >>> pair_inverse(np.diag([1.0, 2.0, 3.0])).error < 1e-15
    True
    >>> pair_inverse(np.diag([1.0, -1.0, 3.0])) is None  # 1 + (-1) = 0: 2A (.) I is singular
    True
    """
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    lam, V = np.linalg.eig(A)
    lam, V = lam.astype(complex), V.astype(complex)
    sigma = np.linalg.svd(V, compute_uv=False)
    S = lam[:, None] + lam[None, :]
    off = ~np.eye(n, dtype=bool)
    sums = np.abs(S[off]) if n > 1 else np.ones(1)
    with np.errstate(all="ignore"):
        bound = (sigma[0] / sigma[-1]) ** 2 * sums.max() / sums.min()
    if not bound <= max_cond:  # also refuses nan and inf: a defective A, a pair summing to zero
        return None
    try:
        U = np.linalg.inv(V)
    except np.linalg.LinAlgError:
        return None
    with np.errstate(divide="ignore", invalid="ignore"):
        G = np.where(off, 1.0 / S, 0.0)  # an antisymmetric right-hand side has no diagonal: 0, not 1/(2 lambda_a)
    pair = lam.imag > 0
    half = np.flatnonzero(lam.imag >= 0)
    if 2 * pair.sum() + (lam.imag == 0).sum() != n:  # not in exact conjugate pairs: sum over every b
        half, weight = np.arange(n), np.ones(n)
    else:
        weight = np.where(pair[half], 2.0, 1.0)
    return PairInverse(lam, V, U, G, half, weight, float(_EPS * bound))


def _rows(inv: PairInverse, left: np.ndarray, out: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two terms of X[out[s], j] for A X + X A^T = x_i ^ e_q, x_i = V left[:, i] (eigen-coordinates).

    X = F(x_i, e_q) - F(e_q, x_i) with F(x, y)[s, j] = sum_ab V[s, a] x_a G_ab y_b V[j, b]. The two
    terms are returned flat (layouts [s, i, q, j] and [s, q, i, j], see :func:`_index`), each with a
    zero appended, and only the real part of each product is formed:
    Re(T Q) = [Re T, -Im T] [Re Q; Im Q], one real product of inner size 2 |half|.
    """
    V, U, h, w = inv.V, inv.U, inv.half, inv.weight
    n, m, k = V.shape[0], out.size, left.shape[1]
    Vs, Gh, Vh = V[out], inv.G[:, h], V[:, h].T[:, None, :]

    def product(T, Q):  # Re(T @ Q), flat, and a zero, written in place (no copy of the product)
        out = np.empty(T.shape[0] * Q.shape[1] + 1)
        out[-1] = 0.0
        rows = np.concatenate([T.real, -T.imag], axis=1)
        np.matmul(rows, np.concatenate([Q.real, Q.imag]), out=out[:-1].reshape(T.shape[0], Q.shape[1]))
        return out

    T1 = ((Vs[:, :, None] * left[None]).transpose(0, 2, 1) @ Gh).reshape(m * k, -1)  # [s, i, b]
    first = product(T1, ((w[:, None] * U[h])[:, :, None] * Vh).reshape(h.size, n * n))  # [b, q, j]
    T2 = ((Vs[:, :, None] * U[None]).transpose(0, 2, 1) @ Gh).reshape(m * n, -1)  # [s, q, b]
    second = product(T2, ((w[:, None] * left[h])[:, :, None] * Vh).reshape(h.size, k * n))  # [b, i, j]
    return first, second


def _index(s, i, q, j, m: int, k: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Flat positions of [s, i, q, j] in the two terms of :func:`_rows`; i = -1 points at the zero."""
    zero = i < 0
    i = np.where(zero, 0, i)
    return (
        np.where(zero, m * k * n * n, ((s * k + i) * n + q) * n + j),
        np.where(zero, m * n * k * n, ((s * n + q) * k + i) * n + j),
    )


def _pairs(states: np.ndarray, n: int):
    """The pairs (p, q), p > q, touching ``states`` (indices), and where X[p, q] sits in X[states]: (row, col, sign)."""
    P, Q = np.tril_indices(n, -1)
    pos = -np.ones(n, dtype=int)
    pos[states] = np.arange(states.size)
    keep = (pos[P] >= 0) | (pos[Q] >= 0)
    P, Q = P[keep], Q[keep]
    first = pos[P] >= 0
    return P, Q, np.where(first, pos[P], pos[Q]), np.where(first, Q, P), np.where(first, 1.0, -1.0), pos


def inverse_block(inv: PairInverse, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """(B^-1)[C, R], B = 2A (.) I, R and C the pairs touching the states ``rows`` and ``cols``.

    Parameters
    ----------
    inv : PairInverse
        From :func:`pair_inverse` of A.
    rows, cols : numpy.ndarray of bool, shape (n,)
        The states whose pairs index the columns (R) and the rows (C) of the block.

    Returns
    -------
    numpy.ndarray
        |C| x |R|, pairs in :func:`railhunt.stability.bialternate.pairs_touching` order.

    Examples
    --------
    >>> import numpy as np
    >>> from railhunt.stability.bialternate import bialternate_sum
    >>> A = np.array([[1.0, 2.0, 0.0], [0.0, 3.0, 1.0], [1.0, 0.0, 5.0]])
    >>> every = np.ones(3, dtype=bool)
    >>> bool(np.allclose(inverse_block(pair_inverse(A), every, every), np.linalg.inv(bialternate_sum(A))))
    True
    """
    n = inv.V.shape[0]
    rs, cs = np.flatnonzero(rows), np.flatnonzero(cols)
    first, second = _rows(inv, inv.U[:, rs], cs)
    p, q, *_, pos = _pairs(rs, n)
    head = pos[p] >= 0  # e_p ^ e_q = Phi(p, q) if p is in rows, else -Phi(q, p)
    i, other, sign_in = np.where(head, pos[p], pos[q]), np.where(head, q, p), np.where(head, 1.0, -1.0)
    _, _, s, j, sign_out, _ = _pairs(cs, n)
    a, b = _index(s[:, None], i[None, :], other[None, :], j[:, None], cs.size, rs.size, n)
    return (sign_out[:, None] * sign_in[None, :]) * (first[a] - second[b])


@functools.lru_cache(maxsize=8)
def _term_index(n: int, cs: tuple[int, ...]):
    """Where :func:`reduced_term` reads Phi(p, q) (the columns with p in cols) and Phi(q, p) (q in cols)."""
    cs = np.array(cs, dtype=int)
    p, q, s, j, sign, pos = _pairs(cs, n)
    S, J = s[:, None], j[:, None]
    head, tail = np.flatnonzero(pos[p] >= 0), np.flatnonzero(pos[q] >= 0)
    a1, b1 = _index(S, pos[p[head]][None, :], q[head][None, :], J, cs.size, cs.size, n)
    a2, b2 = _index(S, pos[q[tail]][None, :], p[tail][None, :], J, cs.size, cs.size, n)
    return a1, b1, head, a2, b2, tail, sign


def reduced_term(inv: PairInverse, Ak: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """(B^-1 (2A_k (.) I))[C, C], B = 2A (.) I, C the pairs touching ``cols``, where A_k lives.

    Since 2A_k (.) I vanishes outside the rows R of the pairs touching A_k's non-zero rows, this is
    (B^-1)[C, R] (2A_k (.) I)[R, C], without forming either factor.

    Parameters
    ----------
    inv : PairInverse
        From :func:`pair_inverse` of A.
    Ak : numpy.ndarray
        n x n, zero outside the columns ``cols``.
    cols : numpy.ndarray of bool, shape (n,)
        The states of A_k's non-zero columns (or more).

    Returns
    -------
    numpy.ndarray
        |C| x |C|, pairs in :func:`railhunt.stability.bialternate.pairs_touching` order.

    Examples
    --------
    >>> import numpy as np
    >>> from railhunt.stability.bialternate import bialternate_sum
    >>> A = np.array([[1.0, 2.0, 0.0], [0.0, 3.0, 1.0], [1.0, 0.0, 5.0]])
    >>> Ak, every = np.arange(9.0).reshape(3, 3), np.ones(3, dtype=bool)
    >>> want = np.linalg.solve(bialternate_sum(A), bialternate_sum(Ak))
    >>> bool(np.allclose(reduced_term(pair_inverse(A), Ak, every), want))
    True
    """
    n = inv.V.shape[0]
    cs = np.flatnonzero(cols)
    # A_k E_c + E_c A_k^T = (A_k e_p) ^ e_q + e_p ^ (A_k e_q) = Phi(p, q) - Phi(q, p), Phi(p, .) from A_k e_p
    first, second = _rows(inv, inv.U @ np.asarray(Ak, dtype=float)[:, cs], cs)
    a1, b1, head, a2, b2, tail, sign = _term_index(n, tuple(int(c) for c in cs))
    G = first[a1]
    G -= second[b1]
    if head.size < sign.size:  # some pairs touch cols only by q
        G, part = np.zeros((sign.size, sign.size)), G
        G[:, head] = part
    if tail.size:
        part = first[a2]
        part -= second[b2]
        G[:, tail] -= part
    G *= sign[:, None]
    return G


def lu_inverse_block(B: np.ndarray, R: np.ndarray, C: np.ndarray, min_rcond: float = 1e-11) -> np.ndarray | None:
    """(B^-1)[C, R] from an LU of B with the columns C moved last (the fallback path), or None when B is singular.

    With P B[:, order] = L U (partial pivoting), the last |C| unknowns of B[:, order] x = e_r are
    U_CC^-1 times the last |C| entries of L^-1 P e_r, which vanishes above the first row P sends an
    e_r to: only the trailing part of the forward substitution and a |C| x |C| back substitution
    are done.

    Parameters
    ----------
    B : numpy.ndarray
        Square matrix, N x N.
    R, C : numpy.ndarray of int
        Column and row indices of the block.
    min_rcond : float
        Smallest accepted reciprocal condition number of B (LAPACK's 1-norm estimate).

    Returns
    -------
    numpy.ndarray or None
        |C| x |R|; None when B's reciprocal condition number is below ``min_rcond``.

    Examples
    --------
    >>> import numpy as np
    >>> B = np.array([[4.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 2.0, 5.0]])
    >>> R, C = np.array([0, 2]), np.array([1, 2])
    >>> bool(np.allclose(lu_inverse_block(B, R, C), np.linalg.inv(B)[np.ix_(C, R)]))
    True
    >>> lu_inverse_block(np.ones((3, 3)), R, C) is None
    True
    """
    import warnings

    from scipy.linalg import lapack, lu_factor, solve_triangular

    N, m = B.shape[0], C.size
    order = np.concatenate([np.setdiff1d(np.arange(N), C), C])
    with warnings.catch_warnings():  # a singular B is detected by its condition number below
        warnings.simplefilter("ignore")
        lu, piv = lu_factor(B[:, order], check_finite=False)
    rcond, _ = lapack.dgecon(lu, np.abs(B).sum(axis=0).max(), norm="1")
    if not rcond > min_rcond:
        return None
    perm = np.arange(N)  # the row interchanges as one permutation: (P b)[i] = b[perm[i]]
    for i, p in enumerate(piv):
        perm[i], perm[p] = perm[p], perm[i]
    where = np.empty(N, dtype=int)
    where[perm] = np.arange(N)  # row of P b that holds b[r]
    start = int(min(where[R].min(), N - m))
    rhs = np.zeros((N - start, R.size))
    rhs[where[R] - start, np.arange(R.size)] = 1.0
    y = solve_triangular(lu[start:, start:], rhs, lower=True, unit_diagonal=True, check_finite=False)
    return solve_triangular(lu[N - m :, N - m :], y[N - m - start :], lower=False, check_finite=False)
