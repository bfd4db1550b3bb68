"""The linear assignment problem in NumPy: the cheapest one-to-one matching of rows to columns.

The adaptive march matches predicted eigenvalues to computed ones; with the repeated eigenvalues of
symmetric axles the nearest-neighbour matches collide and an assignment decides. Mostly a cheap
one does (:func:`sorted_pairing`): the colliding predictions and the eigenvalues left to them are
sorted alike (side of the real axis, then real part) and paired in that order, which is the least
summed distance outright when they are all real (points on a line), and otherwise is improved by
exchanges and kept when every row either sits where the row and column reductions put it or is
within a tenth of the march's tolerance of its nearest eigenvalue. Otherwise SciPy's
``linear_sum_assignment`` would do, but importing ``scipy.optimize`` costs about 0.3 s, more than a
whole critical-speed search; this is the shortest-augmenting-path Hungarian method with potentials
(Kuhn 1955, Munkres 1957; the O(n^2 m) form of Jonker & Volgenant, Computing 38, 1987), one row
added at a time, each inner step vectorised over the columns.
"""

from __future__ import annotations

import sys

import numpy as np

__all__ = ["linear_sum_assignment", "resolve_collisions", "sorted_pairing", "default_solver", "SHARE"]

#: The share of its tolerance by which a row paired by :func:`sorted_pairing` may be farther than its nearest column.
SHARE = 0.1


def linear_sum_assignment(cost) -> tuple[np.ndarray, np.ndarray]:
    """Rows and the columns assigned to them that minimise the summed cost (every row, distinct columns).

    Parameters
    ----------
    cost : array_like
        Finite cost matrix, n x m with n <= m (transpose a tall one).

    Returns
    -------
    rows, cols : numpy.ndarray
        ``rows = arange(n)`` and ``cols[i]``, the column of row i; ``cost[rows, cols].sum()`` is least.

    Examples
    --------
    >>> linear_sum_assignment([[4.0, 1.0, 3.0], [2.0, 0.0, 5.0], [3.0, 2.0, 2.0]])[1]
    array([1, 0, 2])
    """
    c = np.asarray(cost, dtype=float)
    n, m = c.shape
    if n > m or not np.all(np.isfinite(c)):
        raise ValueError(f"the cost matrix must be finite with no more rows than columns, got {n} x {m}")
    u = np.zeros(n + 1)
    v = np.zeros(m + 1)
    p = np.zeros(m + 1, dtype=int)  # p[j]: the row (1-based) holding column j; column 0 is the root
    way = np.zeros(m + 1, dtype=int)
    for i in range(1, n + 1):
        p[0] = i
        j0 = 0
        minv = np.full(m + 1, np.inf)
        used = np.zeros(m + 1, dtype=bool)
        while True:  # grow the alternating tree until it reaches a free column
            used[j0] = True
            i0 = p[j0]
            reduced = c[i0 - 1] - u[i0] - v[1:]
            free = ~used[1:]
            better = free & (reduced < minv[1:])
            minv[1:][better] = reduced[better]
            way[1:][better] = j0
            candidates = np.where(free, minv[1:], np.inf)
            j1 = int(np.argmin(candidates)) + 1
            delta = candidates[j1 - 1]
            u[p[used]] += delta
            v[used] -= delta
            minv[~used] -= delta
            j0 = j1
            if p[j0] == 0:
                break
        while j0:  # augment along the path back to the root
            j1 = way[j0]
            p[j0] = p[j1]
            j0 = j1
    cols = np.empty(n, dtype=int)
    held = np.flatnonzero(p[1:])
    cols[p[1:][held] - 1] = held
    return np.arange(n), cols


def resolve_collisions(dist: np.ndarray, nearest: np.ndarray, solver=None, *, tol=None, points=None) -> np.ndarray:
    """Distinct columns for rows whose nearest columns collide: a least or a checked near-least pairing.

    The rows without a collision keep their nearest column; the colliding rows share out the
    columns no other row holds alone (the eigenvalues repeated across the wheelsets: 8 to 20 rows).
    Given the ``points``, that square sub-problem goes first to :func:`sorted_pairing`, whatever the
    solver (about 25 us): its answer is least, or has every row within ``SHARE * tol`` of its
    nearest column or at zero reduced cost. When it declines, the solver decides: a compiled one
    (SciPy's) takes the whole problem, this module's :func:`linear_sum_assignment` the sub-problem
    (least on it; keeping the other rows at their nearest column is not always least for the whole).

    Parameters
    ----------
    dist : numpy.ndarray
        Square distance matrix, rows (predictions) x columns (computed eigenvalues).
    nearest : numpy.ndarray
        ``dist.argmin(axis=1)``.
    solver : callable, optional
        The assignment, ``solver(cost) -> (rows, cols)``. Default: SciPy's compiled
        ``linear_sum_assignment`` when ``scipy.optimize`` is already imported (about 10 us), else this
        module's (about 0.4 ms, and no 0.3 s import of ``scipy.optimize`` for a critical speed from the
        command line). Exactly repeated eigenvalues may be paired differently by the two, which moves
        a critical speed by round-off only.
    tol : numpy.ndarray, optional
        Per row, the tolerance of the prediction (the march's theta d_i), for :func:`sorted_pairing`.
    points : tuple of numpy.ndarray, optional
        ``(pred, lam)``, the complex values of rows and columns, ``dist[i, j] = |lam[j] - pred[i]|``.

    Returns
    -------
    numpy.ndarray
        A column for every row, all distinct.
    """
    m = dist.shape[1]
    alone = np.bincount(nearest, minlength=m)[nearest] == 1
    rows = np.flatnonzero(~alone)
    taken = np.zeros(m, dtype=bool)
    taken[nearest[alone]] = True
    free = np.flatnonzero(~taken)
    out = nearest.copy()
    if points is not None:
        sub_tol = None if tol is None else np.asarray(tol)[rows]
        got = sorted_pairing(dist[rows[:, None], free], points[0][rows], points[1][free], sub_tol)
        if got is not None:
            out[rows] = free[got]
            return out
    if solver is None:
        solver = default_solver()
    if solver is not linear_sum_assignment:  # compiled: the whole problem costs less than cutting it
        return solver(dist)[1]
    out[rows] = free[solver(dist[np.ix_(rows, free)])[1]]
    return out


