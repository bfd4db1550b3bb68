"""The lockstep march of many designs: the lone march's numbers bit for bit; the tasks of a study."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import random_designs

from railhunt.stability.adaptive import march
from railhunt.stability.marchmany import march_many
from railhunt.studies.batch import design_systems
from railhunt.studies.study import _chunk_sizes


@pytest.mark.parametrize("tol", [0.01, 1e-6])
def test_lockstep_refinement_is_the_lone_march_bit_for_bit(coach17, tol):
    """Refined together, each design gets the speed, eigenvalue, eigenvector, slope and solves of its own march."""
    import scipy.optimize  # noqa: F401  (both then pair exactly repeated eigenvalues with the same solver)

    systems = design_systems(coach17, random_designs(coach17, 24, seed=11))
    got = march_many(systems, 1.0, 150.0, tol=tol)
    critical = 0
    for system, r in zip(systems, got):
        alone = march(system, 1.0, 150.0, tol=tol)
        assert (r.status, r.solves, r.confirm) == (alone.status, alone.solves, alone.confirm)
        if alone.status == "critical":  # equal here; to round-off where a BLAS's kernels depend on alignment
            critical += 1
            assert r.speed == pytest.approx(alone.speed, rel=1e-13, abs=0)
            assert r.lam == pytest.approx(alone.lam, rel=1e-12) and r.slope == pytest.approx(alone.slope, rel=1e-10)
            assert np.allclose(r.vec, alone.vec, rtol=0, atol=1e-10)
    assert critical >= 12  # the refinement was exercised on many designs at once


def test_a_design_alone_in_its_batch_is_marched_as_in_a_crowd(coach17):
    systems = design_systems(coach17, random_designs(coach17, 6, seed=3))
    crowd = march_many(systems, 1.0, 150.0, tol=1e-4)
    for k, system in enumerate(systems):
        (one,) = march_many([system], 1.0, 150.0, tol=1e-4)
        assert (one.status, one.solves, one.speed) == (crowd[k].status, crowd[k].solves, crowd[k].speed)


@pytest.mark.parametrize("n", [1, 24, 199, 200, 201, 2000, 10_000])
def test_study_tasks_cover_every_design_once_and_shrink_towards_the_end(n):
    sizes = _chunk_sizes(n, {"continuation": False}, 2)
    assert sum(sizes) == n and all(0 < s <= 200 for s in sizes)
    assert sizes == sorted(sizes, reverse=True)
    assert sizes[-1] <= 25 or len(sizes) == 1
    with_rows = _chunk_sizes(n * 10, {"continuation": True, "row_length": 10}, 2)
    assert sum(with_rows) == n * 10 and all(s % 10 == 0 for s in with_rows)
