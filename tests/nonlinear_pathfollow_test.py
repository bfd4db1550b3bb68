"""Path following of periodic orbits on systems whose cycles are known in closed form.

- The subcritical Hopf normal form r' = r (mu + r^2 - r^4), theta' = omega, in Cartesian
  coordinates with a stiff, slaved third state: cycles at r^2 = (1 +- sqrt(1 + 4 mu)) / 2, the fold
  at mu = -1/4, the outer cycle stable and the inner one unstable, the radial Floquet multiplier
  exp(T d(r')/dr) = exp(T (2 r^2 - 4 r^4)) on a cycle (mu = r^2 - r^4 there), T = 2 pi / omega.
- The supercritical one r' = r (mu - r^2): r^2 = mu, stable, multiplier exp(-2 mu T), no fold.
- A van der Pol oscillator with a cubic stiffness, x'' - (mu - x^2) x' + w0^2 x + k3 x^3 = 0:
  harmonic balance x = A cos(w t) gives (the mean power of the damping term over a cycle vanishes)
  mu A^2 w^2 / 2 - A^4 w^2 / 8 = 0, A = 2 sqrt(mu), and (the first harmonic of the stiffness)
  w^2 = w0^2 + (3/4) k3 A^2 = w0^2 + 3 k3 mu, both to first order in mu.
"""

from __future__ import annotations

import numpy as np
import pytest

from railhunt.errors import RailhuntError
from railhunt.nonlinear.diagram import diagram
from railhunt.nonlinear.pathfollow import hopf_point
from railhunt.nonlinear.periodic import floquet, shoot


class NormalForm:
    """r' = r (mu + s r^2 - q r^4), theta' = omega; z' = -lam z + x1^2 (a stiff state slaved to the cycle)."""

    def __init__(self, s=1.0, q=1.0, omega=2.0, lam=50.0):
        self.s, self.q, self.omega, self.lam = s, q, omega, lam
        self.dim, self.reference, self.labels = 3, 0, ("x1",)
        self.state_scale = np.ones(3)

    def _g(self, x, v):
        r2 = x[0] ** 2 + x[1] ** 2
        return v + self.s * r2 - self.q * r2**2, (self.s - 2 * self.q * r2) * 2 * x[:2]

    def f(self, x, v):
        g, _ = self._g(x, v)
        return np.array([g * x[0] - self.omega * x[1], g * x[1] + self.omega * x[0], -self.lam * x[2] + x[0] ** 2])

    def linearise(self, x, v):
        g, dg = self._g(x, v)
        J = np.array(
            [
                [g + x[0] * dg[0], x[0] * dg[1] - self.omega, 0.0],
                [x[1] * dg[0] + self.omega, g + x[1] * dg[1], 0.0],
                [2 * x[0], 0.0, -self.lam],
            ]
        )
        return self.f(x, v), J

    def samples(self, x):
        return x[..., :1]


class VanDerPolDuffing:
    """x'' - (mu - x^2) x' + w0^2 x + k3 x^3 = 0 as a first-order system in (x, x')."""

    def __init__(self, w0=1.0, k3=1.0):
        self.w0, self.k3 = w0, k3
        self.dim, self.reference, self.labels = 2, 0, ("x",)
        self.state_scale = np.ones(2)

    def f(self, x, v):
        return np.array([x[1], (v - x[0] ** 2) * x[1] - self.w0**2 * x[0] - self.k3 * x[0] ** 3])

    def linearise(self, x, v):
        J = np.array([[0.0, 1.0], [-2 * x[0] * x[1] - self.w0**2 - 3 * self.k3 * x[0] ** 2, v - x[0] ** 2]])
        return self.f(x, v), J

    def samples(self, x):
        return x[..., :1]


@pytest.fixture(scope="module")
def subcritical():
    return diagram(NormalForm(), -0.4, 0.1, dv_max=0.05, v_scale=0.1)


