"""The ``railhunt`` command line.

Exit status: 0 on success, 2 for bad input (one line ``railhunt: error: ...``), 1 for an internal
error (one line; ``RAILHUNT_DEBUG=1`` shows the traceback), 130 after SIGINT and 143 after SIGTERM
(one line saying what was written before the signal; nothing is left half-written).
"""

from __future__ import annotations

import argparse
import errno
import importlib
import os
import signal
import sys
import warnings
from collections.abc import Sequence

import railhunt.commands
from railhunt.errors import RailhuntError

__all__ = ["main", "run", "build_parser", "command_groups", "Terminated"]


class Terminated(BaseException):
    """Raised in the main thread when the process receives SIGTERM (like KeyboardInterrupt for SIGINT)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (and the way to the help), exit status 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} -h)\n")


#: The order in which groups of subcommands are listed by ``railhunt --help``; groups not named here follow.
GROUP_ORDER = ("stability", "response", "comfort", "contact", "nonlinear", "studies", "report", "models")


def command_groups() -> list:
    """The modules of :mod:`railhunt.commands` that define subcommands, in :data:`GROUP_ORDER`.

    Returns
    -------
    list of module
        Each has ``COMMANDS``, a tuple of :class:`~railhunt.commands.command.Command`; a new module in
        ``commands/`` is picked up without editing this file.
    """
    # the files themselves, not pkgutil.iter_modules: it imports inspect, which railhunt --help does not need
    found = {f.removesuffix(".py") for d in railhunt.commands.__path__ for f in os.listdir(d) if f.endswith(".py")}
    names = sorted(
        found - {"__init__", "common", "command"},
        key=lambda n: (GROUP_ORDER.index(n) if n in GROUP_ORDER else len(GROUP_ORDER), n),
    )
    modules = [importlib.import_module(f"railhunt.commands.{n}") for n in names]
    return [m for m in modules if hasattr(m, "COMMANDS")]


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The ``railhunt`` argument parser with the subcommands of every command group.

    Parameters
    ----------
    command : str, optional
        Give only this subcommand its options (the others are listed with their help, which is all
        ``railhunt --help`` shows); by default every subcommand has its options.

    Returns
    -------
    argparse.ArgumentParser
        The parser; each subcommand sets ``func``, the function that runs it on the parsed arguments.
    """
    parser = _Parser(
        prog="railhunt", description="Lateral (hunting) dynamics of railway vehicles: critical speed, modes, equations."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for group in command_groups():
        for c in group.COMMANDS:
            c.add_to(sub, options=command is None or c.name == command)
    return parser


def _on_sigterm(signum, frame):
    raise Terminated()


def _what_was_left() -> str:
    from railhunt.io.output import written_folders

    done = written_folders()
    if not done:
        return "no output was written"
    folders = ", ".join(f"{path} ({n} files)" for path, n in done)
    return f"complete before the signal: {folders}; nothing is half-written"


def _signal_behind(exc: BaseException) -> BaseException | None:
    """The KeyboardInterrupt or :class:`Terminated` that ``exc`` was raised from, if any.

    A signal that arrives while compiled code runs (Numba's dispatcher, in the nonlinear kernel) has its
    handler's exception raised there, and the dispatcher reports it as a ``SystemError`` ("returned a result
    with an exception set") whose cause is that exception. It is the signal all the same.
    """
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, (KeyboardInterrupt, Terminated)):
            return exc
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return None


def _stopped(signal_exc: BaseException) -> int:
    """One line for SIGINT (status 130) or SIGTERM (status 143), saying what was written before it."""
    if isinstance(signal_exc, Terminated):
        print(f"railhunt: terminated (SIGTERM): {_what_was_left()}", file=sys.stderr)
        return 143
    print(f"railhunt: interrupted (SIGINT): {_what_was_left()}", file=sys.stderr)
    return 130


def _internal_error(exc: BaseException) -> int:
    if os.environ.get("RAILHUNT_DEBUG"):
        import traceback

        traceback.print_exception(exc)
    where = ""
    tb = exc.__traceback__
    while tb is not None and tb.tb_next is not None:
        tb = tb.tb_next
    if tb is not None:
        where = f" (at {os.path.basename(tb.tb_frame.f_code.co_filename)}:{tb.tb_lineno})"
    text = str(exc).splitlines()[0] if str(exc) else ""
    print(
        f"railhunt: internal error: {type(exc).__name__}: {text}{where}; "
        "rerun with RAILHUNT_DEBUG=1 for the traceback and report it",
        file=sys.stderr,
    )
    return 1


