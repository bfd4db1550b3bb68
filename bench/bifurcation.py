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
        with open(f"{out}/stdout.json", "w+") as stdout:
            t0 = time.perf_counter()
            p = subprocess.Popen(cmd, stdout=stdout, stderr=subprocess.PIPE, text=True, env=env)
            lines = [(time.perf_counter() - t0, line.rstrip("\n")) for line in p.stderr]  # as they arrive
            code = p.wait()
            dt = time.perf_counter() - t0
            stdout.seek(0)
            text = stdout.read()
    if code:
        error = "\n".join(line for _, line in lines).strip()[-300:]
        return {"contact": contact, "law": law, "method": method, "seconds": dt, "error": error}
    d = json.loads(text)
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
        "phases": phases(method, lines, dt),
    }


def phases(method: str, lines: list[tuple[float, str]], total: float) -> dict:
    """Where a run's time went, from the times (s from the start) at which its progress lines arrived on stderr.

    Each line ends a piece of work: a point of a branch (``path: ... branch``), a constant-speed run of the
    hunting walk (``hunting walk:``), a coarse speed of the stepped continuation (``continuation: speed k``).
    For the path following: ``start`` (start-up, the Hopf point, the motion simulated at ``--vmax`` and the branch
    from the Hopf point, up to the walk's line ``hunting walk: from``), ``walk_coarse`` (its steps down to the first
    loss, ``walk_coarse_runs`` runs), ``walk_loss`` (the bisection and the last loss tried again, ``walk_loss_runs``
    runs) and ``end`` (the section at the lowest speed, the branch started there, the output). For the stepped
    continuation: ``coarse`` (``coarse_runs`` speeds) and ``loss`` (the holds and the bisection). Seconds; None
    where there is no such piece.
    """
    if method == "continuation":
        coarse = [t for t, line in lines if "continuation: speed" in line]
        end = coarse[-1] if coarse else 0.0
        return {"coarse": round(end, 1), "coarse_runs": len(coarse), "loss": round(total - end, 1)}
    if method != "path":
        return {}
    walk = [(k, t, line) for k, (t, line) in enumerate(lines) if "hunting walk:" in line and " from " not in line]
    if not walk:
        return {"start": round(total, 1), "walk_coarse": None, "walk_loss": None, "end": None}
    begun = [t for t, line in lines if line.startswith("railhunt: hunting walk: from ")]
    start = (
        begun[0] if begun else max((t for t, line in lines[: walk[0][0]] if "railhunt: path: " in line), default=0.0)
    )
    lost = next((i for i, (_, _, line) in enumerate(walk) if ", lost," in line), len(walk) - 1)
    coarse_end, last = walk[lost][1], walk[-1][1]
    return {
        "start": round(start, 1),
        "walk_coarse": round(coarse_end - start, 1),
        "walk_coarse_runs": lost + 1,
        "walk_loss": round(last - coarse_end, 1),
        "walk_loss_runs": len(walk) - lost - 1,
        "end": round(total - last, 1),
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
        a, b = path["phases"], cont["phases"]
        if a.get("walk_coarse") is not None:
            print(
                f"  path's time: start {a['start']:.1f} s (Hopf point, motion at --vmax, branch from the Hopf point), "
                f"walk {a['walk_coarse']:.1f} s down to its first loss ({a['walk_coarse_runs']} runs) and "
                f"{a['walk_loss']:.1f} s at its loss ({a['walk_loss_runs']} runs), end {a['end']:.1f} s"
            )
        print(
            f"  continuation's time: {b['coarse']:.1f} s down to its first loss ({b['coarse_runs']} speeds), "
            f"{b['loss']:.1f} s at its loss (holds and bisection)"
        )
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
