"""The report's sections beyond the paper: wheel-rail contact, frequency response and comfort, nonlinear hunting.

Each section is computed once here (numbers as data) and drawn by the plotting functions of
:mod:`railhunt.io.plots_contact`, :mod:`railhunt.io.plots_comfort` and :mod:`railhunt.io.nonlinear`.
Sources: EN 15302 (conicity), Kalker 1990 (creep coefficients), EN 12299 and Sperling (comfort). Unless
``quick`` or ``nonlinear="off"``, the nonlinear hunting is computed: first the bifurcation diagram by path
following (:func:`railhunt.nonlinear.critical.path`, the definition of the nonlinear critical speed), of
coach17 on conical wheels (``"fast"`` and ``"full"``, from the Hopf point) and on S1002/60E1 (``"full"``,
as ``railhunt nonlinear critical-speed`` runs it: both branches, the small cycle from the Hopf point and
the hunting motion simulated at the top speed and followed down by the walk of
:mod:`railhunt.nonlinear.hunting`); then its cross-checks (:mod:`railhunt.reproduction.hunting`: Hopf
point, stepped continuation and ramp, each against the path following's speed, and EN 14363 at 0.9 and
1.1 times it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railhunt.comfort.indices import ComfortIndices, signal_comfort
from railhunt.comfort.ride import ComfortCurve, PointComfort, comfort_at, comfort_vs_speed
from railhunt.contact.conicity import ConicityCurve, equivalent_conicity
from railhunt.contact.geometry import ContactTable, contact_table
from railhunt.contact.linear import contact_parameters
from railhunt.reproduction.bifurcation import bifurcation_section, draw_bifurcation, gather_bifurcation
from railhunt.reproduction.hunting import ContactHunting, gather_hunting
from railhunt.reproduction.hunting_tables import hunting_sections
from railhunt.response.frf import FrequencyResponse, frf
from railhunt.response.spectra import simulated_outputs
from railhunt.studies.quasilinear import QuasiLinearResult, critical_speed_vs_amplitude

__all__ = [
    "Extras",
    "gather_extras",
    "draw_extras",
    "CONTACT",
    "CONICITY_AMPLITUDES",
    "FRF_FACTOR",
    "SIGNAL",
]

#: The wheel/rail pair of the report (issue 12): S1002 on 60E1 at 1:40, gauge 1.435 m, flange-back 1.360 m.
CONTACT = {"wheel": "S1002", "rail": "60E1", "inclination": 1 / 40, "gauge": 1.435, "flange_back": 1.360}
#: m: the amplitudes of the conicity table.
CONICITY_AMPLITUDES = tuple(k * 1e-3 for k in range(1, 7))
#: The FRF is taken at this fraction of the linear critical speed.
FRF_FACTOR = 0.8
#: The simulated comfort signal: floor over bogie 2 at FRF_FACTOR x the critical speed, ERRI low, seed 0.
SIGNAL = {"point": "floor over bogie 2", "track": "erri-low", "duration": 60.0, "warmup": 150.0, "seed": 0}


@dataclass(frozen=True, eq=False)
class Extras:
    """What the three extra sections computed.

    Attributes
    ----------
    table : ContactTable
        S1002 on 60E1.
    conicity : ConicityCurve
        Its equivalent conicity.
    contact : object
        Its contact parameters at 3 mm.
    quasilinear : QuasiLinearResult
        The critical speed against the amplitude of the linearisation.
    frf : FrequencyResponse
        The floor's frequency response.
    comfort : list of ComfortCurve
        Comfort against speed per track.
    critical_speed : float
        The linear critical speed, m/s.
    signal, signal_spectral : ComfortIndices, PointComfort
        Comfort of a simulated signal and of its spectrum.
    hunting : tuple of ContactHunting
        The nonlinear hunting per contact.
    sections : list of dict
        The report's sections.
    """

    table: ContactTable
    conicity: ConicityCurve
    contact: object
    quasilinear: QuasiLinearResult
    frf: FrequencyResponse
    comfort: list[ComfortCurve]
    critical_speed: float
    signal: ComfortIndices
    signal_spectral: PointComfort
    hunting: tuple[ContactHunting, ...] = ()
    sections: list[dict] = field(default_factory=list)
    bifurcation: dict = field(default_factory=dict)  # contact -> NonlinearCriticalSpeed (path following)

    def to_dict(self) -> dict:
        """The numbers, JSON-ready."""
        return {
            "conicity": {"amplitude": self.conicity.amplitude.tolist(), "conicity": self.conicity.conicity.tolist()},
            "contact": self.contact.to_dict(),
            "quasilinear": self.quasilinear.to_dict(),
            "frf_speed": self.frf.speed,
            "comfort": [c.to_dict() for c in self.comfort],
            "signal": self.signal.to_dict(),
            "hunting": [h.to_dict() for h in self.hunting],
            "bifurcation": {k: r.to_dict() for k, r in self.bifurcation.items()},
        }


def _fmt(x: float, spec: str) -> str:
    return format(x, spec) if np.isfinite(x) else "stable"


def _contact_section(ex_conicity, cp, ql) -> dict:
    rows = [(f"{a * 1e3:.0f}", f"{g:.4f}") for a, g in zip(ex_conicity.amplitude, ex_conicity.conicity)]
    c = cp.creep
    creep = [
        ("f11", f"{c.f11 / 1e6:.3f} MN"),
        ("f22", f"{c.f22 / 1e6:.3f} MN"),
        ("f23", f"{c.f23 / 1e3:.2f} kN m"),
        ("a, b (Hertz semi-axes)", f"{c.a * 1e3:.2f} mm, {c.b * 1e3:.2f} mm"),
    ]
    speeds = [
        (f"{a * 1e3:.1f}", f"{g:.4f}", _fmt(v, ".2f"), _fmt(v * 3.6, ".1f"))
        for a, g, v in zip(ql.amplitude, ql.conicity, ql.critical_speed)
    ]
    intro = "S1002 wheels on 60E1 rails at 1:40, gauge 1.435 m, flange-back 1.360 m (railhunt.contact); "
    return [
        {
            "title": "Wheel-rail contact: equivalent conicity (EN 15302, integration)",
            "intro": intro + "tan(gamma_e) against the amplitude of the kinematic oscillation.",
            "header": ["amplitude (mm)", "tan(gamma_e)"],
            "rows": rows,
        },
        {
            "title": "Wheel-rail contact: Kalker creep coefficients at the centred position",
            "intro": f"Per wheel, Hertz ellipse at y = 0 under Q / cos(delta), Q = {cp.wheel_load / 1e3:.2f} kN.",
            "header": ["coefficient", "value"],
            "rows": creep,
        },
        {
            "title": "Wheel-rail contact: coach17 linear critical speed against amplitude",
            "intro": "Quasi-linear: the model's conicity (and what else the model takes from the contact) at each "
            "amplitude (railhunt.studies.quasilinear).",
            "header": ["amplitude (mm)", "tan(gamma_e)", "critical speed (m/s)", "km/h"],
            "rows": speeds,
        },
    ]


def _comfort_sections(response, curves, v_cr) -> list[dict]:
    peaks = [
        (name, f"{p['frequency_hz']:.3f}", f"{p['magnitude']:.4g}")
        for name in response.names
        for p in response.peaks(name)
    ]
    rows = []
    for c in curves:
        for k in np.unique(np.linspace(0, len(c.speed) - 1, 4).round().astype(int)):
            rows.append(
                (c.track, f"{c.speed[k]:.1f}", f"{c.wz[k]:.3f}", f"{c.cc_y[k]:.4f}", f"{c.rms_acceleration[k]:.4f}")
            )
    return [
        {
            "title": "Frequency response: body lateral acceleration at the floor points",
            "intro": f"At {FRF_FACTOR} x the critical speed, {response.speed:.2f} m/s: the largest peaks of |H| "
            "(m/s^2 per m of alignment), each wheelset's input delayed by its position (railhunt.response.frf).",
            "header": ["floor point", "peak frequency (Hz)", "magnitude of H (m/s^2 per m)"],
            "rows": peaks,
        },
        {
            "title": "Ride comfort against speed (ERRI low and high)",
            "intro": f"Worst floor point: Sperling's Wz (lateral) and EN 12299 C_Cy (Wd-weighted rms), by spectral "
            f"integration (railhunt.comfort), below the critical speed {v_cr:.2f} m/s.",
            "header": ["track", "speed (m/s)", "Wz", "C_Cy (m/s^2)", "rms acceleration (m/s^2)"],
            "rows": rows,
        },
    ]


def _signal_section(signal: ComfortIndices, spectral: PointComfort, speed: float) -> dict:
    """EN 12299 and Sperling of a simulated signal, beside the spectral values at the same speed and point."""
    point = spectral.points[SIGNAL["point"]]
    windows = ", ".join(f"{c:.3f}" for c in signal.cc_y)
    rows = [
        ("Sperling Wz (lateral)", f"{signal.wz:.3f}", f"{point.wz:.3f}"),
        ("EN 12299 C_Cy per 5 s window (m/s^2)", windows, f"{point.cc_y[0]:.4f} (stationary)"),
        ("C_Cy 95th percentile (m/s^2)", f"{signal.cc_y_p95:.4f}", f"{point.cc_y_p95:.4f} (Gaussian estimate)"),
        ("N_MV lateral term 6 a_YP95", f"{signal.n_mv_lateral:.3f}", f"{point.n_mv_lateral:.3f}"),
        ("rms acceleration (m/s^2)", f"{signal.rms_acceleration:.4f}", f"{point.rms_acceleration:.4f}"),
    ]
    return {
        "title": "Ride comfort of a 60 s simulated signal",
        "intro": f"The lateral acceleration of the {SIGNAL['point']} at {speed:.2f} m/s ({FRF_FACTOR} x the critical "
        f"speed) on a random {SIGNAL['track']} track (seed {SIGNAL['seed']}), {SIGNAL['duration']:g} s after "
        f"{SIGNAL['warmup']:g} s of run-in (railhunt.response.spectra.simulated_outputs), rated as a measured "
        "signal (railhunt.comfort.signal_comfort), beside the spectral values at the same point and speed.",
        "header": ["index", "60 s signal", "spectrum"],
        "rows": rows,
    }


def _signal(model, params, speed: float) -> tuple[ComfortIndices, PointComfort]:
    t, y, _ = simulated_outputs(
        model,
        params,
        speed,
        SIGNAL["track"],
        [SIGNAL["point"]],
        duration=SIGNAL["duration"],
        warmup=SIGNAL["warmup"],
        seed=SIGNAL["seed"],
        periodic=False,
    )
    return signal_comfort(t, y[:, 0]), comfort_at(model, params, speed, SIGNAL["track"])


def gather_extras(model, params, critical_speed: float, *, quick: bool = False, nonlinear: str | None = None) -> Extras:
    """Compute the contact, frequency-response/comfort and (without ``quick``) nonlinear sections.

    Parameters
    ----------
    model, params
        The coach model and its parameters.
    critical_speed : float
        The model's linear critical speed, m/s.
    quick : bool
        Fewer amplitudes and speeds, and (unless ``nonlinear`` says otherwise) no nonlinear section.
    nonlinear : {"full", "fast", "off"}, optional
        What :func:`railhunt.reproduction.hunting.gather_hunting` computes; default ``"off"`` with
        ``quick``, else ``"full"``.

    Returns
    -------
    Extras
        The numbers and the sections' rows.
    """
    mode = nonlinear or ("off" if quick else "full")
    table = contact_table(**CONTACT, radius=float(params["r0"]))
    conicity = equivalent_conicity(table, CONICITY_AMPLITUDES)
    cp = contact_parameters(table, 0.003, float(params["Q"]))
    amplitudes = np.array([2e-3, 3e-3, 4e-3, 6e-3]) if quick else np.arange(1e-3, 8.0001e-3, 0.5e-3)
    ql = critical_speed_vs_amplitude(model, params, table, amplitudes)
    response = frf(model, params, FRF_FACTOR * critical_speed)
    speeds = np.arange(2.0, 0.95 * critical_speed, 4.0 if quick else 1.0)  # whole m/s: rows print exactly
    curves = [comfort_vs_speed(model, params, speeds, track) for track in ("erri-low", "erri-high")]
    signal, spectral = _signal(model, params, FRF_FACTOR * critical_speed)
    sections = _contact_section(conicity, cp, ql) + _comfort_sections(response, curves, critical_speed)
    sections.append(_signal_section(signal, spectral, FRF_FACTOR * critical_speed))
    diagrams = gather_bifurcation(model, params, table, mode)  # the definition first, then its cross-checks
    if diagrams:
        sections.append(bifurcation_section(diagrams))
    hunting = gather_hunting(model, params, table, mode, path=diagrams)
    sections += hunting_sections(hunting)
    return Extras(
        table, conicity, cp, ql, response, curves, critical_speed, signal, spectral, hunting, sections, diagrams
    )


def draw_extras(extras: Extras, figs) -> dict[str, str]:
    """Draw the sections' figures into ``figs``; stem -> caption.

    Parameters
    ----------
    extras : Extras
        From :func:`gather_extras`.
    figs : Path
        The figures' folder.

    Returns
    -------
    dict
        Figure stem -> caption.
    """
    from railhunt.io.nonlinear import plot_creep_laws
    from railhunt.io.plots_comfort import plot_comfort_speed, plot_frf
    from railhunt.io.plots_contact import plot_conicity, plot_contact, plot_quasilinear

    out = {}
    plot_contact(extras.table, figs / "contact")
    out["contact"] = "S1002/60E1 at 1:40: Delta r, contact angles, contact positions and roll against y"
    plot_conicity(extras.conicity, figs / "conicity")
    out["conicity"] = "equivalent conicity against amplitude (EN 15302 integration)"
    plot_quasilinear(extras.quasilinear, figs / "quasilinear")
    out["quasilinear"] = "coach17: linear critical speed against the amplitude of the contact's linearisation"
    plot_frf(extras.frf, figs / "frf", f"floor lateral acceleration at {extras.frf.speed:.2f} m/s")
    out["frf"] = f"FRF of the floor lateral accelerations at {FRF_FACTOR} x the critical speed"
    plot_comfort_speed(extras.comfort, figs / "comfort", critical_speed=extras.critical_speed)
    out["comfort"] = "Wz and floor acceleration (rms, C_Cy) against speed on ERRI low and high track"
    if extras.hunting:
        from railhunt.reproduction.hunting_tables import draw_hunting

        plot_creep_laws(figs / "creep_laws")
        out["creep_laws"] = "creep laws: Kalker linear, Shen-Hedrick-Elkins, Polach"
        out.update(draw_hunting(extras.hunting, figs))
    if extras.bifurcation:
        out.update(draw_bifurcation(extras.bifurcation, figs))
    return out
