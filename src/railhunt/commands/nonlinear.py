"""The nonlinear commands: ``railhunt nonlinear simulate`` and ``railhunt nonlinear critical-speed``."""

from __future__ import annotations

import sys

from railhunt.commands.command import Command
from railhunt.commands.common import (
    check_disturbances,
    check_result,
    model_and_parameters,
    print_json,
    print_written,
    quantity,
    speed,
)
from railhunt.commands.response import add_track_options, coordinate_values, track_from_options
from railhunt.errors import RailhuntError

__all__ = ["COMMANDS", "add_vehicle_options", "nonlinear_vehicle"]


def nonlinear_vehicle(args, model, params):
    """The nonlinear vehicle the contact and creep options of :func:`add_vehicle_options` describe.

    A contact table goes to :func:`railhunt.nonlinear.vehicle.vehicle` as ``contact_table``, read here by
    :func:`~railhunt.commands.contact_options.contact_from_args` with the model's half gauge and wheel load
    (which complete its ``e_*`` and ``n_*`` columns); ``vehicle`` takes the table's centred creep
    coefficients where it has the ellipse and a shear modulus. Two things stay here: with
    ``--coefficient-variation point`` (the default) such a table's coefficients are the Hertz-Kalker values
    of every row (``coefficients="contact"``), and stderr says where each completed column came from.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of a command that declared :func:`add_vehicle_options`.
    model, params :
        The model and its parameter set.

    Returns
    -------
    Vehicle
        :func:`railhunt.nonlinear.vehicle.vehicle` of those options.
    """
    from railhunt.commands.contact_options import contact_from_args
    from railhunt.nonlinear.vehicle import vehicle, wheelset_parameters

    coefficients, law_options = None, {}
    cp = wheelset_parameters(model, params)  # the leading wheelset's, by metadata
    chosen = contact_from_args(
        args, model, params, radius=float(cp["rolling_radius"][0]), half_gauge=float(cp["half_gauge"][0])
    )
    variation = getattr(args, "coefficient_variation", "point")
    contact = {}
    if chosen.kind == "table":
        if args.coefficients == "contact" or args.creep == "polach":
            raise RailhuntError(
                "--contact-table: --coefficients contact and --creep polach need --wheel/--rail (a table's own "
                "coefficients come with its ellipse columns and --shear-modulus)"
            )
        if chosen.table.coefficients is not None and variation == "point":
            coefficients = "contact"  # the table's ellipse with G, per row (vehicle() would take the centred ones)
        contact = {"contact_table": chosen.table}
    elif chosen.kind == "profiles":
        contact = {"contact": chosen.table}
        if args.coefficients == "contact":
            coefficients = "contact"  # the Hertz-Kalker values of the profiles (per point, or centred if constant)
        # with Polach's law vehicle() takes the semi-axes of the spin formula from the centred ellipse
    elif args.coefficients == "contact":
        raise RailhuntError("--coefficients contact needs a wheel/rail pair (--wheel S1002 --rail 60E1)")
    if args.creep == "polach":
        law_options.update({"k_a": args.polach_ka, "k_s": args.polach_ks})
    if args.flange is None:  # conical wheels have no flange in their geometry; a table or profiles have
        args.flange = "geometry" if contact else "spring"
    veh = vehicle(
        model,
        params,
        **contact,
        creep=args.creep,
        friction=args.friction,
        flange=args.flange,
        flange_stiffness=args.flange_stiffness,
        flange_clearance=args.flange_clearance,
        law_options=law_options,
        coefficients=coefficients,
        coefficient_variation=variation,
    )
    if chosen.kind == "table":
        _provenance_notes(chosen.table, variation)
    return veh


def _provenance_notes(table, variation: str) -> None:
    """One note on stderr per origin of the table's completed columns and of its creep coefficients."""
    origin = {}
    for column, where in table.provenance.items():
        if where != "file":
            if column in ("f11", "f22", "f23") and variation == "constant":
                where = (
                    "model: constant (--coefficient-variation constant)"
                    if table.coefficients is None
                    else "computed: G a b c11, G a b c22, G (a b)^1.5 c23 at y = 0, constant "
                    "(--coefficient-variation constant)"
                )
            origin.setdefault(where, []).append(column)
    for where, columns in origin.items():
        print(f"railhunt: note: {table.name}: {', '.join(columns)} {where}", file=sys.stderr)