@pytest.mark.slow
def test_subcritical_fold_amplitudes_and_stability_in_closed_form(subcritical):
    d = subcritical
    assert d.hopf_criticality == "subcritical"
    assert abs(d.hopf_speed) < 1e-8
    assert d.folds == pytest.approx([-0.25], abs=1e-4)  # the saddle-node of cycles
    assert d.critical_speed == pytest.approx(-0.25, abs=1e-4)
    assert d.critical_amplitude == pytest.approx(np.sqrt(0.5), rel=1e-3)  # r^2 = 1/2 at the fold
    checked = {True: 0, False: 0}
    for o in d.orbits:
        r2, mu = o.amplitude**2, o.speed
        root = np.sqrt(max(1 + 4 * mu, 0.0))
        outer = r2 > 0.5
        expected = (1 + root) / 2 if outer else (1 - root) / 2
        if abs(r2 - 0.5) > 0.05:  # away from the fold, where both roots meet
            assert r2 == pytest.approx(expected, rel=2e-3, abs=1e-5)
            assert o.stable == outer  # the outer cycle attracts, the inner one repels
            checked[outer] += 1
        assert o.period == pytest.approx(np.pi, rel=1e-6)  # 2 pi / omega, omega = 2
    assert checked[True] >= 3 and checked[False] >= 3


@pytest.mark.slow
def test_floquet_multipliers_of_the_normal_form(subcritical):
    lam = NormalForm().lam
    for o in subcritical.orbits[1:]:
        r2, T = o.amplitude**2, o.period
        radial = np.exp(T * (2 * r2 - 4 * r2**2))
        mu = np.sort(np.abs(o.multipliers))[::-1]
        # the radial multiplier, and the stiff slaved state's exp(-lam T) (below 1e-200: zero)
        assert abs(o.multipliers).max() == pytest.approx(max(radial, np.exp(-lam * T)), rel=2e-3)
        assert mu[-1] < 1e-6
        assert o.trivial_error < 1e-4  # the trivial multiplier is 1


def test_supercritical_branch():
    d = diagram(NormalForm(s=-1.0, q=0.0), -0.2, 0.3, dv_max=0.05, v_scale=0.1)
    assert d.hopf_criticality == "supercritical"
    assert d.folds == []
    assert d.critical_speed == pytest.approx(0.0, abs=5e-3)  # the stable cycles start at the Hopf point
    for o in d.orbits:
        assert o.amplitude**2 == pytest.approx(o.speed, rel=2e-3)
        assert o.stable
        assert o.largest_multiplier == pytest.approx(np.exp(-2 * o.speed * o.period), rel=2e-3)
    assert max(o.speed for o in d.orbits) >= 0.3


def test_harmonic_balance_of_a_self_excited_oscillator_with_cubic_stiffness():
    sysm = VanDerPolDuffing(w0=1.0, k3=1.0)
    d = diagram(sysm, -0.05, 0.06, dv_max=0.01, v_scale=0.01, amplitude=0.02)
    assert d.hopf_speed == pytest.approx(0.0, abs=1e-9)
    assert d.hopf_criticality == "supercritical"
    pts = [o for o in d.orbits if 0.01 <= o.speed <= 0.06]
    assert len(pts) >= 3
    for o in pts:
        mu = o.speed
        assert o.amplitude == pytest.approx(2 * np.sqrt(mu), rel=0.02)
        assert 2 * np.pi / o.period == pytest.approx(np.sqrt(1 + 3 * mu), rel=3e-3)
        assert o.stable
    # the frequency rises with the amplitude (a hardening spring): the shift is the cubic stiffness'
    w = [2 * np.pi / o.period for o in pts]
    assert np.all(np.diff(w) * np.sign(np.diff([o.speed for o in pts])) > 0)


