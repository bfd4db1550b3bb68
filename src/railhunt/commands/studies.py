"""Commands for parameter studies: study (and --paper), map, calibrate, and where they run (here, local cores, Dask)."""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path

from railhunt.commands.command import Command
from railhunt.commands.common import (
    count,
    model_and_parameters,
    print_json,
    print_written,
    speed,
)
from railhunt.errors import RailhuntError
from railhunt.stability.critical import METHODS
from railhunt.studies.study import MAP_LIMIT

__all__ = ["COMMANDS", "add_run_options", "run_options", "check_values"]


def add_run_options(p: argparse.ArgumentParser) -> None:
    """Add ``--workers``, ``--scheduler`` and ``--serial`` (where a study runs) to ``p``.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    """
    p.add_argument("--workers", type=count("--workers"), help="start a local Dask cluster of N worker processes")
    p.add_argument("--scheduler", metavar="ADDRESS", help="run on an existing Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--serial", action="store_true", help="run in this process (default: all local cores)")


_ADDRESS = re.compile(r"^(?:(?:tcp|tls|ws|wss|ucx)://)?(?:\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.-]+):(\d{1,5})$")


def run_options(args) -> dict:
    """The parallel-run options, checked: a scheduler address as tcp://HOST:PORT, workers capped at the cores.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``workers``, ``scheduler`` and ``serial`` (see :func:`add_run_options`).

    Returns
    -------
    dict
        ``{"workers": int or None, "scheduler": str or None, "serial": bool}``.
    """
    workers, scheduler = args.workers, args.scheduler
    if args.serial and (workers is not None or scheduler is not None):
        raise RailhuntError("--serial runs in this process: give it without --workers or --scheduler")
    if workers is not None and scheduler is not None:
        raise RailhuntError("--workers starts a local cluster, --scheduler uses a running one: give one of them")
    if scheduler is not None:
        match = _ADDRESS.match(scheduler.strip())
        if not match or not 0 < int(match.group(1)) < 65536:
            raise RailhuntError(
                f"--scheduler: {scheduler!r} is not a Dask scheduler address; write tcp://HOST:PORT, "
                "e.g. tcp://127.0.0.1:8786"
            )
    cores = os.cpu_count() or 1
    if workers is not None and workers > cores:
        print(
            f"railhunt: note: --workers {workers} is more than the {cores} cores here; using {cores}", file=sys.stderr
        )
        workers = cores
    return {"workers": workers, "scheduler": scheduler, "serial": args.serial}


def check_values(model, params, name: str, values, option: str) -> None:
    """Each value of a study against the parameter's preset value (a factor of 1e6 refused, 100 warned).

    Parameters
    ----------
    model, params :
        The model and the base parameter set.
    name : str
        The parameter (a name the model lacks is left to the study to refuse).
    values : sequence
        SI numbers or strings with units.
    option : str
        The option that gave them, for the messages (``--values``, ``--range``, ``--vary``).
    """
    from railhunt.commands.common import deferred_warnings, warn
    from railhunt.model.limits import check_relative
    from railhunt.model.units import parse_quantity

    if name not in model.parameter_table:
        return
    unit = model.parameter_table[name].unit
    base = float(params[name])
    with deferred_warnings():
        for v in values:
            value = parse_quantity(v, unit, name)
            note = check_relative(name, value, base, f"{option} of {name}")
            if note:
                warn(note)


def _values(model, name: str, args, params=None) -> list:
    from railhunt.model.units import parse_quantity

    if args.values:
        if params is not None:
            check_values(model, params, name, args.values, "--values")
        return list(args.values)
    if args.range:
        from railhunt.studies.study import values_from_range

        unit = model.parameter_table[name].unit if name in model.parameter_table else "1"
        start, stop = (parse_quantity(x, unit, name) for x in args.range[:2])
        try:
            n = int(args.range[2])
        except ValueError:
            raise RailhuntError(f"--range: N must be a whole number, got {args.range[2]!r}") from None
        values = list(values_from_range(start, stop, n, f"--range of {name}"))
        if params is not None:
            check_values(model, params, name, [values[0], values[-1]], "--range")
        return values
    raise RailhuntError("give --values V ... or --range START STOP N (or --paper)")


