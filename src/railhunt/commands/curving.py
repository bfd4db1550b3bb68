"""``railhunt curving``: steady-state curving in a circular curve, one case or a sweep, with EN 14363's limits."""

from __future__ import annotations

import sys

from railhunt.commands.command import Command
from railhunt.commands.common import model_and_parameters, print_json, print_written, quantity, speed
from railhunt.errors import RailhuntError

__all__ = ["COMMANDS"]

_length = quantity("m", "radius")
_cant = quantity("m", "cant")
_deficiency = quantity("m", "cant-deficiency")


def _options(p) -> None:
    from railhunt.commands.nonlinear import add_vehicle_options

    p.add_argument(
        "--radius",
        dest="curve_radius",
        type=_length,
        metavar="R",
        help="curve radius, positive to the left, e.g. 600m (or --radii)",
    )
    p.add_argument("--radii", dest="curve_radii", type=_length, nargs="+", metavar="R", help="radii of a sweep")
    p.add_argument("--cant", type=_cant, default=0.0, help="cant over 1.5 m, e.g. 150mm (0)")
    p.add_argument("--speed", type=speed, help="speed, e.g. 120km/h (or --cant-deficiency)")
    p.add_argument("--speeds", type=speed, nargs="+", metavar="V", help="speeds of a sweep")
    p.add_argument("--cant-deficiency", type=_deficiency, help="cant deficiency, e.g. 100mm (sets the speed)")
    p.add_argument("--cant-deficiencies", type=_deficiency, nargs="+", metavar="I", help="cant deficiencies of a sweep")
    p.add_argument(
        "--vary",
        nargs="+",
        metavar="NAME V",
        default=None,
        help="sweep a model parameter: NAME V1 V2 ... (SI or with units), e.g. kox 128kN/m 256kN/m",
    )
    p.add_argument(
        "--method",
        choices=("nonlinear", "linear"),
        default="nonlinear",
        help="nonlinear contact (default) or linear (conical, linear creep)",
    )
    p.add_argument(
        "--transition",
        type=quantity("m", "transition"),
        default=None,
        help="run the nonlinear vehicle through a curve entry and exit with clothoids of this length",
    )
    p.add_argument(
        "--curve-length",
        type=quantity("m", "curve-length"),
        default=300.0,
        help="length of the circular curve of --transition (300 m)",
    )
    p.add_argument("--dt", type=quantity("s", "dt"), default=0.02, help="output step of --transition (0.02 s)")
    p.add_argument("--freight", action="store_true", help="a freight wagon: alpha = 0.85 in EN 14363's sum-Y limit")
    add_vehicle_options(p, radius_alias=False)  # --radius is the curve's here; --rolling-radius the wheels'
    p.set_defaults(precheck=_precheck)


def _cases(args) -> tuple[list[tuple[float, float, float]], str]:
    """(radius, cant, speed) of every case, and the swept quantity."""
    from railhunt.curving.track import speed_for_cant_deficiency

    radii = args.curve_radii or [args.curve_radius]
    speeds = args.speeds or ([args.speed] if args.speed is not None else None)
    deficiencies = args.cant_deficiencies or ([args.cant_deficiency] if args.cant_deficiency is not None else None)
    cases = []
    for R in radii:
        if speeds is not None:
            cases += [(R, args.cant, v) for v in speeds]
        else:
            cases += [(R, args.cant, speed_for_cant_deficiency(R, args.cant, d)) for d in deficiencies]
    swept = "radius" if args.curve_radii else ("speed" if args.speeds else "cant_deficiency")
    return cases, swept