#: The errors of the environment (not of railhunt): reported as one line with exit status 2.
_ENVIRONMENT = {
    errno.ENOSPC, errno.EDQUOT, errno.ENAMETOOLONG, errno.EACCES, errno.EPERM, errno.EROFS, errno.EMFILE,
    errno.ENFILE, errno.EIO, errno.ENOENT, errno.ENOTDIR, errno.EISDIR, errno.EEXIST, errno.EXDEV, errno.ENOMEM,
}  # fmt: skip


def _environment_error(exc: OSError) -> str:
    """One line for an error of the environment (disk full, name too long, permission), naming the file."""
    where = str(exc.filename) if exc.filename is not None else ""
    if len(where) > 80:
        where = where[:60] + "..." + where[-12:]
    reason = exc.strerror or (str(exc).splitlines() or [type(exc).__name__])[0]
    return (f"{where!r}: {reason}" if where else reason) + " (nothing was left half-written)"


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"railhunt: warning: {str(message).splitlines()[0] if str(message) else category.__name__}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; errors about the input print one line and exit with status 2.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after ``railhunt`` (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: the command's (0 on success), 2 for bad input (a RailhuntError), 1 for an internal
        error, 130 on SIGINT, 143 on SIGTERM. argparse's usage errors raise ``SystemExit(2)`` instead.
    """
    with warnings.catch_warnings():
        warnings.showwarning = _one_line_warning
        return _main(argv)


def _main(argv: Sequence[str] | None) -> int:
    previous = None
    try:
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:  # not the main thread (e.g. called from a worker thread): leave signals alone
        pass
    try:
        argv = sys.argv[1:] if argv is None else list(argv)
        parser = build_parser(argv[0] if argv else "")  # only the subcommand that runs gets its options
        args = parser.parse_args(argv)
        import numpy as np  # after parsing: ``--help`` and usage errors import no NumPy

        from railhunt.commands.common import check_options, reserve_output
        from railhunt.io.output import new_run, overwrite_allowed

        new_run()  # the notes of an earlier call of main() in this process are not this run's

        np.seterr(all="ignore")
        check_options(args)  # physical ranges and bounded work, before anything is computed or allocated
        with overwrite_allowed(bool(getattr(args, "force", False))):
            reserve_output(args)  # a clash, an unwritable folder, another run: refused now, not after the work
            return args.func(args)
    except RailhuntError as exc:
        print(f"railhunt: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into head and the like
        sys.stderr.close()
        return 0
    except (KeyboardInterrupt, Terminated) as exc:
        return _stopped(exc)
    except SystemExit:
        raise
    except MemoryError:
        print(
            "railhunt: error: out of memory: the options ask for more work than this machine holds "
            "(choose a coarser grid or a shorter run)",
            file=sys.stderr,
        )
        return 2
    except OSError as exc:  # the environment: a full disk, a name too long, no permission
        if exc.errno not in _ENVIRONMENT and not isinstance(exc, ConnectionError):
            return _internal_error(exc)
        print(f"railhunt: error: {_environment_error(exc)}", file=sys.stderr)
        return 2
    except Exception as exc:  # the last resort: never a traceback
        stop = _signal_behind(exc)  # a signal that compiled code wrapped in a SystemError
        return _stopped(stop) if stop is not None else _internal_error(exc)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        if "railhunt.io.output" in sys.modules:
            sys.modules["railhunt.io.output"].release_locks()


def run() -> None:
    """The ``railhunt`` script: :func:`main`, then exit with its status.

    After an interruption (status 130 or 143) the process ends without the interpreter's exit hooks:
    a process pool whose workers were killed may otherwise print a traceback from its exit hook
    (CPython 3.11's ``concurrent.futures`` writes to its closed wake-up pipe), and nothing is left
    to write (``main`` has released its output folders by then).
    """
    status = main()
    if status in (130, 143):
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(status)
    sys.exit(status)


if __name__ == "__main__":
    run()
