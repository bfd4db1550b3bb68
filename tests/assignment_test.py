"""The NumPy linear assignment against SciPy's, and by exhaustion on small problems."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment as scipy_assignment

from railhunt.stability.assignment import SHARE, linear_sum_assignment, resolve_collisions, sorted_pairing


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


def _problem(p, q):
    return np.abs(q[None, :] - p[:, None])


def test_sorted_pairing_of_real_values_is_the_least_cost():
    """Points on a line: pairing in sorted order is optimal (the Monge property), checked against SciPy."""
    rng = np.random.default_rng(6)
    for trial in range(500):
        n = int(rng.integers(1, 21))
        q = rng.normal(size=n) * 10.0 ** rng.integers(-2, 4)
        if trial % 3 == 0:  # clusters of nearly repeated values, as the wheelsets' creep modes
            q = np.repeat(q[: max(1, n // 4)], 4)
            n = q.size
            q = q * (1 + 1e-7 * rng.normal(size=n))
        p = q[rng.permutation(n)] + 0.3 * rng.normal(size=n) * np.abs(q).max()
        d = _problem(p + 0j, q + 0j)
        cols = sorted_pairing(d, p + 0j, q + 0j)
        assert np.unique(cols).size == n
        r, k = scipy_assignment(d)
        assert d[np.arange(n), cols].sum() == pytest.approx(d[r, k].sum(), rel=1e-12, abs=1e-300)


def _rows_pass(d, cols, tol):
    """sorted_pairing's promise, row by row: zero reduced cost, or within SHARE * tol of the nearest column."""
    near = d.min(axis=1)
    reduced = d - near[:, None]
    reduced -= reduced.min(axis=0)
    rows = np.arange(d.shape[0])
    return (reduced[rows, cols] <= 1e-12 * d.max()) | (d[rows, cols] - near <= SHARE * tol)


def test_sorted_pairing_of_complex_values_keeps_its_promise_row_by_row():
    """Conjugate pairs and clusters: whenever a pairing is returned, every row sits at zero reduced cost or
    within SHARE * tol of its nearest column, and the sum exceeds the least by at most SHARE * sum(tol); the
    typical case (clusters of four nearly equal eigenvalues, far apart) is returned."""
    rng = np.random.default_rng(7)
    accepted = 0
    for trial in range(400):
        centres = rng.normal(size=3) * 50 + 1j * np.abs(rng.normal(size=3)) * 50
        lam = np.concatenate([np.repeat(centres, 4), np.repeat(centres.conj(), 4)])
        lam = lam * (1 + 1e-6 * (rng.normal(size=24) + 1j * rng.normal(size=24)))
        perm = rng.permutation(24)
        shift = rng.normal() * 10.0 ** rng.uniform(-4, 0)
        pred = lam[perm] + shift + (1e-3 if trial % 2 else 1.0) * rng.normal(size=24)
        pred[12:] = pred[:12].conj() if trial % 4 == 0 else pred[12:]
        d = _problem(pred, lam)
        tol = 0.5 * np.maximum(np.abs(pred.real), 1e-6)
        cols = sorted_pairing(d, pred, lam, tol)
        r, k = scipy_assignment(d)
        if cols is None:
            continue
        accepted += 1
        assert np.unique(cols).size == 24
        assert _rows_pass(d, cols, tol).all()
        assert d[np.arange(24), cols].sum() <= d[r, k].sum() + SHARE * tol.sum() + 1e-9
    assert accepted >= 300


def test_sorted_pairing_exchanges_and_declines_what_it_cannot_certify():
    # sorted by real part the two are crossed; one exchange uncrosses them, and the reductions certify it
    q = np.array([1.0 + 5.0j, 1.5 + 1.0j])
    p = np.array([1.4 + 5.0j, 1.1 + 1.0j])
    assert sorted_pairing(_problem(p, q), p, q, np.array([1e-3, 1e-3])).tolist() == [0, 1]
    # two distinct eigenvalues 0.053 apart near the axis (a bogie's two hunting pairs, met in a random coach17
    # design): sorting pairs them exchanged (errors 0.073, 0.052), which is within SHARE * sum(tol) of the
    # least sum; the row check refuses that and the exchange gives the least pairing (errors 0.109, 0.002)
    p = np.array([-0.153 + 3.442j, -0.204 + 3.497j])
    q = np.array([-0.2018 + 3.4958j, -0.2539 + 3.4837j])
    d, tol = _problem(p, q), 0.5 * np.abs(p.real)
    assert sorted_pairing(d, p, q, tol).tolist() == scipy_assignment(d)[1].tolist() == [1, 0]
    # three rows nearest to one column, on a line Im = 1 (every pairing costs the same): the reductions leave
    # reduced costs 0, 0.02, 0 on the sorted pairing and row 1 is 0.98 beyond its nearest, so it passes only
    # when a tenth of its tolerance covers that
    p = np.array([0.0, 0.01, 0.02]) + 1j
    q = np.array([0.0, 1.0, 2.0]) + 1j
    assert sorted_pairing(_problem(p, q), p, q, np.full(3, 1.0)) is None
    assert sorted_pairing(_problem(p, q), p, q, np.full(3, 10.0)).tolist() == [0, 1, 2]
    assert sorted_pairing(_problem(p, q), p, q) is None  # complex values and no tolerance: never certified


def test_collisions_are_paired_least_or_near_least_row_by_row():
    rng = np.random.default_rng(8)
    for _ in range(300):
        base = rng.normal(size=8) + 1j * rng.normal(size=8)
        lam = np.concatenate([base, base + 1e-6 * rng.normal(size=8)])
        pred = lam + 1e-3 * (rng.normal(size=16) + 1j * rng.normal(size=16))
        dist = np.abs(lam[None, :] - pred[:, None])
        nearest = dist.argmin(axis=1)
        tol = 0.5 * np.abs(pred.real)
        ours = resolve_collisions(dist, nearest, linear_sum_assignment, tol=tol, points=(pred, lam))
        theirs = resolve_collisions(dist, nearest, scipy_assignment)
        assert np.unique(ours).size == 16
        assert dist[np.arange(16), ours].sum() <= dist[np.arange(16), theirs].sum() + SHARE * tol.sum() + 1e-12
    # a sub-problem the sorted pairing declines goes to the solver: the NumPy one solves the colliding rows
    p = np.array([0.0, 0.01, 0.02, 5.0]) + 1j
    q = np.array([0.0, 1.0, 2.0, 5.0]) + 1j
    d = _problem(p, q)
    got = resolve_collisions(d, d.argmin(axis=1), linear_sum_assignment, tol=np.full(4, 1e-3), points=(p, q))
    assert got[3] == 3 and sorted(got[:3]) == [0, 1, 2]
    assert d[np.arange(4), got].sum() == pytest.approx(d[scipy_assignment(d)].sum())
