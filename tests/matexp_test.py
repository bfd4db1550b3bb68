"""The NumPy matrix exponential against closed forms and SciPy."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from railhunt.response.matexp import expm


@pytest.mark.parametrize("angle", [1e-6, 0.3, 2.0, 40.0])  # 40 rad: six squarings
def test_rotation_generator_gives_cos_and_sin(angle):
    got = expm(np.array([[0.0, angle], [-angle, 0.0]]))
    c, s = np.cos(angle), np.sin(angle)
    np.testing.assert_allclose(got, [[c, s], [-s, c]], atol=1e-13 * max(1.0, angle))


def test_nilpotent_matrix_gives_its_finite_series():
    N = np.diag([1.0, 2.0, 3.0], 1)  # N**4 = 0: e^N = I + N + N^2/2 + N^3/6
    want = np.eye(4) + N + N @ N / 2 + N @ N @ N / 6
    np.testing.assert_allclose(expm(N), want, rtol=1e-14, atol=1e-14)


def test_similarity_and_the_product_of_commuting_exponentials():
    rng = np.random.default_rng(3)
    X = rng.normal(size=(6, 6)) + 3 * np.eye(6)
    lam = np.array([-50.0, -3.0, -0.1, 0.0, 0.5, 2.0])
    A = X @ np.diag(lam) @ np.linalg.inv(X)
    np.testing.assert_allclose(expm(A), X @ np.diag(np.exp(lam)) @ np.linalg.inv(X), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(expm(A) @ expm(A), expm(2 * A), rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("scale", [1e-3, 1.0, 30.0])
def test_agrees_with_scipy_on_a_vehicle_sized_matrix(scale):
    A = np.random.default_rng(int(scale * 10)).normal(size=(40, 40)) * scale / 40
    want = scipy.linalg.expm(A)
    np.testing.assert_allclose(expm(A), want, rtol=1e-11, atol=1e-12 * np.abs(want).max())
