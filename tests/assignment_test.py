"""The NumPy linear assignment against SciPy's, and by exhaustion on small problems."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment as scipy_assignment

from railhunt.stability.assignment import linear_sum_assignment, resolve_collisions


def test_least_cost_equals_scipy_on_random_and_tied_matrices():
    rng = np.random.default_rng(3)
    for trial in range(2000):
        n = int(rng.integers(1, 15))
        m = n + int(rng.integers(0, 4))
        # integer costs make many ties (as repeated eigenvalues do); real ones a unique optimum
        c = rng.integers(0, 4, (n, m)).astype(float) if trial % 2 else rng.normal(size=(n, m))
        rows, cols = linear_sum_assignment(c)
        r, k = scipy_assignment(c)
        assert np.array_equal(rows, np.arange(n)) and np.unique(cols).size == n
        assert c[rows, cols].sum() == pytest.approx(c[r, k].sum(), abs=1e-9)
        if trial % 2 == 0:  # the optimum is unique: the same columns
            assert np.array_equal(cols[r], k)


def test_least_cost_by_exhaustion():
    rng = np.random.default_rng(4)
    for _ in range(200):
        c = rng.random((4, 6))
        best = min(sum(c[i, p[i]] for i in range(4)) for p in itertools.permutations(range(6), 4))
        rows, cols = linear_sum_assignment(c)
        assert c[rows, cols].sum() == pytest.approx(best, abs=1e-12)


def test_bad_cost_matrices_are_refused():
    with pytest.raises(ValueError, match="no more rows than columns"):
        linear_sum_assignment(np.ones((3, 2)))
    with pytest.raises(ValueError, match="finite"):
        linear_sum_assignment([[1.0, np.inf], [0.0, 1.0]])


def test_collisions_are_resolved_alike_by_numpy_and_scipy():
    """Pairs of nearly repeated eigenvalues: predictions collide on one of each pair."""
    rng = np.random.default_rng(5)
    for _ in range(300):
        base = rng.normal(size=8) + 1j * rng.normal(size=8)
        lam = np.concatenate([base, base + 1e-6 * rng.normal(size=8)])  # eight nearly repeated pairs
        pred = lam + 1e-3 * (rng.normal(size=16) + 1j * rng.normal(size=16))
        dist = np.abs(lam[None, :] - pred[:, None])
        nearest = dist.argmin(axis=1)
        ours = resolve_collisions(dist, nearest, linear_sum_assignment)
        theirs = resolve_collisions(dist, nearest, scipy_assignment)
        assert np.unique(ours).size == 16
        assert dist[np.arange(16), ours].sum() == pytest.approx(dist[np.arange(16), theirs].sum(), rel=1e-12)
        keep = np.bincount(nearest, minlength=16)[nearest] == 1
        assert np.array_equal(ours[keep], nearest[keep])  # rows without a collision keep their nearest
