"""The report's cross-checks of the nonlinear critical speed: coach17, conical and S1002/60E1 (issues 13, 23).

The nonlinear critical speed is the path following's (:func:`railhunt.nonlinear.critical.path`, computed
by :mod:`railhunt.reproduction.bifurcation`: the definition of issue 23). Beside it, for each contact: the
Hopf point of the centred running (:func:`railhunt.nonlinear.hopf_speed`, the linear critical speed of the
nonlinear vehicle's linearisation), the stepped continuation of the limit cycle
(:func:`railhunt.nonlinear.continuation`, brute force: stable cycles only), a deceleration ramp
(:func:`railhunt.nonlinear.ramp`) and the EN 14363 instability criteria (:func:`railhunt.nonlinear.assess`)
of runs at 0.9 and 1.1 times the nonlinear critical speed. The continuation and the ramp are cross-checks:
each is reported against the path following's speed (:meth:`NonlinearCriticalSpeed.comparison`), and the
ramp's envelope is read again at the definition's own loss amplitude
(:func:`~railhunt.nonlinear.deceleration.against_definition`).

The settings are stated (:data:`CONTINUATION`, :data:`RAMPS`, :data:`ASSESSMENT`): on conical wheels a
coarse continuation (2.5 m/s steps bisected three times: 0.31 m/s); on S1002/60E1 the defaults of
``railhunt nonlinear critical-speed --method continuation`` (from 40 m/s, where the hunting is simulated
by the path following too, bisected four times: 0.16 m/s, a motion below 0.2 mm no hunting). The ramps are
slow (0.05 m/s^2, the cross-check of issue 23), as a fast one lags the fold (docs/guide/nonlinear.md
measures a 0.5 m/s^2 one). ``mode`` chooses what is computed: ``"full"`` everything, ``"fast"`` all but
the S1002 continuation (and the S1002 path following: the assessment speeds are then the ramp's),
``"off"`` nothing.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from railhunt.errors import RailhuntError
from railhunt.nonlinear.assessment import StabilityAssessment, assess
from railhunt.nonlinear.bifurcation import NonlinearCriticalSpeed, hopf_speed
from railhunt.nonlinear.deceleration import against_definition, ramp
from railhunt.nonlinear.simulate import simulate
from railhunt.nonlinear.stepping import continuation
from railhunt.nonlinear.vehicle import vehicle

__all__ = [
    "ContactHunting",
    "gather_hunting",
    "MODES",
    "CONTACTS",
    "CONTINUATION",
    "RAMPS",
    "RAMP_DISTURBANCE",
    "ASSESSMENT",
    "VEHICLE",
]

#: What ``mode`` computes: every contact's continuation, or only the conical one's, or nothing.
MODES = ("full", "fast", "off")
#: The two contacts of the comparison (label -> description); S1002/60E1 as the report's contact sections.
CONTACTS = {
    "conical": "conical, gamma = 0.14 (Table 1), flange spring 14.6 MN/m beyond 9.1 mm",
    "S1002/60E1": "S1002 on 60E1 at 1:40, gauge 1.435 m, flange-back 1.360 m, flange from the geometry",
}
#: The creep law and friction of both (model creep coefficients, chi = 190).
VEHICLE = {"creep": "she", "friction": 0.3}
#: The stepped continuations, per contact. Conical wheels: down from 32.5 m/s in 2.5 m/s steps, bisected 3
#: times, each speed in 1.5 s windows (at most 5); the hunting cycle is 7 mm at its fold, far above the
#: 1.5 mm ``floor`` below which a motion counts as no hunting. S1002/60E1: the defaults of ``railhunt
#: nonlinear critical-speed --method continuation`` (from 40 m/s, where the path following simulates the
#: hunting; the floor 0.2 mm): from 32.5 m/s a 1.5 mm floor lies above the quasi-periodic hunting
#: (0.35-3.7 mm) and the continuation finds none.
CONTINUATION = {
    "conical": {
        "vmin": 17.5,
        "vmax": 32.5,
        "step": 2.5,
        "refine": 3,
        "window": 1.5,
        "max_windows": 5,
        "tol": 0.03,
        "floor": 1.5e-3,
        "method": "ROS34PW2",
    },
    "S1002/60E1": {"vmin": 10.0, "vmax": 40.0, "step": 2.5, "refine": 4, "floor": 2e-4, "method": "ROS34PW2"},
}
#: Slow deceleration ramps (m/s, m/s^2) started on the hunting: at the start speed from 6 mm of both
#: wheelsets of the leading bogie until the motion settles (``settle`` None: two 4 s windows within 0.5 %,
#: at most 120 s; a fixed 5 s left the conical ramp at 4.5 mm, below its 8 mm cycle and below the fold's
#: 7.05 mm, so the definition's reading found no crossing), then the deceleration to below the path
#: following's critical speed; the ramp's own speed is where the leading wheelset's amplitude falls below
#: half its settled value, and :func:`~railhunt.nonlinear.deceleration.against_definition` reads the same
#: envelope at the definition's loss amplitude.
RAMPS = {
    "conical": {"vstart": 25.0, "vend": 21.0, "rate": 0.05, "settle": None},
    "S1002/60E1": {"vstart": 29.5, "vend": 25.0, "rate": 0.05, "settle": None},
}
#: The initial displacement of the ramps (both wheelsets of the leading bogie), m.
RAMP_DISTURBANCE = 0.006
#: EN 14363 runs: speeds as factors of the nonlinear critical speed, 8 s from 6 mm, perfect track.
ASSESSMENT = {"factors": (0.9, 1.1), "duration": 8.0, "dt": 2e-3, "disturbance": 0.006}


@dataclass(frozen=True)
class ContactHunting:
    """The nonlinear hunting of coach17 on one contact, and its cross-checks (SI: m/s, m, s).

    ``path`` is the path following's result (the definition of the nonlinear critical speed), None where
    it was not computed; ``continuation`` is None when it was not computed (``mode="fast"`` for
    S1002/60E1); ``basis`` names the result the nonlinear critical speed and the assessment speeds rest
    on (``"path"``; without it ``"continuation"`` or ``"ramp"``); ``assessments`` holds (factor,
    assessment) pairs; ``seconds`` the cross-checks' computing time (the path following's is not in it).

    Attributes
    ----------
    contact : str
        The contact (conical, S1002/60E1, ...).
    hopf_speed : float or None
        The Hopf point, m/s.
    path : NonlinearCriticalSpeed or None
        The path following's result.
    continuation : NonlinearCriticalSpeed or None
        The stepped simulations' result.
    ramp : NonlinearCriticalSpeed
        The deceleration ramp's result.
    basis : str
        Which result the report's numbers rest on.
    assessments : tuple of (float, StabilityAssessment)
        EN 14363 criteria at speeds (m/s).
    seconds : float
        Time the cross-checks took, s.
    """

    contact: str
    hopf_speed: float | None
    path: NonlinearCriticalSpeed | None
    continuation: NonlinearCriticalSpeed | None
    ramp: NonlinearCriticalSpeed
    basis: str
    assessments: tuple[tuple[float, StabilityAssessment], ...]
    seconds: float

    @property
    def nonlinear_critical_speed(self) -> float | None:
        """The speed of the ``basis``: the path following's, else the continuation's, else the ramp's, m/s."""
        result = {"path": self.path, "continuation": self.continuation}.get(self.basis, self.ramp)
        return result.nonlinear_critical_speed

    def against_path(self) -> dict:
        """Each cross-check against the path following's critical speed.

        Returns
        -------
        dict
            ``continuation`` and ``ramp``: :meth:`NonlinearCriticalSpeed.comparison` (None without the path
            following, a result or a speed); ``ramp_at_definition``:
            :func:`~railhunt.nonlinear.deceleration.against_definition`.
        """
        if self.path is None:
            return {"continuation": None, "ramp": None, "ramp_at_definition": None}
        cont = None if self.continuation is None else self.continuation.comparison(self.path)
        return {
            "continuation": cont,
            "ramp": self.ramp.comparison(self.path),
            "ramp_at_definition": against_definition(self.ramp, self.path),
        }

    def to_dict(self) -> dict:
        """The numbers, JSON-ready."""
        return {
            "contact": self.contact,
            "hopf_speed": self.hopf_speed,
            "path": None if self.path is None else self.path.to_dict(),
            "continuation": None if self.continuation is None else self.continuation.to_dict(),
            "ramp": self.ramp.to_dict(),
            "basis": self.basis,
            "nonlinear_critical_speed": self.nonlinear_critical_speed,
            "against_path": self.against_path(),
            "assessments": [{"factor": f, **a.to_dict()} for f, a in self.assessments],
            "seconds": self.seconds,
        }


