"""The deceleration ramp's criterion against the slow passage through a saddle-node (Haberman 1979).

The subcritical Hopf normal form r' = r (mu + r^2 - r^4), theta' = omega has its fold of cycles at
mu_f = -1/4, r_f^2 = 1/2. With s = r^2 = 1/2 + x, s' = 2 s (mu + s - s^2) = (1 + 2x)((mu - mu_f) - x^2),
so near the fold x' = (mu - mu_f) - x^2. A ramp mu = mu_f - e t gives x' = -e t - x^2; with
x = e^(1/3) X, t = e^(-1/3) T it is X' = -T - X^2, whose solution from the stable branch X = sqrt(-T)
is X = -Ai'(-T) / Ai(-T). X crosses zero (the envelope falls through the fold's amplitude) at
T = |a1'| = 1.0188 and goes to -infinity (the collapse) at T = |a1| = 2.3381, the first zeros of
Ai' and Ai. So the ramp's lag in mu is |a1'| e^(2/3) at the fold's amplitude and |a1| e^(2/3) plus
the fall time (O(e)) at any lower threshold: the exponent 2/3.

The ramp's envelope and criterion (:func:`envelope`, :func:`loss_speed`) are applied to the normal
form's x1 = r cos(omega t), r integrated in polar form (the same motion as the Cartesian model of
``tests/nonlinear_pathfollow_test.py``, cheaper to integrate over 10^4 periods).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import ai_zeros

from railhunt.errors import RailhuntError
from railhunt.nonlinear.deceleration import envelope, loss_speed

MU_FOLD, R_FOLD = -0.25, np.sqrt(0.5)
A1, A1P = (float(-z[0]) for z in ai_zeros(1)[:2])  # 2.3381, 1.0188


def _normal_form_ramp(rate, mu0=-0.2, mu1=-0.32, omega=2 * np.pi):
    """The normal form on its stable cycle at mu0, mu decreasing at ``rate``: (mu, x1) at 40 samples a period."""
    r0 = np.sqrt((1 + np.sqrt(1 + 4 * mu0)) / 2)
    T = (mu0 - mu1) / rate
    sol = solve_ivp(
        lambda t, r: r * ((mu0 - rate * t) + r**2 - r**4),
        (0.0, T),
        [r0],
        method="DOP853",
        rtol=1e-10,
        atol=1e-13,
        dense_output=True,
    )
    t = np.arange(0.0, T, 2 * np.pi / omega / 40)
    return mu0 - rate * t, sol.sol(t)[0] * np.cos(omega * t)


@pytest.fixture(scope="module")
def lags():
    """The ramp's lag below the fold (in mu) at two rates, at the fold's amplitude and at half the start's."""
    out = {}
    for rate in (1e-5, 1e-4):
        mu, u = _normal_form_ramp(rate)
        s, a = envelope(mu, u)
        start = a[:40].max()  # the settled amplitude at mu0
        out[rate] = {"fold": MU_FOLD - loss_speed(s, a, R_FOLD), "half": MU_FOLD - loss_speed(s, a, 0.5 * start)}
    return out


@pytest.mark.parametrize("criterion", ["fold", "half"])
def test_the_ramp_lags_the_fold_and_reports_below_it(lags, criterion):
    for rate in lags:
        assert lags[rate][criterion] > 0  # at or below the fold: the ramp never reports above it
    assert lags[1e-5][criterion] < lags[1e-4][criterion]  # closer the slower


@pytest.mark.parametrize("criterion", ["fold", "half"])
def test_the_lag_scales_as_the_rate_to_two_thirds(lags, criterion):
    """Haberman's exponent 2/3 between 1e-5 and 1e-4. The next term of the inner expansion is O(e), i.e.
    O(e^(1/3)) = 0.02-0.05 relative to the leading one, and the peaks sample mu every half period
    (5e-6 at 1e-5, 0.5 % of the lag): 0.03 on the fitted exponent."""
    exponent = np.log(lags[1e-4][criterion] / lags[1e-5][criterion]) / np.log(10.0)
    assert exponent == pytest.approx(2 / 3, abs=0.03)


def test_the_lag_constants_are_the_airy_zeros(lags):
    """At 1e-5: the fold's amplitude is crossed at |a1'| e^(2/3), the half amplitude a little after the
    collapse at |a1| e^(2/3) (the fall from r^2 = 1/2 to r = 0.43 takes O(1) time, O(e) in mu)."""
    e23 = 1e-5 ** (2 / 3)
    assert lags[1e-5]["fold"] / e23 == pytest.approx(A1P, rel=0.03)
    assert A1 < lags[1e-5]["half"] / e23 < 1.05 * A1
    # the fold's amplitude as the threshold halves the lag (the smallest a threshold on the envelope gives)
    assert lags[1e-5]["fold"] < 0.5 * lags[1e-5]["half"]


