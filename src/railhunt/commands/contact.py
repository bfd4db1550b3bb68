"""Commands about the wheel-rail contact: contact geometry, equivalent conicity; contact options of critical-speed."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from railhunt.commands.command import Command
from railhunt.commands.common import files_in, print_json, print_written, quantity, speed
from railhunt.commands.contact_options import (
    add_contact_options,
    apply_contact,
    contact_from_args,
    profile_from_option,
)
from railhunt.errors import RailhuntError

if TYPE_CHECKING:
    import numpy as np

__all__ = ["COMMANDS", "parse_range", "add_contact_options", "apply_contact", "contact_from_args"]

length = quantity("m", "length")


def parse_range(text: str, unit: str = "m", name: str = "range") -> np.ndarray:
    """``START:STOP:STEP`` (SI or with units, STOP included) -> values; a single value is a one-element range.

    Parameters
    ----------
    text : str
        ``START:STOP:STEP`` or one value, numbers in SI or with units.
    unit : str, optional
        The SI unit the values are converted to.
    name : str, optional
        The option's name in error messages.

    Returns
    -------
    numpy.ndarray
        The values in ``unit``, ``STOP`` appended when the steps do not reach it.

    Examples
    --------
    >>> parse_range("1mm:3mm:0.5mm").round(6).tolist()
    [0.001, 0.0015, 0.002, 0.0025, 0.003]
    """
    import numpy as np

    from railhunt.model.units import parse_quantity

    parts = str(text).split(":")
    if len(parts) == 1:
        return np.array([parse_quantity(parts[0], unit, name)])
    if len(parts) != 3:
        raise RailhuntError(f"{name}: write START:STOP:STEP (e.g. 1mm:6mm:0.5mm), not {text!r}")
    start, stop, step = (parse_quantity(p, unit, name) for p in parts)
    if not all(math.isfinite(v) for v in (start, stop, step)) or step <= 0 or stop < start:
        raise RailhuntError(f"{name}: {text!r} needs START <= STOP and a positive STEP")
    from railhunt.model.limits import check_count

    n = check_count("amplitudes", math.floor((stop - start) / step + 1e-9) + 1, name) - 1
    values = start + step * np.arange(n + 1)
    if stop - values[-1] > 1e-9 * max(abs(stop), step):
        values = np.append(values, stop)
    return values


def _amplitudes(text: str):
    """The values of ``--amplitudes``, each positive and within the lateral range of a wheelset."""
    from railhunt.commands.common import plausible

    amplitudes = parse_range(text, "m", "--amplitudes")
    if not amplitudes.min() > 0:
        raise RailhuntError(f"--amplitudes: an amplitude must be positive, got {amplitudes.min() * 1e3:g} mm")
    plausible("amplitude", float(amplitudes.max()), "--amplitudes")
    return amplitudes


def _add_pair(p, *, wheel_required: bool) -> None:
    from railhunt.commands.contact_file import GivenOption  # records what was given: a table refuses these

    g = p.add_argument_group("wheel/rail pair")
    a = {"action": GivenOption}
    flag = {"action": GivenOption, "nargs": 0, "default": False}
    g.add_argument("--wheel", required=wheel_required, **a, help="wheel profile: S1002 or a CSV file (y,z in m)")
    g.add_argument("--rail", default="60E1", **a, help="rail profile: 60E1 or a CSV file (y,z in m); default 60E1")
    g.add_argument("--inclination", default="1/40", **a, help="rail inclination, e.g. 1/40, 1/20, 0 (default 1/40)")
    g.add_argument("--gauge", type=length, default=1.435, **a, help="track gauge, m or with unit (default 1.435m)")
    g.add_argument("--flange-back", type=length, default=1.360, **a, help="flange-back spacing (default 1.360m)")
    g.add_argument("--radius", type=length, default=0.46, **a, help="nominal rolling radius (default 0.46m)")
    g.add_argument("--mirror-wheel", **flag, help="mirror a measured wheel profile (negate its y)")
    g.add_argument("--mirror-rail", **flag, help="mirror a measured rail profile (negate its y)")
    g.add_argument("--y-max", type=length, default=0.010, **a, help="table range +-y_max (default 10mm)")
    g.add_argument("--step", dest="table_step", type=length, default=1e-4, **a, help="table step in y (0.1mm)")
    p.set_defaults(given_options=())


def _table(args, wheel: str, rail: str, radius: float):
    from railhunt.contact.geometry import contact_table

    return contact_table(
        profile_from_option(wheel, "wheel", getattr(args, "mirror_wheel", False)),
        profile_from_option(rail, "rail", getattr(args, "mirror_rail", False)),
        inclination=args.inclination,
        gauge=args.gauge,
        flange_back=args.flange_back,
        radius=radius,
        y_max=getattr(args, "y_max", 0.010),
        step=getattr(args, "table_step", 1e-4),
    )


def _cmd_contact(args) -> int:
    """rigid wheel-rail contact geometry against lateral displacement, from profiles or a contact table"""
    import numpy as np

    from railhunt.commands.contact_file import contact_summary, print_summary, run_table
    from railhunt.contact.geometry import FIELDS
    from railhunt.contact.tablefile import table_columns
    from railhunt.contact.track import make_track

    if not (math.isfinite(args.wheel_load) and args.wheel_load > 0):
        raise RailhuntError(f"--wheel-load: must be a positive force, got {args.wheel_load:g} N")
    if args.contact_table:
        return run_table(args)
    if not args.wheel:
        raise RailhuntError("contact: give --wheel WHEEL (S1002 or a CSV file) or --contact-table FILE.csv")
    for name, value in (("--half-gauge", args.half_gauge), ("--shear-modulus", args.shear_modulus)):
        if value is not None:
            raise RailhuntError(f"{name}: needs --contact-table FILE.csv (profiles give their own contact positions "
                                "and ellipse)")  # fmt: skip
    table = _table(args, args.wheel, args.rail, args.radius)
    summary = contact_summary(table.y, table.rolling_radius_left, table.rolling_radius_right,
                              table.contact_angle_left, table.contact_angle_right, table.roll)  # fmt: skip
    data = table.to_dict() | {
        "centred": summary["centred"],
        "conicity": {f"{a * 1e3:g}mm": g for a, g in summary["conicity"].items()},
    }
    if args.out:
        from railhunt.io.output import output_folder, write_csv, write_json
        from railhunt.io.plots_contact import plot_contact, plot_profiles

        track = make_track(
            profile_from_option(args.wheel, "wheel", args.mirror_wheel),
            profile_from_option(args.rail, "rail", args.mirror_rail),
            inclination=args.inclination, gauge=args.gauge, flange_back=args.flange_back, radius=args.radius,
        )  # fmt: skip
        title = f"{table.info['wheel']} on {table.info['rail']} {args.inclination}, gauge {args.gauge:g} m"
        with output_folder(args.out) as tmp:
            write_csv(tmp / "contact.csv", ["y", *FIELDS], [table.y, *(getattr(table, f) for f in FIELDS)])
            # the --contact-table format, with the Hertz ellipse and Kalker's coefficients under Q / cos(delta)
            write_csv(tmp / "contact_table.csv", *table_columns(table, args.wheel_load))
            write_json(tmp / "contact.json", data)
            plot_profiles(track, tmp / "profiles", title)
            plot_contact(table, tmp / "contact", title)
            written = files_in(args.out, tmp)
    if args.json:
        print_json(data)
        return 0
    info = table.info
    print(
        f"{info['wheel']} on {info['rail']}, inclination {args.inclination}, gauge {args.gauge:g} m, "
        f"flange-back {args.flange_back:g} m, r0 {args.radius:g} m; y step {info['step'] * 1e3:g} mm"
    )
    print(f"contact points at y = 0: {table.e0 * 2:.4f} m apart (e0 = {table.e0:.4f} m)")
    print_summary(summary)
    print(f"{'y (mm)':>7} {'dr (mm)':>9} {'delta_l':>8} {'delta_r':>8} {'roll':>9} {'lift':>8}  (deg, mrad, mm)")
    for y in np.arange(-int(args.y_max * 1e3), int(args.y_max * 1e3) + 1):
        v = table.at(y * 1e-3)
        print(
            f"{y:7.0f} {v['delta_r'] * 1e3:9.4f} {math.degrees(v['contact_angle_left']):8.3f} "
            f"{math.degrees(v['contact_angle_right']):8.3f} {v['roll'] * 1e3:9.4f} {v['lift'] * 1e3:8.4f}"
        )
    if table.two_point_contact:
        print("two-point contact / contact jumps at y (mm): " + ", ".join(
            f"[{a * 1e3:.1f}, {b * 1e3:.1f}]" for a, b in table.two_point_contact))  # fmt: skip
    if args.out:
        print_written(written)
    return 0


def _cmd_conicity(args) -> int:
    """equivalent conicity against amplitude (EN 15302)"""
    from railhunt.contact.conicity import equivalent_conicity, read_delta_r

    given = [name for name, v in (("--delta-r", args.delta_r), ("--wheel", args.wheel),
                                  ("--contact-table", args.contact_table)) if v]  # fmt: skip
    if len(given) > 1:
        raise RailhuntError(f"{given[1]}: give one of --delta-r FILE.csv, --wheel/--rail, --contact-table FILE.csv")
    if args.delta_r or args.contact_table:
        from railhunt.commands.contact_file import refuse_profile_options

        refuse_profile_options(args, "--delta-r" if args.delta_r else "--contact-table")
    if args.delta_r:
        source, label = read_delta_r(args.delta_r), f"Delta r table {args.delta_r}"
    elif args.contact_table:
        from railhunt.contact.tablefile import read_contact_table

        t = read_contact_table(args.contact_table, half_gauge=args.gauge / 2)  # e0 only completes columns
        source, label = (t.y, t.rolling_radius_left - t.rolling_radius_right), f"contact table {args.contact_table}"
    elif args.wheel:
        source = _table(args, args.wheel, args.rail, args.radius)
        label = f"{source.info['wheel']} on {source.info['rail']} {args.inclination}, gauge {args.gauge:g} m"
    else:
        raise RailhuntError(
            "give --delta-r FILE.csv (header y,delta_r), --wheel WHEEL --rail RAIL or --contact-table FILE.csv"
        )
    amplitudes = _amplitudes(args.amplitudes)
    curve = equivalent_conicity(source, amplitudes, method=args.method)
    try:
        at3 = float(equivalent_conicity(source, [0.003], method=args.method).conicity[0])
    except RailhuntError:
        at3 = None
    data = curve.to_dict() | {"conicity_3mm": at3, "source": label}
    if args.out:
        from railhunt.io.output import output_folder, write_csv, write_json
        from railhunt.io.plots_contact import plot_conicity

        with output_folder(args.out) as tmp:
            write_csv(tmp / "conicity.csv", ["amplitude", "conicity"], [curve.amplitude, curve.conicity])
            write_json(tmp / "conicity.json", data)
            plot_conicity(curve, tmp / "conicity", f"equivalent conicity, {label}")
    if args.json:
        print_json(data)
        return 0
    print(f"equivalent conicity ({args.method}), {label}")
    for a, c in zip(curve.amplitude, curve.conicity):
        print(f"  {a * 1e3:6.2f} mm  {c:.4f}")
    print("  at 3 mm: " + ("outside the table" if at3 is None else f"{at3:.4f}"))
    return 0


def _cmd_quasilinear(args) -> int:
    """linear critical speed with the contact linearised at each amplitude"""
    from railhunt.commands.common import model_and_parameters
    from railhunt.studies.quasilinear import critical_speed_vs_amplitude

    model, params = model_and_parameters(args)
    amplitudes = _amplitudes(args.amplitudes)
    if not (args.wheel or args.rail or args.contact or args.contact_table):
        args.wheel = "S1002"  # quasi-linear's default pair: S1002 on 60E1
    chosen = contact_from_args(args, model, params, y_max=max(0.010, float(amplitudes.max()) + 0.001))
    table = chosen.table
    gravity = True if args.contact_gravity else None
    result = critical_speed_vs_amplitude(
        model, params, table, amplitudes, vmin=args.vmin, vmax=args.vmax, gravity=gravity
    )
    if chosen.kind == "table":  # a user's table: no profiles, inclination or gauge of railhunt's making
        data = result.to_dict() | {"contact": None, "contact_table": str(chosen.label)}
        heading = f"{model.name}, contact table {chosen.label}"
    else:
        data = result.to_dict() | {"contact": args.contact, "inclination": args.inclination, "gauge": args.gauge,
                                   "flange_back": args.flange_back, "radius": float(table.info["radius"])}  # fmt: skip
        heading = f"{model.name}, {args.contact} {args.inclination}, gauge {args.gauge:g} m, "
        heading += f"flange-back {args.flange_back:g} m"
    if args.out:
        from railhunt.io.output import output_folder, write_csv, write_json
        from railhunt.io.plots_contact import plot_quasilinear

        with output_folder(args.out) as tmp:
            write_csv(
                tmp / "quasilinear.csv",
                ["amplitude", "conicity", "critical_speed", "frequency_hz"],
                [result.amplitude, result.conicity, result.critical_speed, result.frequency_hz],
            )
            write_json(tmp / "quasilinear.json", data)
            plot_quasilinear(result, tmp / "quasilinear", heading.replace(", ", ": ", 1))
    if args.json:
        print_json(data)
        return 0
    print(heading)
    print(f"{'amplitude':>10} {'tan g_e':>8} {'v_cr (m/s)':>11} {'(km/h)':>7} {'f (Hz)':>7}")
    for a, g, v, f in zip(result.amplitude, result.conicity, result.critical_speed, result.frequency_hz):
        print(f"{a * 1e3:8.2f}mm {g:8.4f} {v:11.2f} {v * 3.6:7.1f} {f:7.3f}")
    return 0


def _contact_command_options(p) -> None:
    _add_pair(p, wheel_required=False)
    t = p.add_argument_group("a contact table instead of the profiles")
    t.add_argument(
        "--contact-table",
        metavar="FILE.csv",
        help="read a contact table (y,r_left,r_right,delta_left,delta_right[,e_*,roll,a_*,...], the format of "
        "contact_table.csv) instead of --wheel/--rail: complete, summarise and with --out write it back",
    )
    t.add_argument(
        "--half-gauge",
        type=length,
        default=None,
        help="with --contact-table: the contact positions e_left = e_right where the table has none, e.g. 0.75m",
    )
    t.add_argument(
        "--shear-modulus",
        type=quantity("Pa", "shear-modulus"),
        default=None,
        help="G with --contact-table: the centred creep coefficients G a b c11, G a b c22, G (ab)^1.5 c23",
    )
    p.add_argument(
        "--wheel-load",
        type=quantity("N", "wheel-load"),
        default=51250.0,
        help="static wheel load Q of the ellipse columns of contact_table.csv, n = Q / cos(delta) (51.25kN; "
        "with --contact-table: where the table has the ellipse but no n_left, n_right)",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        help="write contact.csv, contact_table.csv (--contact-table format), contact.json and figures into DIR "
        "(with --contact-table: contact_table.csv, contact.json and the contact figure)",
    )


def _conicity_options(p) -> None:
    p.add_argument("--delta-r", metavar="FILE.csv", help="a Delta r table, header y,delta_r (m)")
    p.add_argument("--contact-table", metavar="FILE.csv", help="a contact table (Delta r = r_left - r_right)")
    _add_pair(p, wheel_required=False)
    p.add_argument("--amplitudes", default="1mm:6mm:0.5mm", help="START:STOP:STEP, STOP included (1mm:6mm:0.5mm)")
    p.add_argument("--method", choices=("integration", "regression"), default="integration")
    p.add_argument("--out", metavar="DIR", help="write conicity.csv, conicity.json and a figure into DIR")


def _quasilinear_options(p) -> None:
    add_contact_options(p, linearised=True)
    p.add_argument("--amplitudes", default="1mm:8mm:0.5mm", help="START:STOP:STEP, STOP included (1mm:8mm:0.5mm)")
    p.add_argument("--vmin", type=speed, default=1.0, help="lowest speed (default 1 m/s)")
    p.add_argument("--vmax", type=speed, default=150.0, help="highest speed (default 150 m/s)")
    p.add_argument("--out", metavar="DIR", help="write quasilinear.csv, .json and a figure into DIR")


COMMANDS = (
    Command("contact", _cmd_contact, _contact_command_options, model=False),
    Command("conicity", _cmd_conicity, _conicity_options, model=False),
    Command("quasi-linear", _cmd_quasilinear, _quasilinear_options),
)