def _contact_name(args) -> str:
    return args.contact_table if getattr(args, "contact_table", None) else args.contact


def _cmd_simulate(args) -> int:
    """nonlinear time response"""
    import numpy as np

    from railhunt.io.writers import write_response
    from railhunt.nonlinear.simulate import simulate
    from railhunt.response.track import FlatTrack

    model, params = model_and_parameters(args)
    veh = nonlinear_vehicle(args, model, params)
    span = float(np.ptp(veh.positions)) if veh.positions.size else 0.0
    track = FlatTrack() if args.track == "none" else track_from_options(args, span)
    disturb = coordinate_values(args.disturb, model, "--disturb")
    check_disturbances(disturb, model)
    response = simulate(
        veh, args.speed, track, args.duration, args.dt, disturb=disturb, method=args.method, rtol=args.rtol
    )
    if args.assess:
        from railhunt.nonlinear.assessment import assess

        response.settings["en14363"] = assess(response, model, params).to_dict()
    for note in response.notes:
        print(f"railhunt: note: {note}", file=sys.stderr)
    summary = response.summary()
    check_result("Y/Q", summary["max_Y_Q"], "max Y/Q")
    check_result("sum-Y", summary["max_abs_sum_Y_N"], "max |sum Y|")
    response.settings.update({"model": model.name, "parameters": dict(params), "disturbance": disturb})
    title = f"{model.name} nonlinear at {args.speed:g} m/s ({args.speed * 3.6:.0f} km/h), {args.contact}, {args.creep}"
    written = write_response(response, args.out, figures=not args.no_figures, title=title)
    summary = response.summary()
    if args.json:
        print_json({**summary, "files": [str(p) for p in written]}, indent=2)
        return 0
    w = response.wheelrail
    print(f"{title}, {args.duration:g} s")
    print(f"  max |y1 - eta1| = {np.abs(w['u'][:, 0]).max() * 1e3:.3f} mm")
    print(f"  max |sum Y| = {np.abs(w['sum_Y']).max() / 1e3:.2f} kN, max Y/Q = {summary['max_Y_Q']:.3f}")
    if args.assess:
        a = response.settings["en14363"]
        rms, lim = max(a["track_shift_force_rms"]) / 1e3, a["track_shift_force_limit"] / 1e3
        verdict = "stable" if a["stable"] else "UNSTABLE"
        print(
            f"  EN 14363: f0 = {a['hunting_frequency']:.2f} Hz, (sum Y)rms = {rms:.2f} kN (limit {lim:.2f}): {verdict}"
        )
    print_written(written)
    return 0


def _check_path_input(args) -> None:
    """One-line refusals of the critical-speed options: the step, the range, the floor."""
    if not args.vmin < args.vmax:
        raise RailhuntError(f"--vmin {args.vmin:g} m/s must be below --vmax {args.vmax:g} m/s")
    if not args.step > 0 or args.step > args.vmax - args.vmin:
        raise RailhuntError(
            f"--step {args.step:g} m/s: must be positive and at most the range {args.vmax - args.vmin:g} m/s"
        )
    if args.floor > args.flange_clearance:
        raise RailhuntError(
            f"--floor {args.floor * 1e3:g} mm is above the flange clearance {args.flange_clearance * 1e3:g} mm"
        )


