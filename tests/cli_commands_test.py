"""What the subcommands share (commands/command.py, commands/common.py): options, JSON, the files written."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from railhunt.cli import build_parser, main
from railhunt.commands.common import files_in, print_json, print_written


def _strict(text: str):
    def refuse(name):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_print_json_writes_valid_json_with_the_notes(capsys, monkeypatch):
    monkeypatch.setattr("railhunt.io.output.current_notes", lambda: ["model edited"])
    print_json({"v": float("nan"), "f": np.float64(2.5), "k": (1, 2), "notes": ["own"]}, indent=2)
    data = _strict(capsys.readouterr().out)
    assert data == {"v": None, "f": 2.5, "k": [1, 2], "notes": ["own", "model edited"]}
    print_json([{"x": math.inf}])  # a list is wrapped so that the notes have a place
    assert _strict(capsys.readouterr().out) == {"notes": ["model edited"], "results": [{"x": None}]}


def test_files_in_names_the_staged_files_where_they_end_up(tmp_path, capsys):
    from railhunt.io.output import output_folder

    out = tmp_path / "out"
    with output_folder(out) as staging:
        (staging / "b.json").write_text("{}")
        (staging / "a.csv").write_text("x\n")
        names = files_in(out, staging)
        assert not (out / "a.csv").exists()  # not there before the folder is complete
    assert names == [out / "a.csv", out / "b.json"] and all(p.is_file() for p in names)
    print_written(names)
    print_written([])
    assert capsys.readouterr().out == f"wrote {out / 'a.csv'}, {out / 'b.json'}\n"


def _subparsers(parser):
    return parser._subparsers._group_actions[0].choices


def test_json_is_the_last_option_and_the_model_options_the_first():
    for name, p in _subparsers(build_parser()).items():
        if name == "nonlinear":
            parsers = list(_subparsers(p).values())
        else:
            parsers = [p]
        for q in parsers:
            flags = [a.option_strings[0] for a in q._actions if a.option_strings and a.option_strings[0] != "-h"]
            if "--json" in flags:
                assert flags[-1] == "--json", (q.prog, flags)
            if "--preset" in flags:
                assert flags[:2] == ["--model", "--preset"], (q.prog, flags)


def test_map_usage_names_its_grid_once(capsys):
    with pytest.raises(SystemExit):
        main(["map", "--help"])
    usage = capsys.readouterr().out.split("\n\n")[0]
    assert usage == "usage: railhunt map [-h] [options] P1 START STOP N P2 START STOP N"


@pytest.mark.parametrize("command", [["simulate"], ["nonlinear", "simulate"]])
def test_both_simulate_commands_refuse_a_negative_seed_in_one_line(capsys, command):
    with pytest.raises(SystemExit) as exc:
        main([*command, "--speed", "30", "--seed", "-1"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "--seed: seed must be at least 0, got -1" in err and len(err.splitlines()) == 1


def test_the_parser_main_builds_for_one_command_parses_it_as_the_full_parser_does():
    full = _subparsers(build_parser())
    for name in full:
        alone = _subparsers(build_parser(name))
        assert alone[name].format_help() == full[name].format_help(), name
        others = [n for n in alone if n != name]
        assert all(len(alone[n]._actions) == 1 for n in others)  # listed, with -h only
    argv = ["critical-speed", "--vmax", "200km/h", "--set", "kox=2MN/m", "--json"]
    assert vars(build_parser("critical-speed").parse_args(argv)) == vars(build_parser().parse_args(argv))
