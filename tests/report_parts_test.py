"""The report's parts without building a report: the rebuild command, provenance, templates."""

from __future__ import annotations

import shlex

from railhunt.cli import build_parser
from railhunt.commands.report import _rebuild_argv
from railhunt.model.load import load_model, provenance
from railhunt.reproduction.render_markdown import render_markdown
from railhunt.reproduction.report import command_line


def test_the_rebuild_command_carries_every_model_option():
    """The provenance's command parses back to the same model, preset, file, overrides, payload and folder."""
    argv = ["report", "--model", "coach17", "--preset", "table1", "--params", "p.toml", "--set", "kox=2.56 MN/m"]
    argv += ["--payload", "6.4t", "--out", "out/r", "--quick", "--nonlinear", "fast"]
    args = build_parser().parse_args(argv)
    again = build_parser().parse_args(shlex.split(command_line(_rebuild_argv(args)))[1:])
    for name in ("model", "preset", "params", "overrides", "payload", "out", "quick", "nonlinear"):
        assert getattr(again, name) == getattr(args, name), name
    assert again.payload == 6400.0


def test_provenance_reads_the_module_not_a_line_number(tmp_path):
    """A module whose header lines come in another order still gives its generator."""
    import importlib.util

    lines = open(load_model("wheelset").module.__file__, encoding="utf-8").read().splitlines()
    count = next(i for i, ln in enumerate(lines) if not ln.startswith("#"))
    header = lines[:count]
    tools = next(h for h in header if "sympy" in h)
    path = tmp_path / "wheelset_copy.py"
    path.write_text("\n".join([tools, *[h for h in header if h != tools], *lines[count:]]) + "\n", encoding="utf-8")
    spec = importlib.util.spec_from_file_location("wheelset_copy", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if hasattr(module, "GENERATOR"):  # a module from before GENERATOR existed: only the header says it
        del module.GENERATOR
    assert provenance(module)["generator"] == tools.lstrip("# ")


def test_markdown_template_renders_a_table_row_per_claim():
    class Mode:
        name, frequency_hz = "bogies hunting, in phase", 2.46

    class Crit:
        speed, mode = 24.18, Mode()

    class M:
        name = "coach17"

    context = {
        "model": M(),
        "version": "0",
        "paper": "the paper",
        "paper_speed": 63.7,
        "crit": Crit(),
        "claim_header": ["id", "verdict"],
        "claims": [("a", "agrees"), ("b|c", "differs")],
        "calibrations": [],
        "choices": [],
        "ws_speed": 63.87,
        "ws_off_percent": 0.3,
        "sections": [],
        "equations": [("y", ["m y''"])],
        "errata": None,
        "figures": {},
        "provenance": [("rebuild with", "railhunt report")],
    }
    md = render_markdown(context)
    assert "| a | agrees |" in md and "| b/c | differs |" in md  # a | in a cell cannot break the table
    assert "railhunt 24.18 m/s (87.0 km/h)" in md and "$$m y''$$" in md


def test_equations_from_the_exported_constant_or_the_latex():
    """EQUATIONS_LATEX as (name, lines) pairs, as a mapping, or absent (then parsed from the .tex)."""
    from types import SimpleNamespace

    from railhunt.model.load import equations_latex

    model = load_model("wheelset")
    parsed = equations_latex(model)
    assert [name for name, _ in parsed] and all(lines for _, lines in parsed)
    pairs = tuple((name, tuple(lines)) for name, lines in parsed)
    for exported in (pairs, dict(pairs)):
        fake = SimpleNamespace(module=SimpleNamespace(EQUATIONS_LATEX=exported), coordinates=model.coordinates)
        assert equations_latex(fake) == parsed
    triples = (("y", ("m y''", "+ k y"), "0"),)
    fake = SimpleNamespace(module=SimpleNamespace(EQUATIONS_LATEX=triples), coordinates=("y",))
    assert equations_latex(fake) == [("y", ["m y''", "+ k y = 0"])]


def test_provenance_prefers_the_exported_generator_and_reads_the_body_hash(tmp_path):
    import importlib.util

    text = open(load_model("wheelset").module.__file__, encoding="utf-8").read()
    path = tmp_path / "ws.py"
    path.write_text("# body sha256: " + "ab" * 32 + "\n" + text + '\nGENERATOR = "railhunt derivation: x"\n')
    spec = importlib.util.spec_from_file_location("ws", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    info = provenance(module)
    assert info["generator"] == "railhunt derivation: x" and info["body_sha256"] == "ab" * 32