def _path(args, veh, disturb):
    """The path following with progress on stderr; a range without the Hopf point needs --start simulation."""
    import time

    from railhunt.nonlinear.critical import path
    from railhunt.nonlinear.pathfollow import hopf_point
    from railhunt.nonlinear.periodic import VehicleSystem

    if args.start == "hopf" or args.start == "both":
        if hopf_point(VehicleSystem(veh), args.vmin, args.vmax, step=min(0.25, args.step)) is None:
            raise RailhuntError(
                f"--vmin/--vmax: the range {args.vmin:g}-{args.vmax:g} m/s does not contain the Hopf point; "
                "widen it or start from a simulated cycle (--start simulation)"
            )
    t0, count = time.perf_counter(), [0]

    def progress(o):
        count[0] += 1
        state = "stable" if o.stable else "unstable"
        print(
            f"railhunt: path: {o.branch} branch, {o.speed:.3f} m/s, {o.amplitude * 1e3:.3f} mm, {state} "
            f"({count[0]} orbits, {time.perf_counter() - t0:.1f} s)",
            file=sys.stderr,
            flush=True,
        )

    return path(
        veh,
        args.vmin,
        args.vmax,
        args.step,
        simulate_start=args.start != "hopf",
        disturbance=disturb,
        progress=progress,
        simulation={"method": args.integrator},
        # where the hunting is no periodic orbit, stepped simulations measure it (the definition's lower speed)
        hunting={"floor": args.floor, "method": args.integrator, "progress": _walk_progress},
    )


def _ramp_progress(done, total, v):
    print(f"railhunt: ramp: {done}/{total}, {v:.2f} m/s", file=sys.stderr, flush=True)


def _walk_progress(v, hunting, amplitude):
    if hunting is None:  # the walk begins
        print(f"railhunt: hunting walk: from {v:.3f} m/s down", file=sys.stderr, flush=True)
        return
    state = "hunting" if hunting else "lost"
    print(f"railhunt: hunting walk: {v:.3f} m/s, {state}, {amplitude * 1e3:.3f} mm", file=sys.stderr, flush=True)


def _step_progress(done, total):
    print(f"railhunt: continuation: speed {done} of {total}", file=sys.stderr, flush=True)


def _cmd_critical(args) -> int:
    """nonlinear critical speed: path following of the periodic orbits (default), a ramp or stepped simulations"""
    from railhunt.io.nonlinear import write_critical
    from railhunt.nonlinear.critical import continuation, ramp
    from railhunt.nonlinear.deceleration import against_definition, against_fold_amplitude

    model, params = model_and_parameters(args)
    veh = nonlinear_vehicle(args, model, params)
    disturb = coordinate_values(args.disturb, model, "--disturb") or None
    check_disturbances(disturb or {}, model)
    if args.method == "path":
        result = _path(args, veh, disturb)
    elif args.method == "ramp":
        result = ramp(
            veh,
            args.vmax,
            args.vmin,
            rate=args.rate,
            disturbance=disturb,
            method=args.integrator,
            progress=_ramp_progress,
        )
    else:
        result = continuation(
            veh,
            args.vmin,
            args.vmax,
            args.step,
            disturbance=disturb,
            method=args.integrator,
            floor=args.floor,
            progress=_step_progress,
        )
    comparison = result.settings.get("against") if args.method == "path" else None
    if args.method != "path" and getattr(args, "against_path", False):
        reference = _path(args, veh, disturb)  # the definition: the cross-check reports against it
        comparison = result.comparison(reference) or {
            "method": result.method,
            "speed": result.nonlinear_critical_speed,
            "reference_method": "path",
            "reference_speed": reference.nonlinear_critical_speed,
            "text": f"{result.method}: no comparison (a critical speed is missing)",
        }
        if result.method == "ramp":  # the same envelope read at the fold's amplitude (the smallest lag), and at
            # the amplitude at which the definition loses the hunting (the fold's, or the walk's floor where the
            # critical speed is the lowest speed of a quasi-periodic hunting)
            comparison["at_fold_amplitude"] = against_fold_amplitude(result, reference)
            comparison["at_definition"] = against_definition(result, reference)
        comparison["reference_folds"] = list(reference.folds)
        comparison["reference_hopf_criticality"] = reference.hopf_criticality
        result.settings["against"] = comparison  # critical.json keeps it too
    written = []
    if args.out:
        written = write_critical(
            result, args.out, figures=not args.no_figures, title=f"{model.name}, {_contact_name(args)}"
        )
    d = result.to_dict()
    if args.json:
        keys = ("speed", "amplitude", "period", "stable", "largest_multiplier", "branch")
        d["branches"] = [{k: b[k] for k in keys} for b in d["branches"]]
        if comparison is not None:
            d["against"] = comparison
        print_json({**d, "files": [str(p) for p in written]}, indent=2)
        return 0
    lin, nl = result.linear_critical_speed, result.nonlinear_critical_speed
    print(f"{model.name}, {_contact_name(args)}, {args.creep} creep, mu = {args.friction:g}, flange {args.flange}")
    crit = f", {result.hopf_criticality}" if result.hopf_criticality else ""
    print(f"  linear critical speed (Hopf): {lin:.3f} m/s{crit}" if lin else "  linear critical speed: none")
    if result.method == "path":
        folds = ", ".join(f"{v:.3f}" for v in result.folds)
        print(f"  folds of the cycle branches: {folds} m/s" if folds else "  folds of the cycle branches: none")
        if result.neimark_sacker:
            print(f"  Neimark-Sacker points: {', '.join(f'{v:.3f}' for v in result.neimark_sacker)} m/s")
        periodic = result.periodic_critical_speed
        print(f"  lowest stable periodic orbit: {periodic:.3f} m/s" if periodic else "  no stable periodic orbit")
        if nl and result.critical_amplitude is not None:
            print(
                f"  lowest sustained hunting: {nl:.3f} m/s ({result.critical_kind}), amplitude "
                f"{result.critical_amplitude * 1e3:.3f} mm"
            )
        if result.small_cycle_speed is not None:
            print(
                f"  small cycle (the branch from the Hopf point, apart from the hunting): stable down to "
                f"{result.small_cycle_speed:.3f} m/s, amplitude {result.small_cycle_amplitude * 1e3:.3f} mm"
            )
    print(
        f"  nonlinear critical speed ({args.method}): {nl:.2f} m/s ({nl * 3.6:.0f} km/h)" if nl else "  nonlinear: none"
    )
    if result.settings.get("no_hunting"):
        print(f"  {result.settings['no_hunting']}")
    if comparison is not None:
        print(f"  against the path following (the definition): {comparison['text']}")
        at_fold, at_definition = comparison.get("at_fold_amplitude"), comparison.get("at_definition")
        for reading in (at_fold, None if at_definition == at_fold else at_definition):
            if reading:
                print(f"  against the path following (the definition): {reading['text']}")
    for note in (result.settings.get("note"),):
        if note:
            print(f"railhunt: note: {note}", file=sys.stderr)
    print_written(written)
    return 0


