"""Physical ranges of inputs and results: outside the hard range an error, outside the plausible range a note.

One table, :data:`LIMITS`, holds every range railhunt checks; the command line checks its options and
results against it (:func:`check`), and ``docs/guide/limits.md`` lists it (a test checks that the page
names every row). A value outside the **hard** range cannot describe a railway vehicle on a track, or
would make the computation meaningless or unbounded: it is refused with one line naming the option. A
value inside the hard range but outside the **plausible** range is computed, with a note on stderr
(``railhunt: warning: ...``) and in the ``notes`` of every JSON output.

The ranges are physical, not tuned: a friction coefficient of wheel on rail lies between about 0.05
(leaves, grease) and 0.6 (sanded, dry); a wheelset's lateral play on standard gauge is a few millimetres
to about 10 mm; no railway vehicle has run faster than 160 m/s (574.8 km/h, TGV V150, 2007).
The sources are named in each row's ``why``.

Bounded work: :data:`WORK` holds the largest grids a command allocates (time samples, frequencies,
amplitudes, profile points); :func:`check_count` refuses a larger one before anything is allocated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from railhunt.errors import RailhuntError

__all__ = [
    "Limit",
    "LIMITS",
    "WORK",
    "RELATIVE",
    "check",
    "check_count",
    "check_relative",
    "limit_rows",
]


@dataclass(frozen=True)
class Limit:
    """A physical range of an input or a result.

    Attributes
    ----------
    name : str
        The key in :data:`LIMITS` (an option's name without ``--``, or a result's name).
    what : str
        What the value is, in messages.
    unit : str
        The SI unit of the bounds.
    hard : tuple of float
        ``(low, high)``: outside it the value is refused (an error for an input or a result).
    plausible : tuple of float
        ``(low, high)``, inside ``hard``: outside it a warning is given.
    why : str
        The physical reason, with its source.
    low_open : bool
        The hard low bound is excluded (``value > low`` is needed, e.g. a positive stiffness).
    kind : {"input", "result"}
        Whether the value is given by the user or computed.
    """

    name: str
    what: str
    unit: str
    hard: tuple[float, float]
    plausible: tuple[float, float]
    why: str
    low_open: bool = False
    kind: str = "input"

    def to_dict(self) -> dict:
        """The row as plain values.

        Returns
        -------
        dict
            Every attribute.
        """
        return {
            "name": self.name,
            "what": self.what,
            "unit": self.unit,
            "hard": list(self.hard),
            "plausible": list(self.plausible),
            "why": self.why,
            "low_open": self.low_open,
            "kind": self.kind,
        }


def _rows(*rows: Limit) -> dict[str, Limit]:
    return {r.name: r for r in rows}


INF = math.inf

#: Every checked range, by name.
LIMITS: dict[str, Limit] = _rows(
    Limit("friction", "coefficient of friction", "1", (0.0, 1.5), (0.05, 0.6),
          "wheel on rail: 0.05 (leaves, grease) to 0.6 (dry, sanded); above 1.5 no pair of steels",
          low_open=True),
    Limit("flange-stiffness", "flange contact stiffness", "N/m", (0.0, 1e10), (1e6, 1e9),
          "lateral stiffness of rail and fastening at the flange: 14.6 MN/m in Cooperrider's bogie model, the "
          "default; a rigid flange is some GN/m", low_open=True),
    Limit("flange-clearance", "flange clearance", "m", (0.0, 0.05), (0.002, 0.015),
          "half the play of a wheelset between the rails: 9.1 mm in Cooperrider's bogie model, the default; "
          "zero leaves no tread contact", low_open=True),
    Limit("rtol", "relative tolerance", "1", (1e-14, 0.1), (1e-10, 1e-3),
          "below 1e-14 double precision cannot follow; above 0.1 an integrator keeps no digit"),
    Limit("speed", "speed", "m/s", (0.0, 300.0), (0.0, 160.0),
          "the rail speed record is 157.6 m/s (574.8 km/h, 2007); 300 m/s is near the speed of sound",
          low_open=True),
    Limit("payload", "payload", "kg", (0.0, 2e5), (0.0, 6e4),
          "a coach or wagon carries up to about 60 t; 200 t is more than any vehicle's axles bear"),
    Limit("gamma", "equivalent conicity", "1", (0.0, 1.0), (0.01, 0.6),
          "EN 15302 and UIC 518: worn wheels reach about 0.5; a tangent of 1 is a 45 degree cone"),
    Limit("chis", "spin factor chi_s", "1", (0.0, 1.0), (0.0, 1.0),
          "the paper's spin creep factor: a fraction of the longitudinal creep coefficient, 0 to 1"),
    Limit("gauge", "track gauge", "m", (0.3, 3.0), (0.6, 1.7),
          "narrow gauges from 0.6 m, broad gauges to 1.676 m (Indian)"),
    Limit("flange-back", "flange-back spacing", "m", (0.25, 3.0), (0.55, 1.65),
          "the inside distance of the wheels: 1.360 m on standard gauge, always below the gauge"),
    Limit("half-gauge", "half the distance of the contact points", "m", (0.15, 1.5), (0.3, 0.85),
          "about 0.75 m on the 1.435 m gauge; narrow and broad gauges lie between 0.3 and 0.85 m", low_open=True),
    Limit("wheel-load", "static wheel load", "N", (0.0, 1e6), (5e3, 1.5e5),
          "a coach wheel carries about 50-60 kN and a 25 t freight axle 123 kN; 1 MN crushes any rail head",
          low_open=True),
    Limit("shear-modulus", "shear modulus of wheel and rail", "Pa", (1e9, 1e12), (7e10, 9e10),
          "steel's G is about 80 GPa (values of 79-82 GPa are used in creep-force work); a value typed in GPa as Pa "
          "is far below"),
    Limit("polach-ka", "Polach's reduction factor k_A", "1", (0.0, 2.0), (0.0, 1.0),
          "Polach (2005) fits 0 < k_S <= k_A <= 1 to measurements", low_open=True),
    Limit("polach-ks", "Polach's reduction factor k_S", "1", (0.0, 2.0), (0.0, 1.0),
          "Polach (2005) fits 0 < k_S <= k_A <= 1 to measurements", low_open=True),
    Limit("disturbance-m", "initial lateral displacement", "m", (-0.1, 0.1), (-0.015, 0.015),
          "a wheelset's play between the rails is about 10 mm; beyond 0.1 m it has left the track"),
    Limit("disturbance-rad", "initial angle", "rad", (-0.5, 0.5), (-0.05, 0.05),
          "a yaw or roll of 50 mrad is already far beyond the flange"),
    Limit("amplitude", "lateral amplitude", "m", (0.0, 0.05), (0.0, 0.015),
          "the play of a wheelset in the track is about 10 mm; tables hold +-30 mm at most"),
    Limit("track-amplitude", "track alignment amplitude", "m", (0.0, 0.1), (0.0, 0.02),
          "FRA class 1 allows 76 mm alignment defects; 0.1 m is beyond any track"),
    Limit("floor", "continuation floor", "m", (0.0, 0.02), (1e-6, 0.005),
          "a motion below it counts as no hunting; above the flange clearance no cycle counts", low_open=True),
    Limit("fmax", "highest frequency", "Hz", (0.0, 1000.0), (0.0, 100.0),
          "vehicle dynamics and ride comfort end at 80 Hz (EN 12299); above 1 kHz a rigid-body model says nothing",
          low_open=True),
    Limit("fmin", "lowest frequency", "Hz", (0.0, 1000.0), (1e-3, 100.0),
          "below 1 mHz a frequency response describes no ride", low_open=True),
    Limit("rate", "ramp deceleration", "m/s^2", (0.0, 10.0), (0.01, 2.0),
          "a train brakes at about 1 m/s^2; the ramp must be slow to follow the limit cycle", low_open=True),
    Limit("radius", "nominal rolling radius", "m", (0.1, 1.5), (0.3, 0.6),
          "railway wheels are 0.3 to 0.6 m in radius (new 0.46 m, EN 13715); 1.5 m is no wheel"),
    Limit("curve-radius", "curve radius", "m", (50.0, 1e6), (150.0, 2e4),
          "EN 13803 designs main lines from 150 m; below 50 m no railway vehicle curves (sidings, tram loops)"),
    Limit("cant", "cant", "m", (-0.2, 0.2), (0.0, 0.18),
          "EN 13803 limits the cant to about 180 mm on ballasted track, 200 mm at most on standard gauge"),
    Limit("transition", "transition length", "m", (0.0, 1e4), (0.0, 1000.0),
          "a clothoid of some tens to hundreds of metres (EN 13803); a negative length is no track"),
    Limit("cant-deficiency", "cant deficiency", "m", (-0.3, 0.5), (-0.11, 0.3),
          "EN 14363's test zones reach I = 165 mm (300 mm for tilting trains); cant excess to about 110 mm"),
    Limit("wavelength", "track wavelength", "m", (0.1, 1e4), (1.0, 200.0),
          "EN 13848 measures alignment over 3 to 200 m (D1 to D3); below 0.1 m the wheel filters the track out"),
    Limit("band", "wavelength band limit", "m", (0.1, 1e4), (1.0, 200.0),
          "the ERRI and FRA spectra are given from 1 to about 200 m (default 3 to 80 m)"),
    Limit("tol", "final bracket of the critical speed", "m/s", (0.0, 1.0), (1e-12, 0.1),
          "a bracket above 1 m/s is no critical speed; the default is 1e-6 m/s (adaptive), 0.005 m/s (sweep)",
          low_open=True),
    Limit("profile-span-wheel", "lateral span of a wheel profile", "m", (0.0, 0.2), (0.1, 0.16),
          "a wheel is 135 to 150 mm wide (EN 13715); more than 0.2 m is probably in mm", low_open=True),
    Limit("profile-height-wheel", "height span of a wheel profile", "m", (0.0, 0.1), (0.015, 0.06),
          "a flange is 28 to 36 mm high above the taping line; more than 0.1 m is probably in mm"),
    Limit("profile-span-rail", "lateral span of a rail profile", "m", (0.0, 0.2), (0.02, 0.16),
          "a rail head is 72 mm wide, a foot 150 mm (EN 13674-1); more than 0.2 m is probably in mm", low_open=True),
    Limit("profile-height-rail", "height span of a rail profile", "m", (0.0, 0.25), (0.0, 0.2),
          "a rail is at most 172 mm high (EN 13674-1); more than 0.25 m is probably in mm"),
    Limit("parameter-ratio", "a parameter relative to its preset value", "1", (1e-4, 1e4), (1e-2, 1e2),
          "--set and study values: a factor of ten thousand from the preset is a unit slip, not a design",
          low_open=True),
    Limit("eigenvalue", "eigenvalue magnitude |lambda|", "1/s", (0.0, 1e7), (0.0, 1e5),
          "rigid-body modes of a vehicle lie below some kHz (|lambda| ~ 1e4 1/s)", kind="result"),
    Limit("Y/Q", "derailment quotient Y/Q", "1", (0.0, 10.0), (0.0, 1.2),
          "Nadal's limit is 0.8 (EN 14363); above 10 the wheel has left the rail", kind="result"),
    Limit("sum-Y", "track shift force sum Y", "N", (0.0, 1e6), (0.0, 1.5e5),
          "Prud'homme's limit is 10 kN + P/3, about 66 kN for a 17 t axle (EN 14363)", kind="result"),
    Limit("acceleration", "acceleration", "m/s^2", (0.0, 1e4), (0.0, 30.0),
          "a car body's lateral acceleration stays below 3 m/s^2; 30 m/s^2 (3 g) is a crash, not a ride",
          kind="result"),
    Limit("Wz", "Sperling ride index Wz", "1", (0.0, 10.0), (0.0, 5.0),
          "Sperling's scale runs from 1 (very good) to 5 (dangerous)", kind="result"),
)  # fmt: skip

#: Parameters whose value is checked against its own row of :data:`LIMITS` (name -> row).
RELATIVE = {"gamma": "gamma", "chis": "chis"}

#: The largest grid each kind of work allocates: (at most, what, bytes an element costs). The bytes estimate
#: the memory a run holds per element (measured for coach17: a nonlinear time sample keeps 148 columns, q, q',
#: q'', inputs, strokes, body accelerations and 18 wheel-rail outputs per wheelset, 1.6 kB, and writing the CSV
#: stacks a copy of them; a linear one 0.6 kB; a frequency a batched complex solve of the 34 states, ~19 kB),
#: so that a refusal says what it saves.
WORK: dict[str, tuple[int, str, int]] = {
    "time samples": (500_000, "output samples of a time response (duration / dt + 1)", 3_000),
    "frequencies": (20_000, "points of a frequency grid", 19_000),
    "amplitudes": (2_000, "amplitudes of a conicity or quasi-linear curve", 1_000),
    "speeds": (10_000, "speeds of a continuation, a locus or a curve", 10_000),
    "profile points": (200_000, "points of a measured profile", 16),
    "table points": (20_001, "lateral positions of a contact table", 200),
}


def _fmt(x: float) -> str:
    return f"{x:g}"


def _range_text(lo: float, hi: float, low_open: bool) -> str:
    return f"{'(' if low_open else '['}{_fmt(lo)}, {_fmt(hi)}]"


def check(name: str, value: float, culprit: str | None = None, *, row: str | None = None) -> str | None:
    """Check ``value`` against its row of :data:`LIMITS`.

    Parameters
    ----------
    name : str
        The row's key (or see ``row``).
    value : float
        The value, SI.
    culprit : str, optional
        What to name in the message (default ``--name`` for an input, ``name`` for a result).
    row : str, optional
        The row to check against when it differs from ``name``.

    Returns
    -------
    str or None
        A warning when the value is outside the plausible range, else None.

    Raises
    ------
    RailhuntError
        If the value is not finite or outside the hard range.

    Examples
    --------
    >>> check("friction", 0.3) is None
    True
    >>> check("friction", 0.9).startswith("--friction 0.9 is outside the plausible range [0.05, 0.6]")
    True
    """
    limit = LIMITS[row or name]
    who = culprit or (f"--{name}" if limit.kind == "input" else name)
    value = float(value)
    unit = "" if limit.unit == "1" else f" {limit.unit}"
    if not math.isfinite(value):
        raise RailhuntError(f"{who}: {limit.what} must be finite, got {value:g}")
    lo, hi = limit.hard
    if value > hi or value < lo or (limit.low_open and value == lo):
        verb = "refused" if limit.kind == "input" else "not a physical result"
        raise RailhuntError(
            f"{who} {value:g}{unit} is outside {_range_text(lo, hi, limit.low_open)}{unit}, the hard range of the "
            f"{limit.what} ({verb}: {limit.why})"
        )
    plo, phi = limit.plausible
    if value < plo or value > phi:
        return (
            f"{who} {value:g}{unit} is outside the plausible range {_range_text(plo, phi, False)}{unit} "
            f"of the {limit.what} ({limit.why})"
        )
    return None


def check_relative(name: str, value: float, default: float, culprit: str) -> str | None:
    """Check a parameter against its preset value (:data:`LIMITS` ``parameter-ratio``).

    Parameters
    ----------
    name : str
        The parameter.
    value, default : float
        Its value and its preset value, SI; a zero or non-positive preset value is not compared.
    culprit : str
        What to name (``"--set kox"``).

    Returns
    -------
    str or None
        A warning when the ratio is outside the plausible range.

    Raises
    ------
    RailhuntError
        If the ratio is outside the hard range.
    """
    if name in RELATIVE:
        return check(RELATIVE[name], value, culprit)
    if not (default > 0 and value > 0 and math.isfinite(value)):
        return None
    limit = LIMITS["parameter-ratio"]
    ratio = value / default
    lo, hi = limit.hard
    if ratio <= lo or ratio > hi:
        raise RailhuntError(
            f"{culprit} = {value:g} is {ratio:.3g} times its preset value {default:g}: outside the hard range "
            f"({_fmt(lo)}, {_fmt(hi)}] of a parameter relative to its preset (probably a unit slip)"
        )
    plo, phi = limit.plausible
    if ratio < plo or ratio > phi:
        return (
            f"{culprit} = {value:g} is {ratio:.3g} times its preset value {default:g} "
            f"(plausible: {_fmt(plo)} to {_fmt(phi)} times)"
        )
    return None


def check_count(kind: str, n: float, culprit: str) -> int:
    """Refuse a grid larger than :data:`WORK` allows, before it is allocated.

    Parameters
    ----------
    kind : str
        A key of :data:`WORK`.
    n : float
        The number of elements the options ask for (may be huge or not finite).
    culprit : str
        The options to name (``"--duration/--dt"``).

    Returns
    -------
    int
        ``n`` as an int.

    Raises
    ------
    RailhuntError
        If ``n`` exceeds the limit.
    """
    limit, what, each = WORK[kind]
    if not math.isfinite(n) or n > limit:
        shown = "infinitely many" if not math.isfinite(n) else f"{n:.4g}"
        memory = "" if not math.isfinite(n) else f", about {_bytes(n * each)} of memory"
        raise RailhuntError(
            f"{culprit} asks for {shown} {what}{memory}; at most {limit} (about {_bytes(limit * each)}: "
            "a bounded run, choose fewer)"
        )
    return int(n)


def _bytes(b: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if b >= size:
            return f"{b / size:.3g} {unit}"
    return f"{b:.0f} B"


def limit_rows() -> list[dict]:
    """The rows of :data:`LIMITS` as plain values, in order (for the documentation).

    Returns
    -------
    list of dict
        :meth:`Limit.to_dict` of each row.
    """
    return [r.to_dict() for r in LIMITS.values()]
