"""coach17 on conical wheels, each creep law: the path following's critical speed against simulations.

The nonlinear critical speed is the lowest speed of a stable cycle on the branch from the Hopf point
(the path following, :func:`railhunt.nonlinear.critical.path`). Simulations at constant speed started
on that cycle must keep it for 60 s 1 % above that speed and lose it 1 % below. A deceleration ramp
passes the saddle-node slowly, so the oscillation dies out below the fold, the closer the slower the
ramp (Haberman 1979; the normal form's constants are checked in ``nonlinear_ramp_test.py``).

The three laws, flange spring (14.6 MN/m beyond 9.1 mm), mu = 0.3:

- ``she`` and ``polach``: from the Hopf point (24.180 m/s) the branch of unstable small cycles
  falls (with Polach's law after a rise of 0.011 m/s to a fold at 0.14 mm) to a fold (SHE 23.850 m/s,
  7.05 mm; Polach 24.030 m/s, 7.08 mm), where it turns into the stable hunting cycle, whose largest
  nontrivial Floquet multiplier near the fold is about 0.994 per 0.41 s period (a relaxation time
  T / |ln mu| of about 70 s): below the fold the cycle is lost slowly.
- ``linear`` (Kalker's linear law): below the flange clearance the forces are linear but for the
  conical geometry's contact angles, so the branch from the Hopf point rises almost vertically (0 to
  6.4 mm within 0.011 m/s of the Hopf speed), then turns to higher speeds: the critical speed is the
  Hopf speed. Below it the cycle decays at the centred running's rate, the real part of the
  critical eigenvalue (-0.0058 1/s at 0.99 x), which the test checks.

The path following runs over 10-25.5 m/s in 1 m/s steps from the Hopf point: the default
``railhunt nonlinear critical-speed`` (10-40 m/s, 2.5 m/s, a second branch from the cycle simulated
at 40 m/s) follows the same branch on to the flange and reports the same speed (measured: SHE
23.850, Polach 24.030, linear 24.180 m/s). README.md's nonlinear paragraph prints the SHE Hopf point
and fold (checked here).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import railhunt
from railhunt.nonlinear.bifurcation import centred_abscissa
from railhunt.nonlinear.critical import continuation, path, ramp
from railhunt.nonlinear.deceleration import against_fold_amplitude
from railhunt.nonlinear.simulate import integrate
from railhunt.nonlinear.vehicle import vehicle
from railhunt.response.track import FlatTrack

LAWS = ("she", "polach", "linear")


@pytest.fixture(scope="module", params=LAWS)
def conical(request):
    """The vehicle, the path following's result and its orbits (with their states), per creep law."""
    m = railhunt.load_model("coach17")
    veh = vehicle(m, m.parameters(), creep=request.param, flange="spring")
    orbits = []
    result = path(veh, 10.0, 25.5, 1.0, simulate_start=False, progress=orbits.append)
    return request.param, veh, result, orbits


def _lowest_stable(orbits):
    return min((o for o in orbits if o.stable), key=lambda o: o.speed)


@pytest.mark.long
def test_the_critical_speed_is_the_fold_or_the_hopf_point(conical):
    law, _, r, orbits = conical
    v_c, v_h = r.nonlinear_critical_speed, r.linear_critical_speed
    lowest = _lowest_stable(orbits)  # the lowest stable orbit computed; the fold is located between orbits
    assert v_c <= lowest.speed < v_c + 0.1
    for o in orbits:
        assert o.trivial_error < 1e-2
    if law == "linear":
        # the branch rises (almost) vertically from the Hopf point: every cycle below 6 mm within 0.015 m/s of it
        # (measured: a fold at 24.191 m/s, 0.16 mm, and one at 24.1805 m/s, 2.7 mm, on the way up)
        assert v_c == pytest.approx(v_h, abs=2e-3)
        assert all(abs(o.speed - v_h) < 0.015 for o in orbits if o.amplitude < 6e-3)
        return
    # the stable cycle turns at a fold below the Hopf point; with Polach's law the small cycles leave the Hopf
    # point to higher speeds by 0.011 m/s (a fold at 0.14 mm: locally supercritical) before they turn back
    assert v_c == pytest.approx(min(r.folds), abs=1e-9) and v_c < v_h
    assert all(f < v_h + 0.02 for f in r.folds)
    assert r.hopf_criticality == ("subcritical" if law == "she" else "supercritical")
    below = [o for o in orbits if o.speed < v_h]
    # between the fold and the Hopf point: an unstable small cycle and a stable large one at each speed
    assert any(o.stable for o in below) and any(not o.stable for o in below)
    if law == "she":
        readme = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
        claim = f"Hopf point at {v_h:.2f} m/s, subcritical; fold at {v_c:.2f} m/s (lowest stable cycle "
        claim += f"{lowest.amplitude * 1e3:.1f} mm)"
        assert claim in readme, f"README.md's nonlinear paragraph is stale: expected {claim!r}"
        assert f"persists {100 * (v_h - v_c) / v_h:.1f} %" in readme


def _amplitudes(veh, v, x0, duration, window=10.0):
    """Half peak-to-peak of the leading wheelset in consecutive windows of a constant-speed run."""
    r = integrate(veh, v, FlatTrack(), duration, 2e-3, x0=x0)
    u = r.wheelrail["u"][:, 0]
    k = np.floor(r.t / window).astype(int)
    return np.array([0.5 * float(np.ptp(u[k == i])) for i in range(int(duration / window))])


