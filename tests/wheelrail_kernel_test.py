"""The wheel-rail kernel's fast forms compute what the plain forms do.

The kernel (issue 22 item 7) evaluates the contact on tiny arrays, where every NumPy call costs its call: the
geometry's rows laid out left-right-left, constants at the operands' shape, the wheel-rail functions printed with
subtractions instead of negations, a uniform table's look-up with an end interval. Each is checked here against an
independent or plain evaluation of the same quantity.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

import railhunt
from railhunt.contact.geometry import contact_table
from railhunt.contact.linear import centred_contact
from railhunt.nonlinear.vehicle import vehicle
from railhunt.nonlinear.wheelrail import conical_geometry, table_geometry


@pytest.fixture(scope="module")
def s1002():
    table = contact_table("S1002", "60E1", inclination=1 / 40)
    return table, table_geometry(table)


def test_the_table_equals_scipys_pchip_inside_at_and_beyond_its_ends(s1002):
    """Values and slopes are SciPy's PchipInterpolator of the table's columns (an independent evaluation of the
    same interpolant), at the nodes, between them and exactly at both ends; beyond the ends, the end values and
    zero slope."""
    table, g = s1002
    cols = np.vstack(
        [table.rolling_radius_left, table.rolling_radius_right, table.contact_angle_left, table.contact_angle_right]
    )
    pp = PchipInterpolator(table.y, cols, axis=1)
    lo, hi = g.y_range
    u = np.concatenate([np.linspace(lo, hi, 2001), table.y, [lo, hi, np.nextafter(hi, 0.0)]])
    scale = np.abs(cols).max(axis=1, keepdims=True)
    assert np.all(np.abs(g(u) - pp(u)) <= 1e-13 * scale)
    slope = pp.derivative()(u)
    assert np.all(np.abs(g.derivative(u) - slope) <= 1e-9 * np.abs(slope).max(axis=1, keepdims=True))
    beyond = np.array([lo - 1e-3, lo - 1e-9, hi + 1e-9, hi + 1.0])
    ends = np.where(beyond < lo, cols[:, :1], cols[:, -1:])
    assert np.all(np.abs(g(beyond) - ends) <= 1e-14 * scale)
    assert np.array_equal(g.derivative(beyond), np.zeros((4, 4)))


@pytest.mark.parametrize("which", ["table", "conical"])
def test_the_kernels_rows_are_the_geometrys_left_right_left(s1002, which):
    """``wheels(u)``: r_L, r_R, r_L, delta_L, delta_R, delta_L, then e_L, e_R, e_L and the roll rate twice, then
    the creep rows, each bit for bit what ``__call__``, ``extras`` and ``creeps`` give."""
    g = s1002[1] if which == "table" else conical_geometry(0.15, 0.46, 0.9)
    u = np.linspace(-0.009, 0.009, 37).reshape(37, 1) + np.array([0.0, 1e-4, -2e-4])  # a batch of 3 wheelsets
    rows, extra, creep = g.wheels(u)
    c = g(u)
    assert np.array_equal(rows, c[[0, 1, 0, 2, 3, 2]])
    if which == "conical":
        assert extra is None and creep is None
        return
    assert np.array_equal(extra, g.extras(u)[[0, 1, 0, 2, 2]])
    assert np.array_equal(creep, g.creeps(u))


@pytest.fixture(scope="module")
def polach_s1002(s1002):
    model = railhunt.load_model("coach17")
    params = model.parameters()
    hz, _ = centred_contact(s1002[0], params["Q"])
    return vehicle(
        model, params, contact=s1002[0], creep="polach", flange="spring", law_options={"semi_axes": (hz.a, hz.b)}
    )


def test_a_batch_of_states_gives_each_states_forces(polach_s1002):
    """One vectorised evaluation of many states (with one track input for all, and a batch larger than the
    kernel keeps constants for) gives every state's own forces, and the forces per wheelset of ``forces``."""
    veh = polach_s1002
    wr = veh.wheelrail
    rng = np.random.default_rng(7)
    n = wr.n
    for rows in (5, 700):
        X = rng.normal(size=(rows, veh.n_states)) * 1e-4
        X[:, wr.iy] += rng.uniform(-0.009, 0.009, size=(rows, wr.iy.size))
        X[:, n + wr.iy] += rng.normal(size=(rows, wr.iy.size)) * 0.05
        eta = rng.normal(size=len(veh.model.inputs)) * 1e-3
        F = wr.state_forces(X, eta, 33.0)
        assert F.shape == (2, rows, wr.iy.size)
        for i in (0, rows // 2, rows - 1):
            np.testing.assert_allclose(F[:, i], wr.state_forces(X[i], eta, 33.0), rtol=1e-14, atol=1e-9)
        lat, yaw = wr.forces(X[:, :n], X[:, n : 2 * n], np.broadcast_to(eta, (rows, eta.size)), 33.0)
        np.testing.assert_allclose(lat, F[0], rtol=1e-14, atol=1e-9)
        np.testing.assert_allclose(yaw, F[1], rtol=1e-14, atol=1e-9)


def test_the_state_derivative_is_the_linear_part_plus_the_contact_forces(polach_s1002):
    """x' of ``rhs`` (one product of [A(v), P]) equals A(v) x plus the wheel-rail forces through M^-1 built by
    hand, and ``linearise`` returns the same x' and a Jacobian whose wheel-rail columns are finite differences."""
    veh = polach_s1002
    wr = veh.wheelrail
    n, v = wr.n, 31.0
    rng = np.random.default_rng(3)
    x = rng.normal(size=veh.n_states) * 1e-4
    x[wr.iy[0]] = 0.006
    f = veh.rhs(x, None, v)
    lat, yaw = wr.state_forces(x, None, v)
    F = np.zeros(n)
    F[wr.iy], F[wr.ipsi] = lat, yaw
    expected = veh.state_matrix(v)[n:] @ x + np.concatenate([np.linalg.solve(veh.M, F), np.zeros(veh.n_states - 2 * n)])
    np.testing.assert_allclose(f[n:], expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())
    f0, J, _ = veh.linearise(x, None, v)
    np.testing.assert_allclose(f0, f, rtol=1e-14, atol=1e-14 * np.abs(f).max())
    j = n + wr.iy[0]  # the leading wheelset's lateral rate: a central difference of rhs
    h = 1e-6
    e = np.zeros(veh.n_states)
    e[j] = h
    column = (veh.rhs(x + e, None, v) - veh.rhs(x - e, None, v)) / (2 * h)
    np.testing.assert_allclose(J[:, j], column, rtol=1e-4, atol=1e-6 * np.abs(column).max())


def test_the_subtracting_printer_computes_bit_for_bit_what_the_plain_one_does():
    """The wheel-rail functions are printed as ``b - a`` where the plain printer writes ``-a + b``: fewer
    operations, the same floating-point values (on random arrays of both signs, every expression)."""
    from derivation import wheelrail
    from derivation.numpyprint import RhsPrinter, SubtractingPrinter

    F = wheelrail.formulation()
    exprs = [F.xi_x, F.xi_y, F.phi, *F.normal, F.normal_wheel, F.lateral, F.yaw]
    rng = np.random.default_rng(11)
    names = sorted({s.name for e in exprs for s in e.free_symbols})
    values = {name: rng.normal(size=1000) * 10.0 ** rng.integers(-3, 4) for name in names}
    fewer = 0
    for expr in exprs:
        plain, short = RhsPrinter().doprint(expr), SubtractingPrinter().doprint(expr)
        a = eval(plain, {"np": np}, dict(values))  # noqa: S307 (our own printed expressions)
        b = eval(short, {"np": np}, dict(values))  # noqa: S307
        assert np.array_equal(a, b, equal_nan=True), (plain, short)
        fewer += plain.count("-") > short.count("-") or plain.count("(-") > short.count("(-")
    assert fewer >= 3  # the creepages, the normal force and the yaw moment lose a negation


@pytest.mark.parametrize(
    "law, options",
    [
        ("linear", {}),
        ("she", {}),
        ("polach", {}),
        ("polach", {"semi_axes": (6e-3, 4e-3), "k_a": 0.8, "k_s": 0.4}),
        ("polach", {"semi_axes": (6e-3, 4e-3), "friction_ratio": 0.4, "friction_decay": 0.6}),
    ],
)
def test_the_kernels_bound_law_call_is_the_law_called_by_its_keywords(law, options):
    """The kernel's bound call of a law (options bound once, the laws' scalars as arrays of the operands' shape)
    gives the public law's forces, called by its keywords, bit for bit: at saturating creepages, with spin, on
    a lifted wheel (N = 0, SHE and linear) and with the point coefficients' f33; Fy alone equals the full call's Fy;
    the keyword path (options the bound call does not take) gives the same."""
    from railhunt.nonlinear.creep import LAWS
    from railhunt.nonlinear.lawcall import KeywordCall, LawCall, law_call

    rng = np.random.default_rng(11)
    shape = (2, 5, 4)
    xi_x, xi_y = rng.normal(0.0, 3e-3, shape), rng.normal(0.0, 3e-3, shape)
    phi = rng.normal(0.0, 0.3, shape)
    N = rng.uniform(2e4, 9e4, shape)
    if law != "polach":
        N[0, 0, 0] = 0.0  # a lifted wheel (Polach's law divides by N)
    co = {"f11": rng.uniform(5e6, 1e7, shape), "f22": rng.uniform(5e6, 1e7, shape), "f23": rng.uniform(1e3, 3e3, shape)}
    co["f33"] = rng.uniform(1.0, 20.0, shape)
    v = 30.0
    call = law_call(law, options, 0.3)
    assert isinstance(call, LawCall)
    c = call.constants(shape)
    prepared = call.prepare(xi_x, xi_y, phi, c, v, co)
    kw = {"speed": v} if options.get("friction_ratio", 1.0) != 1.0 else {}
    expected = LAWS[law](xi_x, xi_y, phi, N, **co, **options, mu=0.3, **kw)
    got = call(xi_x, xi_y, phi, N, co, c, prepared, False)
    for a, b in zip(got, expected):
        assert np.array_equal(a, b, equal_nan=True)
    assert np.array_equal(call(xi_x, xi_y, phi, N, co, c, prepared, True)[1], expected[1], equal_nan=True)
    keyword = KeywordCall(law, options, 0.3)  # the kernel's other path (options the bound call does not take)
    got = keyword(xi_x, xi_y, phi, N, co, None, keyword.prepare(xi_x, xi_y, phi, None, v), False)
    for a, b in zip(got, expected):
        assert np.array_equal(a, b, equal_nan=True)
    assert isinstance(law_call(law, {**options, "unknown_option": 1.0}, 0.3), KeywordCall)
