"""Start-up of the command line: parsing and help import nothing heavy; ``import railhunt`` is lazy but complete."""

from __future__ import annotations

import subprocess
import sys

HEAVY = ("numpy", "scipy", "matplotlib", "pandas", "dask", "sympy", "jinja2")


def _run(code: str) -> str:
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def test_help_of_railhunt_and_of_every_subcommand_imports_nothing_heavy():
    code = (
        "import sys, contextlib, io\n"
        "from railhunt.cli import build_parser, main\n"
        "names = [a for a in build_parser()._subparsers._group_actions[0].choices]\n"
        "out = io.StringIO()\n"
        "for argv in [['--help'], *([n, '--help'] for n in names), ['nonlinear', 'simulate', '--help'],\n"
        "             ['nonlinear', 'critical-speed', '--help']]:\n"
        "    with contextlib.redirect_stdout(out):\n"
        "        try:\n"
        "            main(argv)\n"
        "        except SystemExit:\n"
        "            pass\n"
        f"print('HEAVY', sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r})))\n"
        "print('HELPS', out.getvalue().count('usage: railhunt'), len(names))\n"
    )
    lines = _run(code).splitlines()
    assert "HEAVY []" in lines, lines
    helps, commands = map(int, next(x for x in lines if x.startswith("HELPS")).split()[1:])
    assert commands >= 15 and helps == commands + 3  # every help was printed


def test_import_railhunt_loads_no_numpy_until_a_name_is_used():
    code = (
        "import sys, railhunt\n"
        "print('BEFORE', 'numpy' in sys.modules)\n"
        "from railhunt import *\n"
        "import railhunt.stability.critical as c, railhunt.model as m\n"
        "assert critical_speed is c.critical_speed and railhunt.Model is m.Model\n"
        "assert railhunt.stability is sys.modules['railhunt.stability']\n"
        "assert set(railhunt.__all__) <= set(dir(railhunt))\n"
        "try:\n"
        "    railhunt.no_such_name\n"
        "except AttributeError as exc:\n"
        "    print('MISSING', exc)\n"
    )
    out = _run(code)
    assert "BEFORE False" in out
    assert "MISSING module 'railhunt' has no attribute 'no_such_name'" in out


def test_the_cli_names_of_methods_and_the_map_limit_are_the_library_ones():
    from railhunt.commands.common import CRITICAL_SPEED_METHODS, MAP_LIMIT
    from railhunt.stability.critical import METHODS
    from railhunt.studies.study import MAP_LIMIT as LIBRARY_LIMIT

    assert CRITICAL_SPEED_METHODS == METHODS
    assert MAP_LIMIT == LIBRARY_LIMIT
    from railhunt.commands.nonlinear import INTEGRATORS
    from railhunt.nonlinear.simulate import METHODS as NONLINEAR_METHODS

    assert INTEGRATORS == NONLINEAR_METHODS


def test_critical_speed_without_contact_loads_no_figures_contact_workers_or_scipy():
    """coach17's symmetric axles give repeated eigenvalues at every step: the march's assignment is NumPy's."""
    code = (
        "import sys, contextlib, io\n"
        "from railhunt.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['critical-speed', '--model', 'coach17']) == 0\n"
        "loaded = [m for m in ('scipy', 'matplotlib', 'pandas', 'dask', 'railhunt.contact',\n"
        "                      'railhunt.studies.parallel',\n"
        "                      'railhunt.io.writers') if m in sys.modules]\n"
        "print('LOADED', loaded)\n"
    )
    assert "LOADED []" in _run(code)


def test_python_dash_m_railhunt_is_the_command_line():
    done = subprocess.run([sys.executable, "-m", "railhunt", "modes"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and done.stderr.startswith("railhunt modes: error: the following arguments")