def _cmd_study(args) -> int:
    """critical speed against one parameter (Figs 16-20 with --paper)"""
    from railhunt.io.writers import write_study
    from railhunt.reproduction.claims import paper_studies
    from railhunt.studies.study import study

    model, params = model_and_parameters(args)
    run = run_options(args)
    if args.paper and (args.output != "critical_speed" or args.speed is not None):
        raise RailhuntError("--paper reproduces the critical-speed figures: leave out --output and --speed")
    if args.paper:
        rows = paper_studies(model, params, step=args.step, vmax=args.vmax, **run)
        if args.json:
            print_json(
                [
                    {
                        "id": r.claim["id"],
                        "claim": r.claim["claim"],
                        "paper": r.claim["paper_value"],
                        "railhunt": r.explanation,
                        "verdict": r.verdict,
                        **r.result.to_dict(),
                    }
                    for r in rows
                ]
            )
            return 0
        written = []
        for r in rows:
            written += write_study(r.result, Path(args.out) / r.claim["id"], f"{r.claim['where']}: {r.claim['claim']}")
        print(f"{'figure':<8} {'paper':<24} {'railhunt':<58} verdict")
        for r in rows:
            print(f"{r.claim['id']:<8} {r.claim['paper_value']:<24} {r.explanation:<58} {r.verdict}")
        print(f"wrote {len(written)} files under {args.out}")
        return 0
    if not args.parameter:
        raise RailhuntError("study: name a PARAMETER (e.g. railhunt study kox --range 200kN/m 400kN/m 11) or --paper")
    if args.output != "critical_speed" or args.speed is not None:
        return _comfort_study(model, params, args)
    result = study(
        model,
        params,
        args.parameter,
        _values(model, args.parameter, args, params),
        vmax=args.vmax,
        **_search(args, run),
    )
    written = write_study(result, args.out, f"{model.name}: critical speed against {args.parameter}")
    if args.json:
        print_json(result.to_dict())
        return 0
    print(f"{'value':>14} {'v_cr (m/s)':>11} {'km/h':>7} {'f (Hz)':>7}  mode")
    for x, v, f, m in zip(result.values, result.critical_speed, result.frequency_hz, result.mode):
        print(f"{x:14.6g} {v:11.3f} {v * 3.6:7.1f} {f:7.3f}  {m}")
    print_written(written)
    return 0


def _comfort_study(model, params, args) -> int:
    """``railhunt study PARAM ... --output wz --speed V --track erri-low``: a comfort index instead of v_cr."""
    from railhunt.io.comfort_study import write_comfort_study
    from railhunt.studies.comfort_study import comfort_study

    if args.output == "critical_speed":
        raise RailhuntError("--speed is for a comfort output: add --output wz, cc_y or rms_acceleration")
    if args.speed is None:
        raise RailhuntError(f"--output {args.output} needs --speed V (the speed at which comfort is computed)")
    values = _values(model, args.parameter, args, params)
    result = comfort_study(model, params, args.parameter, values, args.output, args.speed, args.track)
    title = f"{model.name}: {args.output} at {args.speed:g} m/s on {result.track} against {args.parameter}"
    written = write_comfort_study(result, args.out, title)
    if args.json:
        print_json(result.to_dict())
        return 0
    print(f"{'value':>14} {args.output:>16}")
    for x, v in zip(result.values, result.value):
        print(f"{x:14.6g} {v:16.5g}")
    print_written(written)
    return 0


def _cmd_map(args) -> int:
    """critical speed over two parameters, with contours"""
    import numpy as np

    from railhunt.io.writers import write_map
    from railhunt.model.units import parse_quantity
    from railhunt.studies.study import study_map, values_from_range

    model, params = model_and_parameters(args)
    g = args.grid
    axes = []
    for name, start, stop, n in (g[0:4], g[4:8]):
        unit = model.parameter_table[name].unit if name in model.parameter_table else "1"
        try:
            count = int(n)
        except ValueError:
            raise RailhuntError(f"map: N of {name} must be a whole number, got {n!r}") from None
        model.parameter_info(name)
        values = values_from_range(
            parse_quantity(start, unit, name), parse_quantity(stop, unit, name), count, f"map axis {name}"
        )
        check_values(model, params, name, [values[0], values[-1]], "map")
        axes.append((name, values))
    result = study_map(
        model,
        params,
        axes[0][0],
        axes[0][1],
        axes[1][0],
        axes[1][1],
        force=args.force,
        **_search(args, run_options(args)),
    )
    written = write_map(result, args.out, f"{model.name}: critical speed (m/s)")
    if args.json:
        print_json(result.to_dict())
        return 0
    finite = result.critical_speed[np.isfinite(result.critical_speed)]
    print(f"{result.critical_speed.size} designs: critical speed {finite.min():.2f} to {finite.max():.2f} m/s")
    print_written(written)
    return 0


