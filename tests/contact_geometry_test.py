"""Contact geometry: symmetry, no penetration, a cone on a real rail, two-point contact, the conical table."""

from __future__ import annotations

import inspect
import json
import math

import numpy as np
import pytest

from railhunt.contact.geometry import FIELDS, ContactTable, _Side, conical, contact_table
from railhunt.contact.track import make_track
from railhunt.errors import RailhuntError


@pytest.fixture(scope="module")
def table() -> ContactTable:
    return contact_table("S1002", "60E1", inclination="1/40", gauge=1.435, flange_back=1.360, y_max=0.008)


def test_symmetric_pair_gives_odd_and_even_functions(table):
    rev = slice(None, None, -1)
    assert np.allclose(table.delta_r, -table.delta_r[rev], atol=1e-9)
    assert np.allclose(table.roll, -table.roll[rev], atol=1e-10)
    assert np.allclose(table.lift, table.lift[rev], atol=1e-9)
    assert np.allclose(table.contact_angle_left, table.contact_angle_right[rev], atol=1e-8)
    k = table.y.size // 2
    assert table.delta_r[k] == pytest.approx(0.0, abs=1e-9) and table.lift[k] == 0.0
    assert np.all(np.diff(table.delta_r) >= -1e-9)  # Delta r never decreases with y for this pair


def test_both_wheels_touch_and_nowhere_penetrate(table):
    """At the solved roll, recompute the gaps on the full 0.01 mm wheel grid: equal minima on both sides."""
    track = make_track("S1002", "60E1", inclination="1/40", gauge=1.435, flange_back=1.360)
    wheel = track.wheel_left
    for y in (-0.0061, -0.002, 0.0, 0.0013, 0.0047, 0.0075):
        phi = table.at(y)["roll"]
        c, sn = math.cos(phi), math.sin(phi)
        gaps = []
        for sign in (1, -1):
            side = _Side(track, sign)
            yl, zl = sign * (track.offset_left + wheel.y), -(0.46 + wheel.z)
            yw, zw = y + yl * c - zl * sn, yl * sn + zl * c
            zr, _ = track.rail_height(yw, sign)
            inside = (yw > side.rail_lo) & (yw < side.rail_hi)
            gaps.append((zw - zr)[inside].min())
        assert gaps[0] == pytest.approx(gaps[1], abs=2e-8)  # one lowering closes both gaps: both wheels touch


def test_cone_on_a_rounded_rail_gives_delta_r_2_gamma_y(tmp_path):
    gamma = 0.05
    s = np.linspace(-0.06, 0.06, 241)
    path = tmp_path / "cone.csv"
    path.write_text("y,z\n" + "\n".join(f"{float(a)!r},{float(-gamma * a)!r}" for a in s))
    t = contact_table(str(path), "60E1", inclination=0.0, gauge=1.435, flange_back=1.36, y_max=0.005, step=5e-4)
    # contact where the rail's slope is the cone's (in the rolled wheelset): on the rail's R80 arc
    assert np.allclose(np.tan(t.contact_angle_left - t.roll), gamma, atol=1e-9)
    assert np.allclose(t.curvature_rail_left, 1 / 0.080)
    # first-order kinematics of the rigid rolled wheelset: the contact moves on the wheel by y + r0 phi, on the
    # rail by R phi (R = 80 mm), so Delta r = 2 gamma (y + (r0 + R) phi); and phi = Delta r / (2 e)
    expected = 2 * gamma * (t.y + (0.46 + 0.080) * t.roll)
    assert np.allclose(t.delta_r, expected, rtol=2e-3, atol=1e-9)
    e = (t.contact_y_left - t.contact_y_right) / 2
    assert np.allclose(np.sin(t.roll), t.delta_r / (2 * e), rtol=1e-2, atol=1e-12)


def test_flange_contact_jump_detected(table):
    jumps = [j for j in table.jumps if j["side"] == "left" and 0.004 < j["y_after"] < 0.0075]
    assert jumps, table.jumps
    assert any(j["contact_y_after"] < j["contact_y_before"] - 0.003 for j in jumps)  # moves toward the flange
    assert any(a <= jumps[0]["y_before"] and jumps[0]["y_after"] <= b for a, b in table.two_point_contact)
    assert any(a <= -jumps[0]["y_after"] + 1e-12 and -jumps[0]["y_before"] <= b + 1e-12
               for a, b in table.two_point_contact)  # fmt: skip


def test_conical_table_is_the_linear_model():
    t = conical(0.14, 0.46, 0.7175, y_max=0.005)
    assert np.allclose(t.delta_r, 2 * 0.14 * t.y)
    assert np.allclose(np.sin(t.roll), 0.14 * t.y / 0.7175)
    v = t.at(np.array([[0.001, -0.002], [0.0025, 0.0]]))
    assert v["delta_r"].shape == (2, 2) and v["delta_r"][1, 0] == pytest.approx(2 * 0.14 * 0.0025)
    assert set(FIELDS) <= set(v)


def test_interfaces_and_bad_input(table):
    d = table.to_dict()
    for key in ("y", "delta_r", "contact_angle_left", "contact_angle_right", "roll", "rolling_radius_left",
                "rolling_radius_right", "two_point_contact", "lift"):  # fmt: skip
        assert key in d
    back = ContactTable.from_dict(json.loads(json.dumps(d)))
    assert np.array_equal(back.delta_r, table.delta_r) and back.e0 == table.e0
    assert back.two_point_contact == table.two_point_contact
    with pytest.raises(RailhuntError, match="outside the contact table"):
        table.at(0.0081)
    with pytest.raises(RailhuntError, match="do not overlap"):
        contact_table("S1002", "60E1", gauge=1.60, flange_back=1.36, y_max=0.002, step=5e-4)
    with pytest.raises(RailhuntError, match="do not overlap"):
        contact_table("S1002", "60E1", gauge=1.435, flange_back=1.10, y_max=0.002, step=5e-4)


def test_windowed_search_finds_the_full_grid_minimum():
    """The coarse-then-fine search gives the minimum of the exhaustive 0.02 mm search, at every solved position."""
    t = contact_table("S1002", "60E1", inclination="1/20", gauge=1.435, flange_back=1.360, y_max=0.008, step=2e-4)
    track = make_track("S1002", "60E1", inclination="1/20", gauge=1.435, flange_back=1.360)
    for sign in (1, -1):
        side = _Side(track, sign)
        fast = side.minimum(t.y, t.roll, side.candidates(t.y, t.roll), 1e-5)
        full = side.minimum(t.y, t.roll, None, 1e-5)
        assert np.array_equal(fast["i"], full["i"]) and np.array_equal(fast["gap"], full["gap"])
        assert np.array_equal(fast["second"], full["second"])
        assert np.allclose(fast["cy"], full["cy"], rtol=0, atol=1e-15)


def test_contact_table_places_the_track_as_make_track_does():
    """contact_table repeats make_track's placement keywords (no **kwargs): same names, same defaults."""
    table = inspect.signature(contact_table).parameters
    for name, p in inspect.signature(make_track).parameters.items():
        assert name in table and table[name].default == p.default and table[name].kind == p.kind, name
