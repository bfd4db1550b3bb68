"""coach17 on S1002/60E1 (1:40), Shen-Hedrick-Elkins creep, flange from the geometry: the small cycle and the hunting.

With the table's geometry C1 (PCHIP), the path following passes the small cycle's folds. Measured:
the Hopf point at 35.860 m/s is supercritical; the small cycle's branch turns at a fold at 36.261 m/s
(0.077 mm), comes back unstable to a fold at 33.767 m/s (0.113 mm), and is stable again above it up
to a Neimark-Sacker point near 36.5 m/s. The leading wheelset's amplitude stays below 0.25 mm, where
the contact point of S1002 on 60E1 jumps across the tread (the table's rolling-radius difference
jumps from 0.05 to 0.50 mm between y = 0.2 and 0.3 mm): this is the "small S1002 cycle".

The hunting motion of the leading bogie (1.2-1.5 mm at 32 m/s, its amplitude modulated over about ten
periods) is quasi-periodic: a torus around an unstable periodic hunting orbit, which Levenberg-Marquardt
finds from the centre of the motion's Poincare section. Followed down, that orbit restabilises at a
Neimark-Sacker point (measured near 25.3 m/s) and ends at a fold (measured 24.26 m/s, 0.36 mm), the
nonlinear critical speed; the stepped continuation's 24.22 m/s (floor 0.2 mm) is the same fold.

The hunting branch runs close to the contact point's jump across the tread: with two BLAS threads (another
rounding of the reductions) its downward part stalled at a non-smooth point before the fold. `make test-long`
runs with one BLAS thread, as these numbers were measured.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import railhunt
from railhunt.contact.geometry import contact_table
from railhunt.nonlinear.diagram import diagram
from railhunt.nonlinear.hunting import falls
from railhunt.nonlinear.periodic import VehicleSystem
from railhunt.nonlinear.simulate import integrate
from railhunt.nonlinear.vehicle import vehicle
from railhunt.response.track import FlatTrack

#: The vehicle these branches were measured on: the creep coefficients held at their centred values and the
#: creepages' rolling radius the model's nominal 0.46 m. The defaults since (coefficients that follow the contact
#: point, the wheelset turning at the table's centred radius r(0) = 0.45991 m) are another dynamical system,
#: whose diagram the closing note of issues 22/23 gives; these tests check the path following on this one.
MEASURED = {"coefficient_variation": "constant", "reference_radius": 0.46}


@pytest.fixture(scope="module")
def small_cycle():
    m = railhunt.load_model("coach17")
    table = contact_table("S1002", "60E1", inclination=1 / 40)
    veh = vehicle(m, m.parameters(), contact=table, creep="she", flange="geometry", **MEASURED)
    return veh, diagram(VehicleSystem(veh), 20.0, 40.0, dv_max=2.5, rtol=1e-6)


@pytest.mark.long
def test_the_small_cycle_branch_passes_its_folds(small_cycle):
    _, d = small_cycle
    assert d.hopf_criticality == "supercritical"
    assert d.hopf_speed == pytest.approx(35.86, abs=0.01)
    assert len(d.folds) == 2
    low, high = d.folds
    assert low < d.hopf_speed < high
    assert d.critical_speed == pytest.approx(low, abs=1e-9)
    assert not any(e.kind == "end" for e in d.events)  # no stop at a kink of the table any more
    orbits = d.branch("hopf")
    assert max(o.amplitude for o in orbits) < 0.25e-3  # inside the contact-point jump
    # between the lower fold and the Hopf point: a stable and an unstable small cycle at the same speed
    v = 0.5 * (low + d.hopf_speed)
    near = [o for o in orbits if abs(o.speed - v) < 0.5]
    assert any(o.stable for o in near) and any(not o.stable for o in near)
    assert all(o.trivial_error < 1e-2 for o in orbits)


def _amplitude(veh, v, x0, duration):
    r = integrate(veh, v, FlatTrack(), duration, 2e-3, x0=x0)
    u = r.wheelrail["u"][:, 0]
    return 0.5 * float(np.ptp(u[r.t > duration - 5.0]))


@pytest.mark.long
def test_the_small_cycle_holds_above_its_fold_and_is_lost_below(small_cycle):
    """Started on the stable cycle at the lower fold: kept 30 s at 1.01 x, decayed at 0.99 x."""
    veh, d = small_cycle
    low = d.folds[0]
    start = min((o for o in d.branch("hopf") if o.stable and o.speed < d.hopf_speed), key=lambda o: o.speed)
    above = _amplitude(veh, 1.01 * low, start.x0, 30.0)
    below = _amplitude(veh, 0.99 * low, start.x0, 30.0)
    assert above > 0.8 * start.amplitude
    assert below < 0.5 * start.amplitude


@pytest.fixture(scope="module")
def hunting_branch():
    """The motion simulated at 32 m/s, cut by a Poincare section, and the hunting branch in 23-27 m/s,
    started from the cycle simulated at 24.85 m/s (the speed critical-speed restarts at: the stepped
    continuation's lowest hunting speed, 24.22 m/s, plus four times its resolution 2.5 / 16 m/s)."""
    from railhunt.nonlinear.bifurcation import initial_state
    from railhunt.nonlinear.limitcycle import limit_cycle, poincare_section

    m = railhunt.load_model("coach17")
    table = contact_table("S1002", "60E1", inclination=1 / 40)
    veh = vehicle(m, m.parameters(), contact=table, creep="she", flange="geometry", **MEASURED)
    _, x = limit_cycle(veh, 32.0, initial_state(veh, None))
    torus = poincare_section(veh, 32.0, x)
    _, x = limit_cycle(veh, 24.85, initial_state(veh, None))
    start = poincare_section(veh, 24.85, x)
    system = VehicleSystem(veh)
    d = diagram(system, 23.0, 27.0, dv_max=1.0, rtol=1e-6, cycle=(start.centre, start.period, 24.85), label="hunting")
    return veh, torus, start, d


@pytest.mark.long
def test_the_hunting_orbit_loses_stability_at_a_neimark_sacker_point_and_folds_below(hunting_branch):
    """At 32 m/s the simulated hunting is quasi-periodic: its successive maxima spread over more than 10 %
    of the amplitude. At 24.85 m/s the orbit found from the simulated motion is stable; followed up in
    speed, a complex pair of multipliers leaves the unit circle (a Neimark-Sacker point: a torus is born);
    followed down, the branch folds and turns back unstable (a real multiplier above 1). The critical
    speed is that fold."""
    _, torus, _, d = hunting_branch
    assert d.hopf_speed is None
    assert torus.kind == "quasi-periodic" and torus.spread > 0.1
    up, down = d.branch("hunting up"), d.branch("hunting")
    assert down[0].speed == 24.85 and down[0].stable
    ns = [e for e in d.events if e.kind == "Neimark-Sacker" and e.branch == "hunting up"]
    assert len(ns) == 1 and 24.85 < ns[0].speed < 27.0
    above = [o for o in up if o.speed > ns[0].speed + 0.2]
    assert above and all(not o.stable for o in above)
    for o in above:  # the unstable multipliers are one complex pair
        out = o.multipliers[np.abs(o.multipliers) > 1]
        assert out.size == 2 and abs(out[0].imag) > 0.1
    fold = min(d.folds)
    assert 23.0 < fold < 24.85
    assert d.critical_speed == pytest.approx(fold, abs=1e-9)
    stable = [o for o in d.orbits if o.stable]
    assert all(fold - 1e-3 <= o.speed <= ns[0].speed + 1e-3 for o in stable)
    past = [o for o in down if o.speed > fold + 0.05 and o.amplitude < min(s.amplitude for s in stable)]
    assert past and all(not o.stable and np.isreal(o.multipliers[0]) for o in past)


@pytest.mark.long
def test_hunting_holds_1_percent_above_the_critical_speed_and_is_lost_1_percent_below(hunting_branch):
    """From the lowest stable hunting orbit: kept 30 s at 1.01 x the critical speed, lost at 0.99 x."""
    veh, _, _, d = hunting_branch
    v = d.critical_speed
    start = min((o for o in d.orbits if o.stable), key=lambda o: o.speed)
    above = _amplitude(veh, 1.01 * v, start.x0, 30.0)
    below = _amplitude(veh, 0.99 * v, start.x0, 30.0)
    assert above > 0.8 * start.amplitude
    assert below < 0.5 * start.amplitude


# --- the default vehicle (coefficients at the contact point, creepages at the table's r(0)), issue 23 ---

#: What critical-speed runs by default (--vmin 10 --vmax 40 --step 2.5, --floor 0.2 mm).
DEFAULT_RUN = (10.0, 40.0, 2.5)
FLOOR = 2e-4


def _run_from(veh, v, x0, duration=60.0):
    """Half the peak-to-peak of the leading wheelset in each 5 s of a constant-speed run, m."""
    r = integrate(veh, v, FlatTrack(), duration, 2e-3, x0=x0)
    u = r.wheelrail["u"][:, 0]
    return [0.5 * float(np.ptp(u[(r.t >= k) & (r.t < k + 5.0)])) for k in np.arange(0.0, duration, 5.0)]


@pytest.fixture(scope="module", params=["she", "polach"])
def default_vehicle(request):
    """The default critical-speed (path following, with the hunting walk) on the command's vehicle.

    As ``railhunt nonlinear critical-speed --wheel S1002 --rail 60E1 --creep LAW`` builds it: with Polach's law
    its spin formula, the semi-axes of the centred contact's ellipse (vehicle()'s default on profiles). Kalker's
    linear creep is not among the laws: it has no bounded hunting (see
    :func:`test_kalker_linear_law_has_no_bounded_hunting_and_says_so`)."""
    from railhunt.nonlinear.critical import path

    m = railhunt.load_model("coach17")
    table = contact_table("S1002", "60E1", inclination=1 / 40)
    veh = vehicle(m, m.parameters(), contact=table, creep=request.param, flange="geometry")
    return request.param, veh, path(veh, *DEFAULT_RUN)


@pytest.mark.long
def test_default_vehicle_hunting_holds_1_percent_above_and_is_lost_1_percent_below(default_vehicle):
    """The issue's done-when: the reported speed is the hunting's, not the small cycle's.

    The motion simulated at 40 m/s (the leading bogie in flange contact) is not a periodic orbit; the
    walk follows it down. Started on it at the lowest hunting speed, 60 s at constant speed keep it
    (above the floor, and at least 0.8 of the start) at 1.01 x the reported speed, and lose it (below
    the 0.2 mm floor) at 0.99 x. The branch born at the Hopf point stays inside the contact point's
    jump across the tread (below 0.25 mm) and is reported beside it, as the small cycle.
    """
    _, veh, r = default_vehicle
    v = r.nonlinear_critical_speed
    walk = r.settings["hunting_walk"]
    assert v is not None and walk.lowest is not None
    assert v <= walk.lowest + 1e-9  # the walk's lowest hunting speed, or a fold of the hunting branch below it
    assert r.critical_amplitude > 0.25e-3  # the hunting, beyond the contact-point jump
    if r.small_cycle_speed is not None:
        assert r.small_cycle_amplitude < 0.25e-3
    start = max(_run_from(veh, walk.lowest, walk.state, 5.0)[-1], FLOOR)
    above = _run_from(veh, 1.01 * v, walk.state)
    below = _run_from(veh, 0.99 * v, walk.state)
    assert above[-1] > FLOOR and above[-1] > 0.8 * start
    assert below[-1] < FLOOR or falls(below)  # gone, or leaving the hunting's ghost (the walk's test)


@pytest.mark.long
def test_default_vehicle_slow_ramp_lies_at_or_below_within_3_percent(default_vehicle):
    """A 0.05 m/s^2 ramp from 1.1 x the reported speed, on the hunting motion (10 s settled there): the
    speed at which the leading wheelset's peaks fall below the 0.2 mm floor for good lies at or below the
    reported speed by at most 3 % (a slow passage through the end of the hunting lags it)."""
    from railhunt.nonlinear.deceleration import envelope, loss_speed

    _, veh, r = default_vehicle
    v, walk = r.nonlinear_critical_speed, r.settings["hunting_walk"]
    s0 = integrate(veh, 1.1 * v, FlatTrack(), 10.0, 2e-3, x0=walk.state)
    ramp = integrate(veh, 1.1 * v, FlatTrack(), 0.2 * v / 0.05, 2e-3, x0=s0.state[-1], deceleration=0.05)
    lost = loss_speed(*envelope(ramp.speeds, ramp.wheelrail["u"][:, 0]), FLOOR)
    assert lost is not None
    assert 0.97 * v <= lost <= v


@pytest.mark.long
def test_the_guide_prints_the_default_vehicles_numbers(default_vehicle):
    """docs/guide/nonlinear.md's path-following table carries, per law, the Hopf point and the nonlinear
    critical speed that the default run gives (the row is written from this run, not typed)."""
    from pathlib import Path

    law, _, r = default_vehicle
    page = Path(__file__).resolve().parents[1] / "docs" / "guide" / "nonlinear.md"
    name = {"she": "SHE", "polach": "Polach"}[law]
    rows = [line for line in page.read_text(encoding="utf-8").splitlines()
            if line.startswith(f"| S1002/60E1, flange in the table, {name} |")]  # fmt: skip
    assert len(rows) == 1
    shown = (f"{r.linear_critical_speed:.3f} m/s", f"{r.nonlinear_critical_speed:.3f} m/s")
    assert all(s in rows[0] for s in shown), (shown, r.critical_kind, r.critical_amplitude, r.small_cycle_speed)


@pytest.mark.long
def test_kalker_linear_law_has_no_bounded_hunting_and_says_so():
    """With Kalker's linear law the creep forces do not saturate: the motion disturbed at 40 m/s leaves the
    track, and below the speed that keeps it the 6 mm disturbance falls inside the contact point's jump
    across the tread (the small cycle, below 0.25 mm). The default run answers: the Hopf point (the
    eigenvalues' crossing), no nonlinear critical speed, and the one line that says why. A 20 s run at
    31 m/s, between the Hopf point and the speeds tried, confirms it: after the first 5 s the motion is the
    small cycle (0.05 mm measured), nothing hunts beyond 0.25 mm."""
    from railhunt.nonlinear.bifurcation import initial_state
    from railhunt.nonlinear.critical import path

    m = railhunt.load_model("coach17")
    table = contact_table("S1002", "60E1", inclination=1 / 40)
    veh = vehicle(m, m.parameters(), contact=table, creep="linear", flange="geometry")
    r = path(veh, *DEFAULT_RUN)
    system = VehicleSystem(veh)
    abscissa = [np.linalg.eigvals(system.linearise(np.zeros(system.dim), v)[1]).real.max() for v in (28.9, 29.2)]
    assert abscissa[0] < 0 < abscissa[1] and 28.9 < r.linear_critical_speed < 29.2
    assert r.nonlinear_critical_speed is None and r.hopf_criticality is None and r.small_cycle_speed is None
    tried = r.settings["on_track"]
    kept = [v for v, what in tried if what != "leaves the track"]
    left = [v for v, what in tried if what == "leaves the track"]
    assert kept and left and max(kept) < min(left)  # one speed bracketed
    assert all(what == "below the floor" for v, what in tried if v in kept)
    assert r.settings["no_hunting"].startswith("no bounded hunting: the motion disturbed at 40 m/s leaves the track")
    windows = _run_from(veh, 31.0, initial_state(veh, None), 20.0)
    assert max(windows[1:]) < 0.25e-3, windows
    page = (Path(__file__).resolve().parents[1] / "docs" / "guide" / "nonlinear.md").read_text(encoding="utf-8")
    row = [line for line in page.splitlines() if line.startswith("| S1002/60E1, flange in the table, Kalker linear |")]
    assert len(row) == 1 and f"{r.linear_critical_speed:.3f} m/s" in row[0]
    assert all(f"{v:.2f}" in row[0] for v, _ in tried), (tried, row)
