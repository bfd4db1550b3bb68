"""The guide teaches: every page has Python that runs and prints what the page says, and typeset math.

Each ```` ```python ```` block of a page runs, in order, in one namespace per page and in a fresh folder;
a ```` ```text ```` block right after it is what the block prints, compared line by line, and a line
``print(...)  # text`` prints that text.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parent.parent / "docs"
GUIDE = sorted((DOCS / "guide").glob("*.md"))
PAGES = [DOCS / "index.md", *GUIDE]  # run here; the tutorial's blocks need its commands first: tutorial_test.py
BLOCK = re.compile(r"```(python|text)\n(.*?)```", flags=re.S)
# inline $...$ (not $$), or a display $$...$$ block, or a {math} role/directive
MATH = re.compile(r"(?<![$\\])\$(?!\$)[^$\n]+\$(?!\$)|\$\$.+?\$\$|\{math\}", flags=re.S)


def _prose(text: str) -> str:
    """The page without its code blocks (math inside code is not math)."""
    return re.sub(r"```.*?```", "", text, flags=re.S)


def _blocks(text: str) -> list[tuple[str, str | None]]:
    """(code, expected output or None) for each Python block, in order."""
    found = list(BLOCK.finditer(text))
    out = []
    for k, m in enumerate(found):
        if m.group(1) != "python":
            continue
        expected = None
        if k + 1 < len(found) and found[k + 1].group(1) == "text":
            between = text[m.end() : found[k + 1].start()]
            if not between.strip():
                expected = found[k + 1].group(2)
        out.append((m.group(2), expected))
    return out


@pytest.mark.parametrize("page", [*PAGES, DOCS / "tutorial.md"], ids=lambda p: p.name)
def test_each_page_has_python_and_typeset_math(page):
    text = page.read_text(encoding="utf-8")
    assert _blocks(text), f"{page.name}: no ```python block"
    assert MATH.search(_prose(text)), f"{page.name}: no typeset math ($...$, $$...$$ or {{math}})"
    assert "README's section" not in text and "README's" not in text, f"{page.name}: points to the README"


def _numbers_equal(got: str, expected: str) -> bool:
    return got.rstrip().splitlines() == expected.rstrip().splitlines()


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_each_pages_python_runs_and_prints_what_the_page_shows(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    namespace: dict = {"__name__": "__guide__"}
    for k, (code, expected) in enumerate(_blocks(page.read_text(encoding="utf-8"))):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(code, f"{page.name}, block {k + 1}", "exec"), namespace)
        printed = out.getvalue().splitlines()
        for said in re.finditer(r"^print\(.*\)\s+#\s*(.+)$", code, flags=re.M):  # print(...)  # what it prints
            assert said.group(1).strip() in printed, f"{page.name}, block {k + 1}: {said.group(1)!r} not printed"
        if expected is not None:
            assert _numbers_equal(out.getvalue(), expected), (
                f"{page.name}, block {k + 1} printed:\n{out.getvalue()}\nthe page shows:\n{expected}"
            )


@pytest.mark.long  # a minute or more alone: outside the 5-minute suite, in make test-long
def test_own_vehicle_page_runs_from_derive_to_the_nonlinear_critical_speed(tmp_path):
    """Issue 22/26: a vehicle written from scratch, with its own contact table, through every command."""
    import shlex
    import subprocess
    import sys

    page = (DOCS / "guide" / "own_vehicle.md").read_text(encoding="utf-8")
    assert "derivation.models.parts" not in page.split("## The model file", 1)[1].split("```", 2)[1]
    model = re.search(r"Save this as `wagon.py`:\n\n```python\n(.*?)```", page, flags=re.S).group(1)
    assert "parts" not in model and "coach17" not in model  # its own geometry, not coach17's parts
    (tmp_path / "wagon.py").write_text(model, encoding="utf-8")
    table_script = _blocks(page)[1][0]
    subprocess.run([sys.executable, "-c", table_script], cwd=tmp_path, check=True, timeout=60)
    commands = [line for block in re.findall(r"```sh\n(.*?)```", page, flags=re.S) for line in block.splitlines()]
    assert len(commands) == 5
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    outputs = []
    for line in commands:
        argv = shlex.split(line)
        run = subprocess.run(
            [sys.executable, "-m", "railhunt", *argv[1:]], cwd=tmp_path, capture_output=True, text=True, env=env,
            timeout=600,
        )  # fmt: skip
        assert run.returncode == 0, f"{line}\n{run.stderr}"
        outputs.append(run.stdout)
    linear = float(re.search(r"linear critical speed\s+([\d.]+) m/s", outputs[1]).group(1))
    from_table = float(re.search(r"linear critical speed\s+([\d.]+) m/s", outputs[2]).group(1))
    assert f"{linear:.2f}" == "25.78" and from_table == pytest.approx(linear, abs=1e-3)  # the table's tread: 0.10
    assert "27.842 m/s" in page and "27.842 m/s" in outputs[3] and "supercritical" in outputs[3]
    path = float(re.search(r"nonlinear critical speed \(path\): ([\d.]+) m/s", outputs[3]).group(1))
    # the definition: the lowest speed with sustained hunting, the stepped simulations' below the periodic orbits
    assert "27.84 m/s" in page and "lowest stable periodic orbit: 27.84" in outputs[3]
    assert "27.50 m/s" in page and f"{path:.2f}" == "27.50" and "(quasi-periodic)" in outputs[3]
    stepped = float(re.search(r"nonlinear critical speed \(\w+\): ([\d.]+) m/s", outputs[4]).group(1))
    # the stepped continuation's hold check reads the slow decay just above 27.50 m/s as lost (see the page)
    assert "28.28 m/s" in page and f"{stepped:.2f}" == "28.28"
    assert path < stepped and path < 27.842  # the walk's hunting persists below the Hopf point