def _cmd_bifurcation(args) -> int:
    """bifurcation diagram by path following: branches, folds, Hopf point, figure and branch table"""
    return _cmd_critical(args)


def _bifurcation_options(p) -> None:
    _critical_options(p, out=False)


_JSON = "print the result as JSON"
#: The integrators of railhunt.nonlinear.simulate.METHODS (a copy, so that --help imports no NumPy; a test
#: checks they are the same).
INTEGRATORS = ("ROS34PW2", "RK45", "DOP853", "LSODA", "Radau", "BDF")
_INTEGRATOR_HELP = "integrator: " + ", ".join(INTEGRATORS) + " (ROS34PW2, a Rosenbrock method of order 3)"


def add_vehicle_options(p, *, radius_alias: bool = True) -> None:
    """Declare the contact, creep and flange options of the nonlinear vehicle (shared with ``railhunt curving``).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    radius_alias : bool, optional
        Also ``--radius`` for ``--rolling-radius`` (see :func:`~railhunt.commands.contact_options.add_contact_options`).
    """
    from railhunt.commands.contact_options import add_contact_options

    add_contact_options(p, radius_alias=radius_alias)
    p.add_argument("--shear-modulus", type=quantity("Pa", "shear-modulus"), default=None,
                   help="G with --contact-table: creep coefficients G a b c11, G a b c22, G (ab)^1.5 c23")  # fmt: skip
    p.add_argument("--coefficients", choices=("model", "contact"), default="model",
                   help="Kalker coefficients: the model's (chi) or the contact's Hertz ellipse (model)")  # fmt: skip
    p.add_argument("--coefficient-variation", choices=("point", "constant"), default="point",
                   help="with profiles or a table with the ellipse: the coefficients follow the contact point and N "
                   "(point: Hertz-Kalker, the model's scaled to it with --coefficients model) or stay the centred "
                   "ones (constant) (point)")  # fmt: skip
    p.add_argument("--creep", choices=("linear", "she", "polach"), default="she", help="creep law (she)")
    p.add_argument("--friction", type=float, default=0.3, help="coefficient of friction (0.3)")
    p.add_argument("--polach-ka", type=float, default=1.0, help="Polach's k_A (1)")
    p.add_argument("--polach-ks", type=float, default=1.0, help="Polach's k_S (1)")
    p.add_argument("--flange", choices=("geometry", "spring", "off"), default=None,
                   help="flange contact (geometry with --wheel or --contact-table, spring with conical)")  # fmt: skip
    p.add_argument("--flange-stiffness", type=quantity("N/m", "flange-stiffness"), default=14.6e6)
    p.add_argument("--flange-clearance", type=quantity("m", "flange-clearance"), default=9.1e-3)
    p.add_argument("--disturb", action="append", default=[], metavar="DOF=VALUE", help="initial displacement")
    p.add_argument("--no-figures", action="store_true", help="write no figures")


