"""The linearisation of the nonlinear contact at the centred running on real profiles: the creep law's tangent there.

On S1002/60E1 the centred wheels already carry a creep force: the contact angle gives each wheel a spin creepage
phi0 = -sin(delta0) / r0 (opposite on the two wheels, so the forces cancel on the wheelset), and Kalker's f23 phi0
is a lateral force of about 1 kN per wheel. A saturating law is linearised about that loaded point, not about
zero creep. For Shen, Hedrick & Elkins (1983) F = mu N g(u) along Kalker's force, u = |F_Kalker| / (mu N),
g(u) = u - u^2/3 + u^3/27: a perturbation along the (lateral) force sees the tangent g'(u) = 1 - 2u/3 + u^2/9,
one across it (longitudinal) the secant g(u)/u = 1 - u/3 + u^2/27. So the Hopf point of coach17 on S1002/60E1
depends on the law (30.175 m/s with SHE, 29.044 m/s with Kalker's linear law; docs/guide/nonlinear.md), while on
conical wheels (no contact angle, no spin at the centred running) every law gives 24.180 m/s. Polach's law with its
spin formula (semi-axes given; vehicle()'s default on profiles) reduces the spin force only as the translational
creepage grows (F_yS = -f23 phi / (1 + eps_M^2)^2, eps_M proportional to it): at the centred running it is Kalker's.
"""

import numpy as np
import pytest

import railhunt
from railhunt.contact.geometry import contact_table
from railhunt.contact.linear import centred_contact
from railhunt.nonlinear.vehicle import vehicle


@pytest.fixture(scope="module")
def coach17_s1002():
    model = railhunt.load_model("coach17")
    params = model.parameters()
    table = contact_table("S1002", "60E1", inclination=1 / 40)
    return model, params, table


def _centred(model, params, table, law, **options):
    veh = vehicle(model, params, contact=table, creep=law, flange="geometry", law_options=options)
    x = np.zeros(veh.n_states)
    n = veh.n
    contact = veh.wheelrail.contact(x[:n], x[n : 2 * n], np.zeros(len(model.inputs)), 30.0)
    return veh, contact, veh.linearise(x, None, 30.0)[1]


def test_she_is_linearised_at_the_spin_loaded_centred_contact(coach17_s1002):
    model, params, table = coach17_s1002
    _, lin, J_lin = _centred(model, params, table, "linear")
    veh, she, J_she = _centred(model, params, table, "she")
    n = veh.n
    u = abs(float(lin["Fy_left"][0])) / (veh.wheelrail.mu * float(lin["N_left"][0]))
    assert 0.03 < u < 0.15  # a spin-loaded contact, not a free one: about 1 kN of 15 kN
    tangent, secant = 1 - 2 * u / 3 + u * u / 9, 1 - u / 3 + u * u / 27
    assert abs(float(she["Fy_left"][0])) == pytest.approx(secant * abs(float(lin["Fy_left"][0])), rel=1e-3)
    y, psi = model.coordinates.index("y1"), model.coordinates.index("psi1")
    # lateral force against the lateral velocity and the yaw angle: along the force, the tangent (the normal forces
    # move with the creep forces' vertical components, 3e-4 here); yaw moment (the longitudinal forces) against the
    # yaw rate and the lateral displacement: across it, the secant
    for i, j, factor, rel in ((y, n + y, tangent, 1e-3), (y, psi, tangent, 1e-3), (psi, n + psi, secant, 1e-5)):
        assert J_she[n + i, j] / J_lin[n + i, j] == pytest.approx(factor, rel=rel)
    assert J_she[n + psi, y] / J_lin[n + psi, y] == pytest.approx(secant, rel=1e-5)
    paragraph = _guide_paragraph()
    assert all(f in paragraph for f in (f"≈ {u:.3f}", f"= {tangent:.3f}", f"= {secant:.3f}")), (u, tangent, secant)
    assert f"{100 * (1 - tangent):.1f} % and the longitudinal {100 * (1 - secant):.1f} %" in paragraph


def _guide_paragraph() -> str:
    from pathlib import Path

    page = (Path(__file__).resolve().parents[1] / "docs" / "guide" / "nonlinear.md").read_text(encoding="utf-8")
    start = page.index("Why the Hopf point on S1002/60E1 depends on the creep law")
    return page[start : page.index("\n\n", start)]


def test_polach_with_its_spin_formula_linearises_to_kalker_at_the_centred_contact(coach17_s1002):
    model, params, table = coach17_s1002
    hz, _ = centred_contact(table, params["Q"])
    _, _, J_lin = _centred(model, params, table, "linear")
    veh, _, J_polach = _centred(model, params, table, "polach")  # vehicle()'s default: the centred ellipse
    assert veh.wheelrail.law_options["semi_axes"] == (hz.a, hz.b)
    assert np.max(np.abs(J_polach - J_lin)) <= 1e-9 * np.max(np.abs(J_lin))
    _, _, J_creepage = _centred(model, params, table, "polach", semi_axes=None)  # the spin inside the saturation
    assert np.max(np.abs(J_creepage - J_lin)) > 1e-3 * np.max(np.abs(J_lin))


def test_the_hopf_point_on_s1002_follows_the_laws_tangent_at_the_centred_contact(coach17_s1002):
    """The linear critical speed of coach17 on S1002/60E1 (flange in the table): Kalker's linear law and Polach's
    with its spin formula (``vehicle(creep="polach")``'s default, the semi-axes of the centred ellipse) share one
    Hopf point; SHE's lower tangent moves it up; Polach's law without the spin formula (the spin as lateral
    creepage, ``semi_axes=None``) saturates the spin force too, less than SHE. The guide prints these."""
    from railhunt.nonlinear.bifurcation import hopf_speed

    model, params, table = coach17_s1002
    speeds = {}
    for name, law, options in (
        ("linear", "linear", {}),
        ("polach, spin formula", "polach", {}),  # vehicle()'s default: the semi-axes of the centred ellipse
        ("polach, spin as creepage", "polach", {"semi_axes": None}),
        ("she", "she", {}),
    ):
        veh = vehicle(model, params, contact=table, creep=law, flange="geometry", law_options=options)
        speeds[name] = hopf_speed(veh, 25.0, 35.0, 0.5)
    assert speeds["polach, spin formula"] == pytest.approx(speeds["linear"], abs=2e-4)
    assert speeds["linear"] < speeds["polach, spin as creepage"] < speeds["she"]
    paragraph = _guide_paragraph()
    for v in speeds.values():
        assert f"{v:.3f} m/s" in paragraph, (speeds, paragraph)


def test_polach_on_a_table_without_a_centred_ellipse_takes_the_spin_as_creepage():
    """A conical table (knife-edge rails: no rail curvature, so no Hertz ellipse) gets no default semi-axes."""
    from railhunt.contact.table import conical

    model = railhunt.load_model("coach17")
    params = model.parameters()
    veh = vehicle(model, params, contact=conical(0.15, 0.46, 0.75), creep="polach", flange="geometry")
    assert "semi_axes" not in veh.wheelrail.law_options