def sorted_pairing(dist: np.ndarray, p: np.ndarray, q: np.ndarray, tol: np.ndarray | None = None):
    """A pairing of a square problem by sorting, checked row by row; None when a row fails the check.

    Rows (values ``p``) and columns (values ``q``) are sorted alike, by the side of the real axis
    (below, on, above: a real matrix's eigenvalues are real or come in conjugate pairs) and then by
    real part, and paired in that order. For real values this is the least summed distance: on a
    line, a crossed pair (x1 < x2 paired with y1 > y2) never costs less than the uncrossed one,
    the distance being convex in x - y (the Monge property; Burkard, Dell'Amico & Martello,
    *Assignment Problems*, SIAM 2009, section 5.4). Otherwise the pairing is checked row by row
    against the row and column reductions (Kuhn 1955): with u_i = min_j dist[i, j] (the nearest
    column's distance) and w_j = min_i (dist[i, j] - u_i), row i passes when its reduced cost
    dist[i, c_i] - u_i - w_{c_i} is zero (it sits where the reductions put it) or when its distance
    is within ``SHARE * tol[i]`` of its nearest column's, so that no pairing at all could bring it
    closer by more than that. A pairing whose rows all pass is a least one when every reduced cost
    is zero, and otherwise exceeds the least summed distance by at most ``SHARE`` times the summed
    tolerances of the rows that passed by nearness (LP duality: every pairing costs at least
    sum u + sum w). Two distinct eigenvalues exchanged between their predictions fail it: the
    exchanged row is neither at zero reduced cost nor near its nearest. Those are the nearly
    repeated eigenvalues of symmetric wheelsets: within a cluster the pairing hardly matters and
    rows pass by nearness; between clusters and for pairs the reductions certify. While some row
    fails, the exchange of two rows' columns that lowers the sum most is made (at most ``len(p)``
    times); then the caller's solver decides.

    Parameters
    ----------
    dist : numpy.ndarray
        Square distance matrix, ``dist[i, j] = |q[j] - p[i]|``.
    p, q : numpy.ndarray
        Complex values of the rows and of the columns.
    tol : numpy.ndarray, optional
        Per row, the tolerance the certificate takes ``SHARE`` of (without it only real values pass).

    Returns
    -------
    numpy.ndarray or None
        ``cols[i]``, the column of row i.

    Examples
    --------
    >>> p = np.array([3.0, 1.0, 2.0]) + 0j
    >>> q = np.array([1.1, 2.1, 2.9]) + 0j
    >>> sorted_pairing(np.abs(q[None, :] - p[:, None]), p, q).tolist()
    [2, 0, 1]
    """
    side_p = np.sign(p.imag * (abs(p.imag) > 1e-12 * abs(p)))
    side_q = np.sign(q.imag * (abs(q.imag) > 1e-12 * abs(q)))
    cols = np.empty(p.size, dtype=int)
    cols[np.lexsort((p.real, side_p))] = np.lexsort((q.real, side_q))
    if not (side_p.any() or side_q.any()):
        return cols
    if tol is None:
        return None
    k = p.size
    idx = np.arange(k)
    near = dist.min(axis=1)
    reduced = dist - near[:, None]
    reduced -= reduced.min(axis=0)
    exact, limit = 1e-12 * dist.max(), SHARE * tol

    def certified(c):
        return ((reduced[idx, c] <= exact) | (dist[idx, c] - near <= limit)).all()

    for _ in range(k):
        if certified(cols):
            return cols
        D = dist[:, cols]
        now = D[idx, idx]
        gain = now[:, None] + now - D - D.T  # gain[i, l]: what exchanging the columns of rows i and l saves
        best = gain.argmax()
        if gain.flat[best] <= 1e-12 * now.sum():
            return None
        i, j = divmod(int(best), k)
        cols[i], cols[j] = cols[j], cols[i]
    return cols if certified(cols) else None


def default_solver():
    """The assignment :func:`resolve_collisions` uses when given none.

    Returns
    -------
    callable
        SciPy's compiled ``linear_sum_assignment`` when ``scipy.optimize`` is already imported, else
        :func:`linear_sum_assignment` of this module.
    """
    loaded = sys.modules.get("scipy.optimize")
    return linear_sum_assignment if loaded is None else loaded.linear_sum_assignment