def _vehicle(model, params, contact: str, table):
    if contact == "conical":
        return vehicle(model, params, contact="conical", flange="spring", **VEHICLE)
    return vehicle(model, params, contact=table, flange="geometry", **VEHICLE)


def _one(model, params, contact: str, table, with_continuation: bool, path) -> ContactHunting:
    start = time.perf_counter()
    veh = _vehicle(model, params, contact, table)
    settings = CONTINUATION[contact]
    v_hopf = hopf_speed(veh, 1.0, 1.5 * settings["vmax"])
    cont = continuation(veh, **settings) if with_continuation else None
    r = RAMPS[contact]
    lead_bogie = [model.coordinates[int(i)] for i in veh.wheelrail.iy[:2]]
    rmp = ramp(
        veh,
        r["vstart"],
        r["vend"],
        r["rate"],
        settle=r["settle"],
        disturbance={name: RAMP_DISTURBANCE for name in lead_bogie},
        method=settings["method"],
    )
    if path is not None and path.nonlinear_critical_speed:
        basis = "path"
    else:
        path, basis = None, ("continuation" if cont is not None and cont.nonlinear_critical_speed else "ramp")
    v_nl = {"path": path, "continuation": cont}.get(basis, rmp).nonlinear_critical_speed
    runs = []
    if v_nl:
        lead = model.coordinates[int(veh.wheelrail.iy[0])]
        for factor in ASSESSMENT["factors"]:
            response = simulate(
                veh,
                factor * v_nl,
                duration=ASSESSMENT["duration"],
                dt=ASSESSMENT["dt"],
                disturb={lead: ASSESSMENT["disturbance"]},
                method=settings["method"],
            )
            runs.append((factor, assess(response, model, params)))
    seconds = time.perf_counter() - start
    return ContactHunting(contact, v_hopf, path, cont, rmp, basis, tuple(runs), seconds)


