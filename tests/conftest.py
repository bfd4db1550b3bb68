"""Shared fixtures: derived models are built once per test session (SymPy is slow)."""

from __future__ import annotations

import functools

import pytest


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: takes more than a few seconds (a notebook, the documentation build)")


@functools.cache
def derived(name: str):
    """The symbolic equations of a shipped model (cached)."""
    from derivation.lagrange import derive
    from derivation.models import build

    return derive(build(name))


@pytest.fixture(scope="session")
def coach17_eom():
    return derived("coach17")


@pytest.fixture(scope="session")
def wheelset_eom():
    return derived("wheelset")


@pytest.fixture(scope="session")
def coach17():
    import railhunt

    return railhunt.load_model("coach17")


@pytest.fixture(scope="session")
def wheelset():
    import railhunt

    return railhunt.load_model("wheelset")


STIFF_AND_DAMP = ("kcx", "kcy", "kcz", "kox", "koy", "koz", "rho_cx", "rho_cy", "rho_cz", "rho_ox")


def random_designs(coach17, n: int, seed: int) -> list:
    """Stiffnesses and dampings of Table 1 times 3**U(-1, 1), conicity U(0.05, 0.4): n parameter sets."""
    import numpy as np

    base = coach17.parameters()
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        d = {k: base[k] * 3.0 ** rng.uniform(-1, 1) for k in STIFF_AND_DAMP}
        d["gamma"] = rng.uniform(0.05, 0.4)
        out.append(base.updated(d, "test"))
    return out


# a user's variant of coach17 with lateral bump stops (suspension and curving tests derive it)
STOPS = '''"""coach17 with lateral bump stops in the central suspension (a user's variant)."""

from derivation.models.coach17 import build as coach17


def build():
    m = coach17().variant("coach17_stops", "coach17 with lateral bump stops")
    c = m.parameter("c_stop", "m", "lateral bump stop clearance", "test", 0.03)
    k = m.parameter("k_stop", "N/m", "lateral bump stop stiffness", "test", 1e6)
    for j in (1, 2):
        m.bump_stop(f"central lateral, bogie {j}", clearance=c, stiffness=k)
    return m
'''