def test_monodromy_is_the_derivative_of_the_shooting_map():
    s = NormalForm(lam=50.0)
    x0, T, v = np.array([0.7, 0.1, 0.05]), 3.0, -0.2
    shot = shoot(s, x0, T, v)
    for j in range(3):
        e = np.zeros(3)
        e[j] = 1e-6
        plus = shoot(s, x0 + e, T, v, fractions=shot.fractions).end
        minus = shoot(s, x0 - e, T, v, fractions=shot.fractions).end
        assert np.allclose((plus - minus) / 2e-6, shot.monodromy[:, j], atol=1e-6)
    dv = (
        shoot(s, x0, T, v + 1e-6, fractions=shot.fractions).end
        - shoot(s, x0, T, v - 1e-6, fractions=shot.fractions).end
    ) / 2e-6
    assert np.linalg.norm(dv - shot.dv) < 0.02 * np.linalg.norm(dv)  # f_v frozen per step: first order, Newton only
    assert np.allclose(shot.f_end, s.f(shot.end, v))


def test_floquet_removes_the_trivial_multiplier():
    mu, err = floquet(np.diag([0.3, 1.0 + 1e-9, -1.2]))
    assert err == pytest.approx(1e-9, rel=1e-6)
    assert mu.tolist() == [-1.2, 0.3]


def test_hopf_point_and_refusals():
    vh, omega, q, side = hopf_point(NormalForm(), -1.0, 1.0)
    assert abs(vh) < 1e-9 and omega == pytest.approx(2.0) and side == 1.0
    assert abs(q[0] - 1.0) < 1e-12  # normalised in the reference state
    assert hopf_point(NormalForm(), 0.1, 1.0) is None
    with pytest.raises(RailhuntError, match="no Hopf point"):
        diagram(NormalForm(), 0.1, 1.0, dv_max=0.1)
    with pytest.raises(RailhuntError, match="step"):
        diagram(NormalForm(), -1.0, 1.0, dv_max=3.0)
    with pytest.raises(RailhuntError, match="step"):
        diagram(NormalForm(), -1.0, 1.0, dv_max=-0.1)


@pytest.mark.slow
def test_a_branch_from_a_given_cycle_below_the_hopf_range():
    # the range [-0.24, -0.05] holds no Hopf point; the outer cycle at -0.1 starts the branch, which
    # follows to the fold at -1/4 and back along the inner, unstable cycles
    r = np.sqrt((1 + np.sqrt(1 - 0.4)) / 2)
    d = diagram(NormalForm(), -0.3, -0.05, dv_max=0.05, v_scale=0.1, cycle=(np.array([r * 1.01, 0.0, 0.0]), 3.2, -0.1))
    assert d.hopf_speed is None
    assert d.folds == pytest.approx([-0.25], abs=1e-4)
    assert d.critical_speed == pytest.approx(-0.25, abs=1e-4)
    assert any(not o.stable for o in d.orbits) and any(o.stable for o in d.orbits)


def test_a_branch_whose_corrector_fails_ends_with_the_reason_at_its_last_point(monkeypatch):
    """Newton's method made to fail from the cycles beyond 0.3 (a corner it cannot pass, as flange contact): the
    branch from the Hopf point stops at its last converged orbit, before the fold, and says so, not in silence."""
    import railhunt.nonlinear.pathfollow as pathfollow

    real = pathfollow.corrector

    def corrector(system, o, h, D, rtol):
        return None if o.amplitude > 0.3 else real(system, o, h, D, rtol)

    monkeypatch.setattr(pathfollow, "corrector", corrector)
    d = diagram(NormalForm(), -0.4, 0.1, dv_max=0.05, v_scale=0.1)
    (end,) = [e for e in d.events if e.kind == "end"]
    last = d.branch("hopf")[-1]
    assert end.speed == last.speed and end.amplitude == last.amplitude > 0.3
    assert max(o.amplitude for o in d.orbits) == last.amplitude  # nothing followed beyond it
    assert end.extra["reason"] == "the corrector fails however short the step"
    assert any(n.startswith("the hopf branch stopped at") and n.endswith("however short the step") for n in d.notes)
    assert not [e for e in d.events if e.kind == "fold"] and d.critical_speed is None  # no stable orbit reached
