"""Time the bifurcation diagram by path following against the brute-force methods (issue 23, item 6).

    .venv/bin/python bench/bifurcation.py                     # coach17 on S1002/60E1, Shen-Hedrick-Elkins
    .venv/bin/python bench/bifurcation.py --contact conical --law linear she polach --methods path ramp continuation

Each case runs the command a user runs, in a subprocess, with its defaults unless given here:
``railhunt nonlinear bifurcation --json`` for the path following (the diagram alone: from the Hopf
point and from the cycle simulated at --vmax, folds to 1e-3 m/s, stable and unstable branches) and
``railhunt nonlinear critical-speed --method continuation|ramp --json`` for the brute-force
methods (the stepped continuation finds stable cycles only), each with one BLAS thread. It reports
the wall time, the Hopf speed and criticality, the folds, the nonlinear critical speed (with its kind
and amplitude), the small cycle beside it (the branch from the Hopf point where it is apart from the
hunting) and which branches the path found.
``--rate`` is the ramp's deceleration (0.05 m/s^2, the issue's cross-check).

``make bench`` calls :func:`bench_rows` (path and continuation on S1002/60E1, a few minutes), which
prints them as rows of the bench table, in seconds and in units of one eigen-decomposition of A(v).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

#: Both methods run with one BLAS thread (the bench's condition, whatever the caller's environment).
ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def run(contact: str, law: str, method: str, rate: float, extra: list[str]) -> dict:
    """One run of the command; its wall time (s) and what it found (m/s, m)."""
    named = [] if contact == "conical" else ["--wheel", contact.split("/")[0], "--rail", contact.split("/")[1]]
    with tempfile.TemporaryDirectory() as out:
        if method == "path":
            cmd = [sys.executable, "-m", "railhunt", "nonlinear", "bifurcation", "--out", f"{out}/diagram"]
            cmd += ["--no-figures"]
        else:
            cmd = [sys.executable, "-m", "railhunt", "nonlinear", "critical-speed", "--method", method]
            cmd += ["--rate", str(rate)]
        cmd += [*named, "--creep", law, "--json", *extra]
        env = {**os.environ, **ONE_THREAD}
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
        dt = time.perf_counter() - t0
    if p.returncode:
        return {"contact": contact, "law": law, "method": method, "seconds": dt, "error": p.stderr.strip()[-300:]}
    d = json.loads(p.stdout)
    found = sorted({b["branch"] for b in d.get("branches", []) if b["branch"] != "centred"})
    return {
        "contact": contact,
        "law": law,
        "method": method,
        "seconds": round(dt, 1),
        "hopf": d.get("linear_critical_speed"),
        "criticality": d.get("hopf_criticality"),
        "folds": d.get("folds"),
        "critical": d.get("nonlinear_critical_speed"),
        "amplitude": d.get("critical_amplitude"),
        "kind": d.get("critical_kind"),
        "neimark_sacker": d.get("neimark_sacker"),
        "small_cycle": d.get("small_cycle_speed"),
        "small_cycle_amplitude": d.get("small_cycle_amplitude"),
        "branches": found,
        "note": d.get("settings", {}).get("note"),
    }


def bench_rows(t_eig: float, contact: str = "S1002/60E1", law: str = "she") -> list[dict]:
    """The rows of ``make bench``: the diagram by path following beside today's stepped continuation.

    Parameters
    ----------
    t_eig : float
        One eigen-decomposition of coach17's A(v), s (the bench's unit).
    contact, law : str
        The contact and creep law (coach17 on S1002/60E1 with Shen-Hedrick-Elkins by default).

    Returns
    -------
    list of dict
        The runs (see :func:`run`).
    """
    print(f"\nbifurcation diagram: coach17, {contact}, {law} creep, command defaults (issue 23, item 6)")
    rows = []
    for method, what in (("path", "path following (bifurcation)"), ("continuation", "stepped continuation")):
        r = run(contact, law, method, 0.05, [])
        rows.append(r)
        if "error" in r:
            print(f"  {what:<48} failed: {r['error']}")
            continue
        crit = f"{r['critical']:.3f} m/s" if r["critical"] else "none"
        if method == "path" and r.get("kind"):
            crit += f" ({r['kind']}, {1e3 * r['amplitude']:.2f} mm)"
        if method == "path" and r.get("small_cycle"):
            crit += f", small cycle {r['small_cycle']:.3f} m/s ({1e3 * r['small_cycle_amplitude']:.3f} mm)"
        found = f", branches {'+'.join(r['branches']) or 'none'}" if method == "path" else ""
        folds = f", folds {', '.join(f'{v:.3f}' for v in r['folds'] or []) or 'none'}" if method == "path" else ""
        print(f"  {what:<48} {r['seconds']:8.1f} s   {r['seconds'] / t_eig:10.3g} x eig  critical {crit}{folds}{found}")
    if all("error" not in r for r in rows):
        path, cont = rows
        print(f"  path / continuation: {path['seconds'] / cont['seconds']:.2f} of the time")
        if path.get("note"):
            print(f"  path's note: {path['note'].split('; ')[0]}")
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--contact", nargs="+", default=["S1002/60E1"])
    ap.add_argument("--law", nargs="+", default=["she"])
    ap.add_argument("--methods", nargs="+", default=["path", "continuation"])
    ap.add_argument("--rate", type=float, default=0.05)
    ap.add_argument("extra", nargs="*", help="further options of the command (after --)")
    a = ap.parse_args()
    for contact in a.contact:
        for law in a.law:
            for method in a.methods:
                print(json.dumps(run(contact, law, method, a.rate, a.extra)), flush=True)


if __name__ == "__main__":
    main()
