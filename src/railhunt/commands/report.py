"""The report command: the reproduction report."""

from __future__ import annotations

from pathlib import Path

from railhunt.commands.command import Command
from railhunt.commands.common import model_and_parameters

__all__ = ["COMMANDS"]


def _rebuild_argv(args) -> list[str]:
    """The arguments that rebuild this report: model, preset, parameter file, overrides, payload, folder."""
    argv = ["report", "--model", str(args.model)]
    if getattr(args, "preset", None):
        argv += ["--preset", str(args.preset)]
    if getattr(args, "params", None):
        argv += ["--params", str(args.params)]
    argv += [f"--set={a}" for a in args.overrides]
    if getattr(args, "payload", 0.0):
        argv += ["--payload", f"{args.payload:.10g}kg"]
    argv += ["--out", str(args.out)] + (["--quick"] if args.quick else [])
    return argv + (["--nonlinear", args.nonlinear] if args.nonlinear else [])


def _cmd_report(args) -> int:
    """the reproduction report: every claim of the paper beside the model"""
    from railhunt.reproduction.report import build_report, command_line

    model, params = model_and_parameters(args)
    report = build_report(
        model, params, args.out, quick=args.quick, nonlinear=args.nonlinear, command=command_line(_rebuild_argv(args))
    )
    print(f"report: {report.html}")
    print(f"        {report.markdown} (figures in {Path(args.out) / 'figures'})")
    counts = {v: sum(c.verdict == v for c in report.claims) for v in ("agrees", "differs", "cannot be checked")}
    print(f"{len(report.claims)} claims: " + ", ".join(f"{n} {v}" for v, n in counts.items()))
    for c in report.claims:
        if c.id in ("sec5", "figs5-12", "fig17", "fig18a", "fig20", "sec5-loaded"):
            print(f"  {c.id:<12} paper {c.paper:<14} railhunt {c.railhunt:<40} {c.verdict}")
    return 0


def _report_options(p) -> None:
    p.add_argument("--quick", action="store_true", help="coarser grids and shorter runs, no nonlinear hunting (tests)")
    p.add_argument(
        "--nonlinear",
        choices=("full", "fast", "off"),
        default=None,
        help="nonlinear hunting: both contacts' continuations (full, the default without --quick), all but the "
        "S1002/60E1 continuation (fast), or none (off, the default with --quick)",
    )


COMMANDS = (
    Command(
        "report",
        _cmd_report,
        _report_options,
        out="out/report",
        json=None,
    ),
)