def _precheck(args) -> None:
    from railhunt.commands.common import plausible
    from railhunt.curving.track import check_curve
    from railhunt.model.limits import check_count

    if args.curve_radius is None and not args.curve_radii:
        raise RailhuntError("curving: give --radius R (e.g. 600m) or --radii R1 R2 ...")
    if args.curve_radius is not None and args.curve_radii:
        raise RailhuntError("--radii: give either --radius or --radii, not both")
    given = [o for o, v in (("--speed", args.speed), ("--speeds", args.speeds),
                            ("--cant-deficiency", args.cant_deficiency),
                            ("--cant-deficiencies", args.cant_deficiencies)) if v is not None]  # fmt: skip
    if len(given) != 1:
        raise RailhuntError(
            "curving: give one of --speed, --speeds, --cant-deficiency, --cant-deficiencies"
            + (f" (got {', '.join(given)})" if given else "")
        )
    if args.vary is not None:
        if len(args.vary) < 2:
            raise RailhuntError("--vary: give a parameter name and at least one value (--vary kox 128kN/m 256kN/m)")
        if args.curve_radii or args.speeds or args.cant_deficiencies:
            raise RailhuntError("--vary: sweep one quantity at a time (with --radius and --speed or --cant-deficiency)")
        check_count("speeds", len(args.vary) - 1, "--vary")
    if args.curve_radii and (args.speeds or args.cant_deficiencies):
        raise RailhuntError("--radii: sweep one quantity at a time (with --speed or --cant-deficiency)")
    if args.disturb:
        raise RailhuntError("--disturb: curving is a steady state; it has no initial displacement")
    for R in args.curve_radii or [args.curve_radius]:
        check_curve(R, args.cant)
    for d in args.cant_deficiencies or ([args.cant_deficiency] if args.cant_deficiency is not None else []):
        plausible("cant-deficiency", d, "--cant-deficiency")
    for v in args.speeds or ([args.speed] if args.speed is not None else []):
        if not v > 0:
            raise RailhuntError(f"--speed must be a positive speed, got {v:g} m/s")
        plausible("speed", v, "--speed")
    n = len(args.curve_radii or args.speeds or args.cant_deficiencies or [0])
    check_count("speeds", n, "--radii/--speeds/--cant-deficiencies")
    if args.transition is not None:
        check_curve(args.curve_radius or args.curve_radii[0], args.cant, args.transition)
        if args.curve_radii or args.speeds or args.cant_deficiencies:
            raise RailhuntError("--transition: a curve entry runs one curve at one speed (no sweep)")
        if args.method == "linear":
            raise RailhuntError("--transition: the run is nonlinear; leave out --method linear")
        if not args.curve_length > 0:
            raise RailhuntError(f"--curve-length must be a positive length, got {args.curve_length:g} m")
        if not 0 < args.dt <= 1.0:
            raise RailhuntError(f"--dt must be a positive step of at most 1 s, got {args.dt:g} s")
        duration = (2 * args.transition + args.curve_length + 60.0) / 1.0
        check_count("time samples", duration / args.dt + 1, "--transition/--curve-length/--dt")
    if args.method == "linear" and (args.wheel or args.contact not in (None, "conical") or args.contact_table):
        raise RailhuntError(
            "--method linear: conical wheels and linear creep; --wheel/--contact-table need --method nonlinear"
        )


def _designs(args, model, params) -> list:
    """(value, parameters) of each value of ``--vary NAME V ...``: the study machinery's designs and checks.

    :func:`railhunt.studies.study.parameter_designs` makes the parameter sets (units, limits, derived
    defaults following), :func:`railhunt.commands.studies.check_values` warns about a value far from the
    preset's, as for ``railhunt study``.
    """
    from railhunt.commands.studies import check_values
    from railhunt.studies.study import parameter_designs

    name, texts = args.vary[0], args.vary[1:]
    if name not in model.parameter_table:
        raise RailhuntError(f"--vary: model {model.name!r} has no parameter {name!r}")
    check_values(model, params, name, texts, "--vary")
    values, designs = parameter_designs(model, params, name, texts)
    return [(float(value), design) for value, design in zip(values, designs)]


