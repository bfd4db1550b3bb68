"""The nonlinear run's divergence check: its fast path (one state) decides as the full check does.

``simulate._check_diverged`` runs at every right-hand side; with the integrator's caps (``_fast_bound``) one
comparison of |x| passes a state, and the full check runs only when that comparison does not pass it. Without the
caps the full check runs alone: both must raise the same one line, or both pass, and never warn.
"""

from __future__ import annotations

import numpy as np
import pytest

import railhunt
from railhunt.errors import RailhuntError
from railhunt.nonlinear.simulate import _check_diverged, _divergence_bound, _fast_bound


@pytest.fixture(scope="module")
def coach17():
    model = railhunt.load_model("coach17")
    n = len(model.coordinates)
    return model, n, _divergence_bound(model, n)


def _outcome(x, bound, model, cap=None):
    try:
        _check_diverged(x, bound, 0.25, model, 30.0, cap)
    except RailhuntError as exc:
        return str(exc)
    return None


def _state(n, **entries):
    x = np.random.default_rng(5).normal(0.0, 1e-3, 2 * n)
    for index, value in entries.items():
        x[int(index[1:])] = value
    return x


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize(
    "entries, expected",
    [
        ({}, None),
        ({"i3": np.nan}, "yb1 is not finite"),
        ({"i0": -np.inf}, "is not finite"),
        ({"i3": 1.5}, "yb1 = 1.5 m is beyond 1 m, the vehicle has left the track"),
        ({"i4": -1.25}, "psib1 = -1.25 rad is beyond 1 rad"),
        ({"i3": 1.0}, None),  # on the bound: not beyond it
        ({"i20": np.inf}, "a velocity is not finite"),
        ({"i20": np.nan}, "a velocity is not finite"),
        ({"i20": 1e200}, None),  # finite, though its square overflows: the full check passes it
        ({"i3": 1e200}, "yb1 = 1e+200 m is beyond 1 m"),
        ({"i20": np.finfo(float).max}, None),  # the largest float: the cap itself
    ],
)
def test_the_fast_path_decides_as_the_full_check(coach17, entries, expected):
    model, n, bound = coach17
    x = _state(n, **entries)
    fast, full = _outcome(x, bound, model, _fast_bound(bound, x.size)), _outcome(x, bound, model)
    assert fast == full
    if expected is None:
        assert fast is None
    else:
        assert fast is not None and expected in fast
        assert fast.startswith("the nonlinear run diverged at t = 0.25 s (30 m/s): ")
