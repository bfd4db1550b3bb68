"""The hunting walk's bisection (railhunt.nonlinear.hunting.walk) on a fake motion whose loss depends on its history.

The quasi-periodic hunting of coach17 on S1002/60E1 is kept or lost at a speed depending on the state it enters
that speed with. The fake here makes that explicit: entered from the state of speed s, the hunting persists at v
when v >= L(s) = 24 + k (s - 24), so a state from higher up is lost sooner. The walk ends only where the speed one
resolution below its lowest loses the hunting entered from the lowest speed's own state.
"""

import numpy as np
import pytest

import railhunt.nonlinear.hunting as hunting


def _fake(monkeypatch, k, base=24.0):
    runs = []

    def settle(vehicle, v, x0, **options):
        runs.append((v, float(x0[0])))
        kept = v >= base + k * (float(x0[0]) - base)
        return kept, [1e-3 if kept else 1e-5], np.array([v])

    monkeypatch.setattr(hunting, "settle", settle)
    monkeypatch.setattr(hunting, "initial_state", lambda vehicle, disturbance: np.array([40.0]))
    monkeypatch.setattr(hunting, "poincare_section", lambda vehicle, v, x, method=None: None)
    return runs


def test_the_loss_that_ends_the_walk_is_entered_from_the_lowest_speeds_state(monkeypatch):
    runs = _fake(monkeypatch, 0.5)
    w = hunting.walk(None, 10.0, 40.0, 2.5, refine=4)
    # the bisection between 25 (lost from 27.5) and 27.5 ends at 25.156; entered from there, 25 is kept, and the
    # walk goes on down in steps of 2.5 / 16 until a speed is lost from the state just above it
    assert w.lowest == pytest.approx(24.21875) and w.lost == pytest.approx(24.0625)
    assert runs[-1] == (pytest.approx(24.0625), pytest.approx(24.21875))
    assert w.lost < 24.0 + 0.5 * (w.lowest - 24.0) <= w.lowest  # lost below, from its own state; kept at itself
    assert [p.speed for p in w.points] == sorted((p.speed for p in w.points), reverse=True)


def test_no_second_look_where_the_bisection_ended_on_a_loss_from_the_lowest_state(monkeypatch):
    runs, said = _fake(monkeypatch, 0.1), []
    w = hunting.walk(None, 10.0, 40.0, 2.5, refine=4, progress=lambda *a: said.append(a))
    assert w.lowest == pytest.approx(24.0625) and w.lost == pytest.approx(23.90625)
    assert len(runs) == 8 + 4  # 40 down to 22.5 (lost), four bisections: the last one lost from 24.0625's state
    assert said[0] == (40.0, None, None) and len(said) == 1 + len(runs)  # the walk begins, then each run


def test_a_hunting_kept_down_to_vmin_from_lower_states_has_no_loss(monkeypatch):
    """Entered from ever lower states the fake hunting persists below vmin: the walk stops there, lost None."""
    runs = _fake(monkeypatch, 0.5)
    w = hunting.walk(None, 24.5, 40.0, 2.5, refine=4)
    assert w.lost is None and w.lowest == pytest.approx(24.53125)
    assert min(v for v, _ in runs) >= 24.5 - 2.5 / 16


def test_a_last_loss_below_vmin_is_still_reported(monkeypatch):
    """The coarse step below vmin loses the hunting (22.5 m/s, vmin 23); every bisection speed keeps it, and 22.5 m/s
    entered again from the lowest one's state loses it too: that loss is the walk's, below vmin or not."""
    runs = _fake(monkeypatch, 0.0, base=22.6)
    w = hunting.walk(None, 23.0, 40.0, 2.5, refine=4)
    assert w.lowest == pytest.approx(22.65625) and w.lost == pytest.approx(22.5)
    assert runs[-1] == (pytest.approx(22.5), pytest.approx(22.65625))