def _cmd_curving(args) -> int:
    """steady-state curving: wheelset shifts, Y, Q, Y/Q, T gamma in a curve (EN 14363)"""
    from railhunt.commands.nonlinear import nonlinear_vehicle
    from railhunt.curving.assessment import assess_curving
    from railhunt.curving.steady import steady_curving
    from railhunt.io.plots_curving import write_curving
    from railhunt.nonlinear.vehicle import wheelset_parameters

    model, params = model_and_parameters(args)
    cases, swept = _cases(args)
    if args.transition is not None:
        return _transient(args, model, params, cases[0])
    designs = [(None, params)] if args.vary is None else _designs(args, model, params)
    if args.vary is not None:
        swept = args.vary[0]
    alpha = 0.85 if args.freight else 1.0
    results, assessments = [], []
    for _, p in designs:  # one design and a sweep of the curve, or one curve and the designs of --vary
        veh = None if args.method == "linear" else nonlinear_vehicle(args, model, p)
        Q0 = float(wheelset_parameters(model, p)["wheel_load"].max())
        for R, D, v in cases:
            r = steady_curving(model, p, R, D, v, method=args.method, vehicle=veh)
            results.append(r)
            assessments.append(assess_curving(r, Q0, alpha=alpha, friction=args.friction))
    values = None if args.vary is None else [value for value, _ in designs]
    extra = {"assessment": [a.to_dict() for a in assessments]}
    if values is not None:
        extra["vary"] = {"parameter": args.vary[0], "values": values}
    written = write_curving(results, args.out, x=swept, figures=not args.no_figures, extra=extra, values=values)
    if args.json:
        out = [dict(r.to_dict(), assessment=a.to_dict()) for r, a in zip(results, assessments)]
        if values is not None:
            out = [dict(o, **{args.vary[0]: x}) for o, x in zip(out, values)]
        print_json(out[0] if len(out) == 1 else out)
        return 0
    for k, (r, a) in enumerate(zip(results, assessments)):
        if values is not None:
            print(f"{args.vary[0]} = {values[k]:g}:")
        print(
            f"R = {r.radius:g} m, cant {r.cant * 1e3:g} mm, {r.speed * 3.6:.1f} km/h: cant deficiency "
            f"{r.cant_deficiency * 1e3:.0f} mm, a_q = {r.lateral_acceleration:.3f} m/s^2 ({r.method}; {a.zone})"
        )
        for w, row in zip(r.wheelsets, a.rows):
            flange = "/".join(s for s, wh in (("left", w.left), ("right", w.right)) if wh["flange_contact"]) or "-"
            print(
                f"  {w.name}: y {w.lateral_shift * 1e3:+.2f} mm, psi {w.angle_of_attack * 1e3:+.2f} mrad, "
                f"Y {w.left['Y'] / 1e3:+.1f}/{w.right['Y'] / 1e3:+.1f} kN, Q {w.left['Q'] / 1e3:.1f}/"
                f"{w.right['Q'] / 1e3:.1f} kN, sum Y {w.sum_Y / 1e3:+.1f} kN (limit {row['sum_Y_limit'] / 1e3:.1f}), "
                f"Y/Q {row['Y_Q']:.2f} (limit {row['Y_Q_limit']:.1f}), T gamma {w.left['T_gamma']:.0f}/"
                f"{w.right['T_gamma']:.0f} N, flange {flange}"
            )
        print(f"  EN 14363: {'within the limits' if a.passed else 'LIMIT EXCEEDED'}")
        for note in r.notes:
            print(f"railhunt: note: {note}", file=sys.stderr)
    print_written(written)
    return 0


def _transient(args, model, params, case) -> int:
    import numpy as np

    from railhunt.commands.nonlinear import nonlinear_vehicle
    from railhunt.curving.steady import steady_curving
    from railhunt.curving.track import designed_track
    from railhunt.curving.transient import transient_curving
    from railhunt.io.plots_curving import write_transient

    R, D, v = case
    veh = nonlinear_vehicle(args, model, params)
    half = float(np.ptp(veh.positions)) / 2 + 10.0 if veh.positions.size else 10.0
    track = designed_track(R, D, args.transition, curve_length=args.curve_length, straight=half)
    run = transient_curving(veh, track, v, dt=args.dt)
    steady = steady_curving(model, params, R, D, v, vehicle=veh)
    q = run.quantities
    yq = np.fmax(q["Y_Q_left"], q["Y_Q_right"])
    peaks = {
        "max_sum_Y": float(np.nanmax(np.abs(q["sum_Y"]))),
        "max_Y_Q": float(np.nanmax(yq)),
        "max_angle_of_attack": float(np.nanmax(np.abs(q["angle_of_attack"]))),
    }
    extra = {"track": track.to_dict(), "steady": steady.to_dict(), **peaks}
    written = write_transient(run, args.out, figures=not args.no_figures, extra=extra)
    if args.json:
        print_json({"radius": R, "cant": D, "speed": v, "transition": args.transition, **peaks,
                    "steady": steady.to_dict()})  # fmt: skip
        return 0
    print(
        f"curve entry and exit: R = {R:g} m, cant {D * 1e3:g} mm, transitions {args.transition:g} m, "
        f"{v * 3.6:.1f} km/h: max |sum Y| {peaks['max_sum_Y'] / 1e3:.1f} kN, max Y/Q {peaks['max_Y_Q']:.2f}, "
        f"max |angle of attack| {peaks['max_angle_of_attack'] * 1e3:.2f} mrad"
    )
    for w in steady.wheelsets:
        print(f"  steady in the curve, {w.name}: y {w.lateral_shift * 1e3:+.2f} mm, sum Y {w.sum_Y / 1e3:+.1f} kN")
    print_written(written)
    return 0


COMMANDS = (Command("curving", _cmd_curving, _options, out="out/curving", json="print one JSON object"),)
