"""SIGINT and SIGTERM on a running study: status 130 / 143, one line, no process left, nothing half-written."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import psutil
import pytest

# exact searches without continuation: long enough (about half a minute at 15 ms each on 2 cores) for a
# signal to land mid-study
STUDY = ["study", "kox", "--range", "100kN/m", "900kN/m", "4000", "--method", "exact", "--no-continuation"]


def _wait_for_children(proc: psutil.Process, n: int, settle: float, timeout: float = 90.0) -> list[psutil.Process]:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        kids = proc.children(recursive=True)
        if len(kids) >= n:
            time.sleep(settle)  # let the workers take their first tasks
            return proc.children(recursive=True)
        time.sleep(0.2)
    pytest.fail(f"the study did not start {n} worker processes in {timeout:g} s")


@pytest.mark.slow
@pytest.mark.parametrize(
    ("sig", "status", "word", "run"),
    [
        (signal.SIGINT, 130, "interrupted (SIGINT)", []),  # the process pool over all cores
        (signal.SIGTERM, 143, "terminated (SIGTERM)", ["--workers", "2"]),  # a local Dask cluster
        (signal.SIGINT, 130, "interrupted (SIGINT)", ["--workers", "2"]),
        (signal.SIGTERM, 143, "terminated (SIGTERM)", []),
    ],
)
def test_a_signal_stops_the_study_and_every_process_it_started(tmp_path, sig, status, word, run):
    if (os.cpu_count() or 1) < 2 and not run:
        pytest.skip("one core: the study runs in-process, no pool to stop")
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "railhunt.cli", *STUDY, *run, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    try:
        kids = _wait_for_children(psutil.Process(proc.pid), 2, settle=5.0 if run else 1.0)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == status, err
    lines = err.strip().splitlines()
    assert f"railhunt: {word}: no output was written" in lines, err
    assert all(line.startswith("railhunt: ") for line in lines), err  # no traceback, no Dask log
    gone, alive = psutil.wait_procs(kids, timeout=15)
    assert not alive, f"processes the study started are still running: {alive}"
    assert not out.exists()  # the study writes its folder at the end: nothing half-written
