"""The linear assignment problem in NumPy: the cheapest one-to-one matching of rows to columns.

The adaptive march matches predicted eigenvalues to computed ones; with the repeated eigenvalues of
symmetric axles the nearest-neighbour matches collide and an assignment decides. SciPy's
``linear_sum_assignment`` would do, but importing ``scipy.optimize`` costs about 0.3 s, more than a
whole critical-speed search; this is the shortest-augmenting-path Hungarian method with potentials
(Kuhn 1955, Munkres 1957; the O(n^2 m) form of Jonker & Volgenant, Computing 38, 1987), one row
added at a time, each inner step vectorised over the columns.
"""

from __future__ import annotations

import sys

import numpy as np

__all__ = ["linear_sum_assignment", "resolve_collisions", "default_solver"]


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


def resolve_collisions(dist: np.ndarray, nearest: np.ndarray, solver=None) -> np.ndarray:
    """Distinct columns for rows whose nearest columns collide, by the least summed distance.

    A compiled solver (SciPy's; the default once ``scipy.optimize`` is loaded) takes the whole problem.
    With this module's :func:`linear_sum_assignment` the rows without a collision keep their nearest
    column and the colliding rows share out the columns no other row holds alone, by the least summed
    distance on that square sub-problem (the eigenvalues repeated across the wheelsets: 8 to 20 rows).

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
        command line). Both give the least cost; exactly repeated eigenvalues may be paired differently,
        which moves a critical speed by round-off only.

    Returns
    -------
    numpy.ndarray
        A column for every row, all distinct.
    """
    if solver is None:
        solver = default_solver()
    if solver is not linear_sum_assignment:  # compiled: the whole problem costs less than cutting it
        return solver(dist)[1]
    counts = np.bincount(nearest, minlength=dist.shape[1])
    alone = counts[nearest] == 1
    rows = np.flatnonzero(~alone)
    free = np.setdiff1d(np.arange(dist.shape[1]), nearest[alone])
    out = nearest.copy()
    out[rows] = free[solver(dist[np.ix_(rows, free)])[1]]
    return out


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