def test_loss_speed_needs_a_fall_for_good():
    s = [25.0, 24.0, 23.0, 22.0, 21.0]
    assert loss_speed(s, [7, 6, 2, 6, 1], 5.0) == 21.0  # the envelope came back above: the last fall counts
    assert loss_speed(s, [7, 6, 6, 6, 6], 5.0) is None  # persists
    assert loss_speed(s, [1, 1, 1, 1, 1], 5.0) is None  # never formed
    with pytest.raises(RailhuntError, match="threshold"):
        loss_speed(s, [7, 6, 2, 6, 1], 0.0)


def _path_result():
    from railhunt.nonlinear.bifurcation import CyclePoint, NonlinearCriticalSpeed

    pts = (CyclePoint(19.5, 0.007, 0.41, True, "hopf", (0.007,), True, 0.99),)
    return NonlinearCriticalSpeed("path", 20.5, 19.4, pts, {}, {}, (19.4,), "subcritical", (), 0.006)


def _ramp_result():
    """A ramp whose envelope falls through the fold's 6 mm at 19.0 m/s and through half its 8 mm start at 18.6."""
    from railhunt.nonlinear.bifurcation import NonlinearCriticalSpeed

    env = {
        "speed": np.array([21.0, 20.0, 19.2, 19.0, 18.8, 18.6]),
        "amplitude": np.array([8, 7, 6.2, 5, 4.2, 3.0]) * 1e-3,
    }
    return NonlinearCriticalSpeed("ramp", 20.5, 18.6, (), env, {"threshold": 0.004})


@pytest.mark.slow
def test_the_ramp_reports_both_criteria_against_the_path(capsys, monkeypatch):
    """--method ramp --against-path: the default criterion and the fold's amplitude, each beside the path's speed
    with the difference (m/s, %) and the side, in the JSON ``against`` and in the text."""
    import json

    import railhunt.nonlinear.critical as critical
    from railhunt.cli import main

    monkeypatch.setattr(critical, "path", lambda *a, **k: _path_result())
    monkeypatch.setattr(critical, "ramp", lambda *a, **k: _ramp_result())
    assert main(["nonlinear", "critical-speed", "--method", "ramp", "--against-path", "--json"]) == 0
    c = json.loads(capsys.readouterr().out)["against"]
    assert c["speed"] == 18.6 and c["side"] == "below" and c["difference"] == pytest.approx(-0.8)
    f = c["at_fold_amplitude"]
    assert f["criterion"] == "fold amplitude" and f["threshold"] == pytest.approx(0.006)
    assert f["speed"] == 19.0 and f["reference_speed"] == 19.4 and f["side"] == "below"
    assert f["difference"] == pytest.approx(-0.4) and f["percent"] == pytest.approx(-100 * 0.4 / 19.4)
    assert c["at_definition"] == f  # at a fold the definition loses the hunting at the fold's amplitude
    assert main(["nonlinear", "critical-speed", "--method", "ramp", "--against-path"]) == 0
    out = capsys.readouterr().out
    assert "-0.800 m/s (-4.12 %) below the path's 19.400 m/s" in out
    assert out.count("below the fold's amplitude 6.00 mm: 19.000 m/s, -0.400 m/s (-2.06 %) below the path's") == 1


def _quasi_periodic_path_result():
    """A path following whose critical speed is a quasi-periodic hunting's lowest speed (the walk's floor 0.2 mm)."""
    from railhunt.nonlinear.bifurcation import NonlinearCriticalSpeed
    from railhunt.nonlinear.hunting import Walk

    walk = Walk((), 18.9, 18.8, None, None, {"floor": 2e-4})
    settings = {"hunting_walk": walk}
    return NonlinearCriticalSpeed(
        "path", 20.5, 18.9, (), {}, settings, (), "supercritical", (), 3.5e-4, "quasi-periodic"
    )


