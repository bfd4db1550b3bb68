"""The bench's split of a run's time into its pieces (bench/bifurcation.py:phases), from timed progress lines."""

import importlib.util
from pathlib import Path

import pytest

spec = importlib.util.spec_from_file_location(
    "bench_bifurcation", Path(__file__).parents[1] / "bench" / "bifurcation.py"
)
bifurcation = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bifurcation)

PATH = [
    (1.0, "railhunt: note: S1002: e_left computed"),
    (20.0, "railhunt: path: hopf branch, 30.405 m/s, 0.061 mm, stable (1 orbits, 16.2 s)"),
    (25.0, "railhunt: path: hopf branch, 30.229 m/s, 0.024 mm, stable (16 orbits, 33.0 s)"),
    (30.0, "railhunt: hunting walk: from 40.000 m/s down"),
    (45.0, "railhunt: hunting walk: 40.000 m/s, hunting, 4.584 mm"),
    (60.0, "railhunt: hunting walk: 37.500 m/s, hunting, 2.548 mm"),
    (62.0, "railhunt: hunting walk: 35.000 m/s, lost, 0.102 mm"),
    (70.0, "railhunt: hunting walk: 36.250 m/s, hunting, 0.148 mm"),
    (75.0, "railhunt: hunting walk: 35.625 m/s, lost, 0.133 mm"),
]


def test_the_path_following_time_is_split_at_the_walk_and_its_first_loss():
    p = bifurcation.phases("path", PATH, 90.0)
    assert p == {
        "start": 30.0,
        "walk_coarse": 32.0,
        "walk_coarse_runs": 3,
        "walk_loss": 13.0,
        "walk_loss_runs": 2,
        "end": 15.0,
    }
    assert p["start"] + p["walk_coarse"] + p["walk_loss"] + p["end"] == pytest.approx(90.0)


def test_a_path_without_a_walk_is_all_start():
    p = bifurcation.phases("path", PATH[:3], 40.0)
    assert p["start"] == 40.0 and p["walk_coarse"] is None


def test_the_continuation_time_is_split_at_its_last_coarse_speed():
    lines = [(8.0, "railhunt: continuation: speed 1 of 13"), (17.5, "railhunt: continuation: speed 2 of 13")]
    assert bifurcation.phases("continuation", lines, 50.0) == {"coarse": 17.5, "coarse_runs": 2, "loss": 32.5}


def test_without_the_walks_first_line_its_start_is_the_branchs_last_point():
    lines = [line for line in PATH if " from " not in line[1]]
    assert bifurcation.phases("path", lines, 90.0)["start"] == 25.0