@pytest.mark.long
def test_the_hunting_cycle_holds_above_the_critical_speed_and_is_lost_below(conical):
    law, veh, r, orbits = conical
    v_c, start = r.nonlinear_critical_speed, _lowest_stable(orbits)  # the hunting cycle at the critical speed
    above = _amplitudes(veh, 1.01 * v_c, start.x0, 60.0)
    below = _amplitudes(veh, 0.99 * v_c, start.x0, 60.0)
    assert np.all(above > 0.95 * start.amplitude)  # kept (it grows towards the larger cycle at 1.01 x)
    assert np.all(np.diff(below) < 0) and below[-1] < 0.8 * start.amplitude  # lost: falling, window by window
    if law == "linear":  # below the flange the motion is the linear one: it decays at the critical eigenvalue's rate
        rate = np.log(below[-1] / below[0]) / 50.0
        assert rate == pytest.approx(centred_abscissa(veh, 0.99 * v_c), rel=0.25)


@pytest.fixture(scope="module")
def ramps(conical):
    """Ramps at 0.05 and 0.2 m/s^2 to 19 m/s, started on the stable cycle nearest 25.5 m/s."""
    _, veh, _, orbits = conical
    top = max((o for o in orbits if o.stable and o.speed <= 25.6), key=lambda o: o.speed)
    return {rate: ramp(veh, top.speed, 19.0, rate=rate, x0=top.x0) for rate in (0.05, 0.2)}


@pytest.mark.long
def test_a_slow_ramp_read_at_the_fold_amplitude_lies_at_most_3_percent_below(conical, ramps):
    """Read at the critical cycle's amplitude (``--against-path``'s reading) a 0.05 m/s^2 ramp lies below the
    path's speed by at most 3 % (measured: SHE -1.5 %); read at half the settled amplitude (the ramp's own
    default, which does not know the fold) further below, the difference being the fall from the fold's
    amplitude at the centred running's slow decay (-0.016 to -0.037 1/s between 23.5 and 22.5 m/s)."""
    _, veh, r, _ = conical
    slow = ramps[0.05]
    at_fold = against_fold_amplitude(slow, r)
    assert at_fold["side"] == "below" and -3.0 <= at_fold["percent"] < 0
    assert slow.nonlinear_critical_speed < at_fold["speed"]
    # the envelope falls from the fold's amplitude to the default threshold no faster than the centred
    # running's decay at the lower speed allows (a lower bound on the fall time: the weak damping's share)
    fall = (at_fold["speed"] - slow.nonlinear_critical_speed) / 0.05
    rate = -centred_abscissa(veh, slow.nonlinear_critical_speed)
    assert fall >= np.log(r.critical_amplitude / slow.settings["threshold"]) / rate


@pytest.mark.long
def test_a_ramp_lags_less_the_slower_it_is(conical, ramps):
    """Slow passage through a saddle-node: the lag grows with the rate (as rate^(2/3) for a fold), with either
    reading; never above the path's speed."""
    _, _, r, _ = conical
    for reading in ("fold", "default"):
        v = {
            rate: (against_fold_amplitude(x, r)["speed"] if reading == "fold" else x.nonlinear_critical_speed)
            for rate, x in ramps.items()
        }
        assert v[0.2] < v[0.05] <= r.nonlinear_critical_speed, reading


@pytest.mark.long
def test_the_stepped_continuation_finds_the_critical_speed_within_its_resolution(conical):
    """Stepping down from the flange cycle at 27.5 m/s in 2.5 m/s steps, bisected four times (0.156 m/s), each
    cycle near the fold held 60 s: the fold's ghost is no cycle (2 s windows alone took it for one down to
    23.28 m/s with SHE creep), so the stepping brackets the path's critical speed (measured from 40 m/s, the
    command's default: Polach 24.0625 m/s against 24.030)."""
    _, veh, r, _ = conical
    cont = continuation(veh, 20.0, 27.5, 2.5, refine=4)
    v_c, resolution = r.nonlinear_critical_speed, 2.5 / 2**4
    # above the fold by at most the bisection's last interval; below it by no more than the 60 s hold resolves (1 %)
    assert 0.99 * v_c <= cont.nonlinear_critical_speed <= v_c + resolution


@pytest.mark.long
def test_the_hunting_walk_keeps_the_cycle_above_the_critical_speed_and_loses_its_ghost_below(conical):
    """The default run's walk (:func:`railhunt.nonlinear.hunting.settle`, 60 s in 5 s windows) tells the
    hunting from the fold's ghost: from the cycle at the critical speed it keeps the motion at 1.01 x and
    loses it at 0.99 x, where the amplitude decays slowly, far above the 0.2 mm floor, for the whole
    minute (without the fall test the walk counted that ghost as hunting and the default conical run
    reported 22.5 m/s with SHE creep)."""
    from railhunt.nonlinear.hunting import settle

    _, veh, r, orbits = conical
    v_c, start = r.nonlinear_critical_speed, _lowest_stable(orbits)
    kept, _, _ = settle(veh, 1.01 * v_c, start.x0)
    lost, amps, _ = settle(veh, 0.99 * v_c, start.x0)
    assert kept and not lost
    assert min(amps) > 2e-4  # lost by the fall test, not by the floor