@pytest.mark.slow
def test_the_ramp_is_read_at_the_walk_floor_against_a_quasi_periodic_hunting(capsys, monkeypatch):
    """--method ramp --against-path where the definition's speed is a quasi-periodic hunting's lowest (no fold):
    no fold-amplitude reading, and the envelope read at the walk's floor (``against.at_definition``)."""
    import json

    import railhunt.nonlinear.critical as critical
    from railhunt.cli import main

    env = {"speed": np.array([21.0, 20.0, 19.0, 18.5, 18.0]), "amplitude": np.array([8, 3, 1, 0.3, 0.1]) * 1e-3}
    ramp_result = _ramp_result().__class__("ramp", 20.5, 19.6, (), env, {"threshold": 0.004})
    monkeypatch.setattr(critical, "path", lambda *a, **k: _quasi_periodic_path_result())
    monkeypatch.setattr(critical, "ramp", lambda *a, **k: ramp_result)
    assert main(["nonlinear", "critical-speed", "--method", "ramp", "--against-path", "--json"]) == 0
    c = json.loads(capsys.readouterr().out)["against"]
    assert c["at_fold_amplitude"] is None
    d = c["at_definition"]
    assert d["criterion"] == "walk floor" and d["threshold"] == pytest.approx(2e-4)
    assert d["speed"] == 18.0 and d["reference_speed"] == 18.9 and d["side"] == "below"  # 0.1 mm at 18.0 m/s
    assert d["difference"] == pytest.approx(-0.9)
    assert main(["nonlinear", "critical-speed", "--method", "ramp", "--against-path"]) == 0
    out = capsys.readouterr().out
    assert "below the walk's floor 0.20 mm: 18.000 m/s, -0.900 m/s (-4.76 %) below the path's 18.900 m/s" in out
    assert "fold's amplitude" not in out


def test_against_fold_amplitude_needs_an_envelope_and_a_fold():
    from railhunt.nonlinear.bifurcation import NonlinearCriticalSpeed
    from railhunt.nonlinear.deceleration import against_fold_amplitude

    assert against_fold_amplitude(NonlinearCriticalSpeed("ramp", 20.5, 18.6), _path_result()) is None
    no_amplitude = NonlinearCriticalSpeed("path", 20.5, 19.4, (), {}, {}, (19.4,))
    assert against_fold_amplitude(_ramp_result(), no_amplitude) is None
    supercritical = NonlinearCriticalSpeed("path", 20.5, 20.5, (), {}, {}, (), "supercritical", (), 1e-5)
    assert against_fold_amplitude(_ramp_result(), supercritical) is None  # the critical speed is no fold


@pytest.mark.parametrize("method", ["ramp", "continuation"])
def test_progress_goes_to_stderr(method, capsys, monkeypatch):
    import json

    import railhunt.nonlinear.critical as critical
    from railhunt.cli import main

    def fake(*a, progress=None, **k):
        progress(*((1, 10, 30.0) if method == "ramp" else (1, 12)))
        return _ramp_result() if method == "ramp" else _path_result()

    monkeypatch.setattr(critical, method, fake)
    assert main(["nonlinear", "critical-speed", "--method", method, "--json"]) == 0
    captured = capsys.readouterr()
    json.loads(captured.out)  # stdout is the JSON alone
    assert captured.err.startswith(f"railhunt: {method}: ")


@pytest.mark.parametrize("method", ["ramp", "continuation"])
def test_a_floor_above_the_flange_clearance_is_refused(method, capsys):
    from railhunt.cli import main

    argv = ["nonlinear", "critical-speed", "--method", method, "--floor", "10mm"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("railhunt: error: --floor 10 mm is above the flange clearance 9.1 mm")


@pytest.mark.slow
def test_a_ramp_reports_progress_by_tenths_and_keeps_its_envelope():
    import railhunt
    from railhunt.nonlinear.deceleration import ramp
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters(), creep="she", flange="spring")
    calls = []
    r = ramp(veh, 30.0, 29.0, rate=1.0, settle=0.5, progress=lambda *a: calls.append(a))
    assert [c[:2] for c in calls] == [(k, 10) for k in range(1, 11)]
    assert calls[-1][2] == pytest.approx(29.0, abs=1e-2)
    s = r.ramp["speed"]
    assert s.size > 4 and np.all(np.diff(s) < 0) and 29.0 <= s.min() and s.max() <= 30.0
    assert r.settings["criterion"] == "0.5 of the settled amplitude"


@pytest.mark.slow
def test_a_ramp_without_a_cycle_at_its_start_reports_none():
    """Far below the Hopf point (24.18 m/s) a 1 mm disturbance dies out while settling: no speed, a note."""
    import railhunt
    from railhunt.nonlinear.deceleration import ramp
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters(), creep="she", flange="spring")
    r = ramp(veh, 15.0, 14.0, rate=1.0, disturbance={"y1": 0.001})
    assert r.nonlinear_critical_speed is None and "died out" in r.settings["note"]


def test_a_ramp_starts_from_a_state_or_a_disturbance_not_both():
    import railhunt
    from railhunt.nonlinear.deceleration import ramp
    from railhunt.nonlinear.vehicle import vehicle

    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters(), creep="she", flange="spring")
    with pytest.raises(RailhuntError, match="not both"):
        ramp(veh, 25.0, 24.0, rate=1.0, x0=np.zeros(veh.n_states), disturbance={"y1": 0.001})
    with pytest.raises(RailhuntError, match="x0 must be a state of"):
        ramp(veh, 25.0, 24.0, rate=1.0, x0=np.zeros(3))