def _simulate_options(p) -> None:
    add_vehicle_options(p)
    add_track_options(p, "none")
    p.add_argument("--method", default="ROS34PW2", help=_INTEGRATOR_HELP)
    p.add_argument("--rtol", type=float, default=None, help="relative tolerance (1e-5 for ROS34PW2, else 1e-6)")
    p.add_argument("--assess", action="store_true", help="EN 14363 instability criteria of the run")


def _critical_options(p, out: bool = True) -> None:
    add_vehicle_options(p)
    p.set_defaults(precheck=_check_path_input)  # run by check_options with the range checks, before any warning
    if not out:  # the bifurcation command: always the path following, always its files
        p.set_defaults(method="path")
    else:
        p.add_argument(
            "--method",
            choices=("path", "ramp", "continuation"),
            default="path",
            help="path following of the periodic orbits (path, the default: the lowest stable cycle of the "
            "bifurcation diagram), a deceleration ramp, or stepped simulations (continuation); the last two "
            "are cross-checks",
        )
        p.add_argument(
            "--against-path",
            action="store_true",
            help="ramp, continuation: also run the path following and report the difference from it",
        )
    p.add_argument(
        "--start",
        choices=("both", "hopf", "simulation"),
        default="both",
        help="path: branches from the Hopf point and from a cycle simulated at --vmax (both)",
    )
    p.add_argument("--vmin", type=speed, default=10.0, help="lowest speed (10 m/s)")
    p.add_argument("--vmax", type=speed, default=40.0, help="highest speed, where the run starts (40 m/s)")
    p.add_argument("--step", type=speed, default=2.5, help="continuation step; path: largest speed step (2.5 m/s)")
    p.add_argument(
        "--rate",
        type=quantity("m/s^2", "rate"),
        default=0.5,
        help="ramp deceleration (0.5 m/s^2; it lags the fold, slower is more accurate)",
    )
    p.add_argument(
        "--floor",
        type=quantity("m", "floor"),
        default=2e-4,
        help="continuation: a motion of the leading wheelset below this counts as no hunting (0.2 mm; "
        "1.5mm leaves out the small S1002/60E1 cycle and gives the hunting cycle's fold)",
    )
    p.add_argument("--integrator", default="ROS34PW2", help=_INTEGRATOR_HELP)
    if out:
        p.add_argument("--out", metavar="DIR", help="write critical.json, branches.csv and the figure into DIR")


COMMANDS = (
    Command(
        "nonlinear",
        help="nonlinear hunting: creep saturation, flange, limit cycles",
        subcommands=(
            Command("simulate", _cmd_simulate, _simulate_options, out="out/nonlinear", json=_JSON),
            Command("critical-speed", _cmd_critical, _critical_options, json=_JSON),
            Command("bifurcation", _cmd_bifurcation, _bifurcation_options, out="out/bifurcation", json=_JSON),
        ),
    ),
)