def gather_hunting(model, params, table, mode: str = "full", path: dict | None = None) -> tuple[ContactHunting, ...]:
    """Compute the cross-checks of the nonlinear hunting of ``model`` on conical wheels and on the contact ``table``.

    Parameters
    ----------
    model, params
        The coach model and its parameters.
    table : ContactTable
        The S1002/60E1 contact geometry (the report's :data:`railhunt.reproduction.extensions.CONTACT`).
    mode : {"full", "fast", "off"}
        ``"full"``: both continuations; ``"fast"``: no continuation on S1002/60E1; ``"off"``: nothing.
    path : dict, optional
        Contact -> the path following's result (:func:`railhunt.reproduction.bifurcation.gather_bifurcation`):
        the nonlinear critical speed the cross-checks are reported against and the assessment speeds
        are factors of. A contact without one rests on its continuation, else its ramp.

    Returns
    -------
    tuple of ContactHunting
        One per contact computed (empty with ``"off"``).
    """
    if mode not in MODES:
        raise RailhuntError(f"nonlinear: {mode!r} is not one of {', '.join(MODES)}")
    if mode == "off":
        return ()
    path = path or {}
    return tuple(
        _one(model, params, c, table, with_continuation=(mode == "full" or c == "conical"), path=path.get(c))
        for c in CONTACTS
    )
