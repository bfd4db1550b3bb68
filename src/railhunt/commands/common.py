"""Shared pieces of the command line: option groups, unit-aware argument types, model loading.

Registering the options imports nothing heavy (not even NumPy): ``railhunt --help`` stays fast. The analysis
modules, the model loader and the unit parser are imported inside the functions that run a command.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from railhunt.errors import RailhuntError

if TYPE_CHECKING:
    from railhunt.model.load import Model
    from railhunt.model.parameters import Parameters

__all__ = [
    "quantity",
    "speed",
    "add_model_options",
    "load",
    "model_and_parameters",
    "finite",
    "derivation",
    "add_output_options",
    "print_json",
    "seed",
    "count",
    "plausible",
    "warn",
    "check_options",
    "check_parameters",
    "check_disturbances",
    "deferred_warnings",
    "check_result",
    "reserve_output",
    "OUTPUT_FILES",
]


def quantity(unit: str, name: str):
    """An argparse type: an SI number, or a number with a unit of the dimension of ``unit``.

    Parameters
    ----------
    unit : str
        The SI unit the value is converted to (``"m/s"``, ``"m"``, ``"Hz"`` ...).
    name : str
        The option's name in error messages.

    Returns
    -------
    callable
        ``parse(text) -> float``, the value in ``unit``; raises ``argparse.ArgumentTypeError`` on bad text.
    """

    def parse(text: str) -> float:
        """Read an option's value as a quantity in the SI unit the type was made for.

        Parameters
        ----------
        text : str
            A number (SI) or a number with a unit, e.g. ``180km/h``.

        Returns
        -------
        float
            The value in SI.
        """
        from railhunt.model.units import parse_quantity

        try:
            return parse_quantity(text, unit, name)
        except RailhuntError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


speed = quantity("m/s", "speed")  # m/s, or with a unit such as '180 km/h'


def _whole(name: str, minimum: int):
    def parse(text: str) -> int:
        """Read an option's value as a whole number (decimal digits), at least the type's minimum.

        Parameters
        ----------
        text : str
            The option's text.

        Returns
        -------
        int
            The number.
        """
        try:
            value = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a whole number, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{name} must be at least {minimum}, got {value}")
        return value

    return parse


#: argparse types: a random seed (0 or more) and a count (1 or more).
seed = _whole("seed", 0)


def count(name: str):
    """An argparse type: a whole number of at least 1, named ``name`` in the error.

    Parameters
    ----------
    name : str
        The option's name in error messages.

    Returns
    -------
    callable
        ``parse(text) -> int``; raises ``argparse.ArgumentTypeError`` on bad text.
    """
    return _whole(name, 1)


def add_model_options(p: argparse.ArgumentParser) -> None:
    """Add ``--model``, ``--preset``, ``--params``, ``--set``, ``--payload`` and ``--allow-edited`` to ``p``.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    """
    p.add_argument("--model", default="coach17", help="model name or path of a generated module (default coach17)")
    p.add_argument("--preset", default=None, help="parameter preset of the model (default: its first, or its defaults)")
    p.add_argument("--params", metavar="FILE.toml", help="parameter file ([parameters] table, SI or with units)")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a parameter, SI or with a unit: --set kox=2.56MN/m --set rho_cy=25kN*s/m",
    )
    p.add_argument(
        "--payload",
        type=quantity("kg", "payload"),
        default=0.0,
        help="load the car body with this mass (kg); Q, chi and c_g follow",
    )
    add_allow_edited(p)


def add_allow_edited(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--allow-edited",
        action="store_true",
        help="run a generated module whose body was edited after generation (every output says so)",
    )


def add_output_options(p: argparse.ArgumentParser, default: str, force_help: str = "") -> None:
    """``--out DIR`` and ``--force`` (replace same-named files railhunt did not write; never delete).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    default : str
        The default output folder.
    force_help : str, optional
        Help text of ``--force`` replacing the generic one.
    """
    p.add_argument("--out", default=default, help=f"output folder ({default})")
    p.add_argument(
        "--force",
        action="store_true",
        help=force_help or "overwrite same-named files in --out that railhunt did not write (nothing is ever deleted)",
    )


def load(ref: str, allow_edited: bool = False) -> Model:
    """Load a model for the command line, warning on stderr when it is stale or edited.

    Parameters
    ----------
    ref : str
        Model name or path of a generated module.
    allow_edited : bool, optional
        Accept a module edited after generation (the note is then added to every output).

    Returns
    -------
    Model
        The loaded model.
    """
    from railhunt.io.output import add_note
    from railhunt.model.load import load_model

    model = load_model(ref, allow_edited=allow_edited)
    reason = model.stale_reason()
    if reason:
        print(f"railhunt: warning: {reason}", file=sys.stderr)
    if model.edited:
        add_note(model.edited)
        print(f"railhunt: warning: {model.edited}", file=sys.stderr)
    return model


def print_json(data, *, indent: int | None = None, default=None) -> None:
    """Print one JSON object; the notes every output carries (e.g. an edited model) are added.

    Parameters
    ----------
    data : dict or list
        The object; a list is wrapped as ``{"notes": ..., "results": data}`` when there are notes.
    indent : int, optional
        As for :func:`json.dumps`.
    default : callable, optional
        As for :func:`json.dumps`: converts what JSON cannot hold.
    """
    import json

    from railhunt.io.output import current_notes, json_ready

    notes = current_notes()
    if notes and isinstance(data, dict):
        data = {**data, "notes": [*data.get("notes", []), *notes]}
    elif notes and isinstance(data, list):
        data = {"notes": notes, "results": data}
    print(json.dumps(json_ready(data), indent=indent, default=default))


def files_in(folder, staging) -> list[Path]:
    """The files of a staging folder of :func:`railhunt.io.output.output_folder`, named as they will be in ``folder``.

    Parameters
    ----------
    folder : str or pathlib.Path
        The output folder (``--out``).
    staging : pathlib.Path
        The staging folder the ``with output_folder(folder)`` block writes into.

    Returns
    -------
    list of pathlib.Path
        ``folder / name`` of every file, sorted by name.
    """
    return [Path(folder) / p.name for p in sorted(staging.iterdir())]


def print_written(paths) -> None:
    """Print ``wrote A, B, ...``, the files a command wrote (nothing when there are none).

    Parameters
    ----------
    paths : list of str or pathlib.Path
        The files.
    """
    if paths:
        print("wrote " + ", ".join(str(p) for p in paths))


def model_and_parameters(args) -> tuple[Model, Parameters]:
    """The model and parameter set the options of :func:`add_model_options` ask for.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``model``, ``preset``, ``params``, ``overrides``, optionally ``payload`` in kg).

    Returns
    -------
    model : Model
        The loaded model.
    params : Parameters
        Its parameters (SI): preset, then file, then ``--set`` overrides, then the payload.
    """
    from railhunt.model.parameters import parse_assignment

    model = load(args.model, getattr(args, "allow_edited", False))
    overrides = dict(parse_assignment(a) for a in args.overrides)
    params = model.parameters(preset=args.preset, file=args.params, overrides=overrides)
    check_parameters(model, params, args.preset)
    if getattr(args, "payload", 0.0):
        from railhunt.studies.payload import loaded

        params = loaded(params, args.payload)
    return model, params


_DEFERRED: list[list[str]] = []  # warnings held back while a group of checks runs (see deferred_warnings)


def warn(text: str) -> None:
    """A warning: one line ``railhunt: warning: ...`` on stderr and a note in every output of this run.

    Inside :func:`deferred_warnings` the warning waits for the group of checks to pass: a refusal is then the
    only line on stderr.

    Parameters
    ----------
    text : str
        The warning.
    """
    from railhunt.io.output import add_note, current_notes

    if _DEFERRED:
        if text not in _DEFERRED[-1]:
            _DEFERRED[-1].append(text)
        return
    if text not in current_notes():
        print(f"railhunt: warning: {text}", file=sys.stderr)
        add_note(text)


class deferred_warnings:  # noqa: N801 (used as a context manager)
    """Hold back the warnings of a group of checks until all pass; a refusal among them drops them."""

    def __enter__(self):
        _DEFERRED.append([])
        return self

    def __exit__(self, kind, exc, tb):
        held = _DEFERRED.pop()
        if kind is None:
            for text in held:
                warn(text)
        return False


def plausible(name: str, value: float, culprit: str | None = None, *, row: str | None = None) -> float:
    """Check a value against its row of :data:`railhunt.model.limits.LIMITS`: refuse it or warn about it.

    Parameters
    ----------
    name : str
        The row (an option's name without ``--``, or a result's name).
    value : float
        The value, SI.
    culprit : str, optional
        What the message names (default ``--name``).
    row : str, optional
        The row when it is not ``name``.

    Returns
    -------
    float
        ``value``.

    Raises
    ------
    RailhuntError
        Outside the hard range (one line naming ``culprit``).
    """
    from railhunt.model.limits import check

    note = check(name, value, culprit, row=row)
    if note:
        warn(note)
    return value


#: Options checked against :data:`railhunt.model.limits.LIMITS` before a command runs: dest -> row.
_OPTION_ROWS = {
    "friction": "friction",
    "flange_stiffness": "flange-stiffness",
    "flange_clearance": "flange-clearance",
    "rtol": "rtol",
    "speed": "speed",
    "vmin": "speed",
    "vmax": "speed",
    "payload": "payload",
    "gauge": "gauge",
    "flange_back": "flange-back",
    "half_gauge": "half-gauge",
    "wheel_load": "wheel-load",
    "shear_modulus": "shear-modulus",
    "polach_ka": "polach-ka",
    "polach_ks": "polach-ks",
    "floor": "floor",
    "fmax": "fmax",
    "fmin": "fmin",
    "rate": "rate",
    "radius": "radius",
    "wavelength": "wavelength",
    "tol": "tol",
}


def _option_name(dest: str) -> str:
    return "--" + dest.replace("_", "-")


def check_options(args) -> None:
    """Check the parsed options against the physical ranges and the bounded work, before anything runs.

    Each value outside its hard range is refused with one line naming the option; one outside the plausible
    range gives a warning (stderr and every output's notes). Grids larger than
    :data:`railhunt.model.limits.WORK` (``--duration/--dt``, ``--n``, ``--y-max/--step``, ...) are refused
    before they are allocated.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of any subcommand.
    """
    with deferred_warnings():
        _check_options(args)
        precheck = getattr(args, "precheck", None)  # a command's own checks of its options, e.g. a range
        if precheck is not None:
            precheck(args)


def _check_options(args) -> None:
    from railhunt.model.limits import LIMITS, check_count

    values = vars(args)
    for dest, row in _OPTION_ROWS.items():
        value = values.get(dest)
        if value is None or isinstance(value, bool) or row not in LIMITS:
            continue
        if (dest == "payload" and value == 0.0) or (row == "speed" and value <= 0):
            continue  # no payload; a speed <= 0 is refused by the analysis, which says why (C1/v)
        plausible(row, value, _option_name(dest))
    if values.get("amplitude") is not None:
        row = "track-amplitude" if "track" in values else "amplitude"
        plausible(row, values["amplitude"], "--amplitude")
    for k, limit in enumerate(values.get("band") or ()):
        plausible("band", limit, f"--band {'LMIN' if k == 0 else 'LMAX'}")
    gauge, back = values.get("gauge"), values.get("flange_back")
    if gauge is not None and back is not None:
        if not back < gauge:
            raise RailhuntError(
                f"--flange-back {back:g} m is not below --gauge {gauge:g} m: the flange backs lie inside the rails "
                "(1.360 m on the 1.435 m gauge)"
            )
    vmin, vmax, step = values.get("vmin"), values.get("vmax"), values.get("step")
    if vmin is not None and vmax is not None and not vmax > vmin:
        raise RailhuntError(f"vmax ({vmax} m/s) must be above vmin ({vmin} m/s)")
    if step is not None and vmin is not None and vmax is not None:
        if not (math.isfinite(step) and step > 0):
            raise RailhuntError(f"--step must be a positive speed, got {step:g} m/s")
        if step > (vmax - vmin) / 2:
            raise RailhuntError(
                f"--step {step:g} m/s leaves fewer than three speeds in --vmin {vmin:g} .. --vmax {vmax:g} m/s; "
                "choose a smaller --step"
            )
        check_count("speeds", (vmax - vmin) / step + 1, "--vmin/--vmax/--step")
    rate = values.get("rate")
    if rate is not None and vmin is not None and vmax is not None and values.get("method") == "ramp" and rate > 0:
        # the ramp integrates (vmax - vmin) / rate seconds, sampled every 2 ms (railhunt.nonlinear.deceleration)
        check_count("time samples", (vmax - vmin) / rate / 2e-3, "--vmin/--vmax/--rate")
    duration, dt = values.get("duration"), values.get("dt")
    if duration is not None and dt is not None:
        for name, v in (("--duration", duration), ("--dt", dt)):
            if not (math.isfinite(v) and v > 0):
                raise RailhuntError(f"{name} must be a positive number of seconds, got {v:g}")
        if dt > duration:
            raise RailhuntError(f"--dt: the step dt = {dt:g} s is larger than the duration {duration:g} s")
        check_count("time samples", duration / dt + 1, "--duration/--dt")
    if values.get("max_step") is not None and not values["max_step"] > 0:
        raise RailhuntError(f"--max-step must be a positive number of seconds, got {values['max_step']:g}")
    command = values.get("command")
    if command == "frf" and values.get("n") is not None:
        check_count("frequencies", values["n"], "--n")
    if command == "locus" and values.get("n") is not None:
        check_count("speeds", values["n"], "--n")
    y_max, table_step = values.get("y_max"), values.get("table_step")
    if y_max is not None and table_step is not None:
        if not (math.isfinite(y_max) and 0 < y_max <= 0.03):
            raise RailhuntError(f"--y-max must lie in (0, 30 mm], got {y_max * 1e3:g} mm")
        if not (math.isfinite(table_step) and 0 < table_step <= 1e-3):
            raise RailhuntError(f"--step must lie in (0, 1 mm], got {table_step * 1e3:g} mm")
        check_count("table points", 2 * y_max / table_step + 1, "--y-max/--step")
    if values.get("check") is not None:
        check_count("time samples", values["check"] / 1e-3, "--check")
    for text in values.get("disturb") or ():
        _check_disturbance(text)


def _check_disturbance(text: str) -> None:
    """A ``DOF=VALUE`` of ``--disturb``: a length within the lateral range, an angle within the angular one."""
    from railhunt.model.parameters import parse_assignment
    from railhunt.model.units import parse_unit

    name, value = parse_assignment(text)
    import re

    match = re.match(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[+-]?inf|nan)\s*(.*?)\s*$", value, re.I)
    if not match:
        return  # coordinate_values names the unreadable value
    number, unit = float(match.group(1)), match.group(2)
    if not unit:
        return  # the coordinate's own unit: checked when the model's coordinates are known
    scale, dim = parse_unit(unit)
    row = {(0, 1, 0): "disturbance-m", (0, 0, 0): "disturbance-rad"}.get(dim)
    if row:
        plausible(row, number * scale, f"--disturb {name}")


def check_disturbances(values: dict, model, option: str = "--disturb") -> None:
    """Check initial displacements (SI, by coordinate) against the lateral and angular ranges.

    Parameters
    ----------
    values : dict
        Coordinate -> value, SI (as :func:`railhunt.commands.response.coordinate_values` returns).
    model : Model
        The model, for the coordinates' units.
    option : str, optional
        The option in messages.
    """
    for name, value in values.items():
        unit = model.coordinate_units[model.coordinates.index(name)]
        row = {"m": "disturbance-m", "rad": "disturbance-rad"}.get(unit)
        if row:
            plausible(row, value, f"{option} {name}")


def check_parameters(model, params, preset=None) -> None:
    """Check the parameters the user changed against the preset (a factor of 1e6 is refused, 100 warned).

    Parameters
    ----------
    model : Model
        The model.
    params : Parameters
        The parameter set (``--set``, ``--params``).
    preset : str, optional
        The preset the changes are relative to.
    """
    from railhunt.model.limits import check_relative

    changed = [k for k, s in params.sources.items() if not s.startswith("preset") and s not in ("derived", "default")]
    if not changed:
        return
    base = model.parameters(preset=preset)
    with deferred_warnings():
        for name in changed:
            source = params.sources[name]
            culprit = f"--set {name}" if source == "--set" else f"parameter {name!r} ({source})"
            note = check_relative(name, float(params[name]), float(base[name]), culprit)
            if note:
                warn(note)


_FIGURE = (".png", ".svg")

#: The files each writing command puts into ``--out`` (figures with their two suffixes), checked for a clash
#: with a user's file before the computation (tests/output_preflight_test.py runs each and compares).
OUTPUT_FILES = {
    "simulate": ("response.csv", "response.npz", "summary.json", "response*"),
    "nonlinear simulate": ("response.csv", "response.npz", "summary.json", "response*"),
    "nonlinear critical-speed": ("critical.json", "branches.csv"),
    "locus": ("locus.json", "locus*"),
    "frf": ("frf.csv", "frf.json", "frf*"),
    "comfort": ("comfort.json", "comfort_speed*"),
    "contact": ("contact.csv", "contact.json", "profiles*", "contact*"),
    "conicity": ("conicity.csv", "conicity.json", "conicity*"),
    "quasi-linear": ("quasilinear.csv", "quasilinear.json", "quasilinear*"),
    "study": ("study.csv", "study.json", "study*"),
    "map": ("map.json", "map.csv", "map*"),
    "report": ("report.md", "report.html"),
    "curving": ("curving.json", "curving.csv", "curving*", "curving_track.csv", "curving_track.json", "curving_track*"),
}


def _expected_files(command: str, args) -> list[str]:
    names = []
    figures = not getattr(args, "no_figures", False)
    for name in OUTPUT_FILES.get(command, ()):
        if name.endswith("*"):
            names += [name[:-1] + s for s in _FIGURE] if figures else []
        else:
            names.append(name)
    if command == "study" and getattr(args, "paper", False):
        return []  # one folder per figure of the paper, checked as it is written
    return names


def reserve_output(args) -> None:
    """Check ``--out`` before the computation and take its lock (see :func:`railhunt.io.output.reserve`).

    A user's file among the files the command writes, a folder that is a file or cannot be written, or
    another run writing into it: refused at once with one line.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments; commands without ``--out`` (or without a value) are left alone.
    """
    out = getattr(args, "out", None)
    command = getattr(args, "command", None)
    if not out or command in (None, "derive"):
        return
    if command == "nonlinear":
        command = f"nonlinear {getattr(args, 'nonlinear_command', '')}"
    from railhunt.io.output import reserve

    reserve(out, _expected_files(command, args))


def check_result(name: str, value: float, culprit: str | None = None) -> float:
    """Check a result against its row of :data:`railhunt.model.limits.LIMITS` (an error or a warning).

    Parameters
    ----------
    name : str
        The row (``"Y/Q"``, ``"Wz"``, ``"eigenvalue"`` ...).
    value : float
        The result, SI.
    culprit : str, optional
        What the message names (default: the row).

    Returns
    -------
    float
        ``value``.
    """
    return plausible(name, value, culprit or name)


def finite(x):
    """``x``, or None when it is None or not finite (JSON has no NaN).

    Parameters
    ----------
    x : float or None
        A value.

    Returns
    -------
    float or None
        ``x`` when finite, else None.
    """
    return None if x is None or not math.isfinite(x) else x


def derivation():
    """The derivation package (needs SymPy and jinja2), with a clear error when they are missing."""
    try:
        import derivation.generate as generate
    except ImportError as exc:
        raise RailhuntError(
            f"this command derives equations and needs SymPy and jinja2 ({exc}): pip install 'railhunt[derive]'"
        ) from None
    return generate