def _cmd_calibrate(args) -> int:
    """the parameter value that gives a target critical speed"""
    from railhunt.model.units import parse_quantity
    from railhunt.studies.calibration import calibrate

    model, params = model_and_parameters(args)
    bounds = None
    if args.bounds:
        unit = model.parameter_info(args.parameter).unit
        bounds = tuple(parse_quantity(b, unit, args.parameter) for b in args.bounds)
    result = calibrate(model, params, args.parameter, args.target, bounds)
    if args.json:
        print_json(result.to_dict())
        return 0
    unit = model.parameter_table[args.parameter].unit
    print(
        f"{args.parameter} = {result.value:.6g} {unit} gives a critical speed of {result.critical_speed:.3f} m/s "
        f"(target {args.target:g}; Table value {params[args.parameter]:.6g} {unit})"
    )
    if result.other_solutions:
        print("other solutions in the bounds: " + ", ".join(f"{x:.6g}" for x in result.other_solutions))
    return 0


def _add_method_options(p, step: float) -> None:
    add_run_options(p)
    p.add_argument(
        "--method",
        choices=METHODS,
        default="adaptive",
        help="critical-speed method of each design: adaptive (default), exact (alias crossings) or sweep",
    )
    p.add_argument(
        "--no-continuation", action="store_true", help="search every design afresh (no start from its neighbour)"
    )
    p.add_argument("--step", type=speed, default=step, help=f"sweep step for --method sweep, m/s ({step:g})")


def _search(args, run: dict) -> dict:
    """The keywords of ``study`` and ``study_map`` that say how and where each design is searched."""
    return {"step": args.step, "method": args.method, "continuation": not args.no_continuation, **run}


def _study_options(p) -> None:
    p.add_argument("parameter", nargs="?", help="parameter name, e.g. kox")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--values", nargs="+", help="values, SI or with units")
    g.add_argument("--range", nargs=3, metavar=("START", "STOP", "N"), help="N values from START to STOP")
    p.add_argument("--paper", action="store_true", help="reproduce Figs 16-20 with the paper's claims beside")
    _add_method_options(p, 0.5)
    p.add_argument("--vmax", type=speed, default=150.0, help="highest speed searched (150 m/s)")
    p.add_argument(
        "--output",
        default="critical_speed",
        help="what each design gives: critical_speed (default) or a comfort index at --speed on --track: "
        "wz, cc_y, cc_y_p95, n_mv_lateral or rms_acceleration",
    )
    p.add_argument("--speed", type=speed, default=None, help="speed of a comfort output, m/s or with unit")
    p.add_argument("--track", default="erri-low", help="track spectrum of a comfort output (erri-low)")


def _map_options(p) -> None:
    p.add_argument(
        "grid",
        nargs=8,
        metavar="P1 START STOP N P2 START STOP N",
        help="two parameters, each with the START, STOP (SI or with units) and number N of its values",
    )
    _add_method_options(p, 2.0)


def _calibrate_options(p) -> None:
    p.add_argument("parameter", help="the parameter to adjust, e.g. kox")
    p.add_argument("--target", type=speed, required=True, help="target critical speed, m/s or with unit")
    p.add_argument("--bounds", nargs=2, metavar=("LO", "HI"), help="search bounds, SI or with units")


COMMANDS = (
    Command("study", _cmd_study, _study_options, out="out/study"),
    Command(
        "map",
        _cmd_map,
        _map_options,
        out="out/map",
        force_help=f"allow more than {MAP_LIMIT} designs, and overwrite same-named files railhunt did not write",
        usage="railhunt map [-h] [options] P1 START STOP N P2 START STOP N",  # argparse would repeat nargs=8 x8
    ),
    Command("calibrate", _cmd_calibrate, _calibrate_options),
)
