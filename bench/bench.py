"""railhunt benchmark: each timing beside the others, measured in one run, reported as ratios.

Run with ``make bench`` (``--quick``: the many-design row with 1000 designs, not 10 000, and no
bifurcation diagram; ``--vehicle``: the unit and the nonlinear vehicle's right-hand side and linearisation
alone, the docs page left as it is).
Timings are medians of repeated runs on this machine; ratios to one
eigen-decomposition of A(v) make them comparable across machines. A full run (not ``--quick``)
also writes what it printed between the markers of ``docs/guide/benchmarks.md``
(:func:`write_between_markers`), so the numbers the docs print come from ``make bench``.
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):  # one BLAS thread, as the goals say
    os.environ.setdefault(_name, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import railhunt  # noqa: E402

DOCS_PAGE = Path(__file__).resolve().parent.parent / "docs" / "guide" / "benchmarks.md"
BEGIN, END = "<!-- bench:begin -->", "<!-- bench:end -->"


class _Tee:
    """Standard output copied into a buffer, for the docs page."""

    def __init__(self, stream):
        self.stream, self.parts = stream, []

    def write(self, text):
        self.parts.append(text)
        return self.stream.write(text)

    def flush(self):
        self.stream.flush()


def write_between_markers(page: Path, text: str, when: str) -> None:
    """Replace what lies between the bench markers of ``page`` by ``text`` as a code block."""
    doc = page.read_text(encoding="utf-8")
    if BEGIN not in doc or END not in doc:
        raise SystemExit(f"bench: {page} has no {BEGIN} ... {END} markers")
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    block = f"{BEGIN}\n\nThe last `make bench` ({when}):\n\n```text\n{text.rstrip()}\n```\n\n{END}"
    page.write_text(head + block + tail, encoding="utf-8")


from railhunt.stability.modes import spectral_abscissa  # noqa: E402


def median_time(fn, repeat: int = 7, number: int = 1) -> float:
    """Median over ``repeat`` runs of the time of ``number`` calls of ``fn`` (seconds per call)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def row(label: str, seconds: float, unit_time: float, extra: str = "") -> None:
    print(f"  {label:<48} {seconds * 1e3:12.3f} ms   {seconds / unit_time:10.1f} x eig  {extra}")


def bench_derivation() -> None:
    from derivation.generate import generate_all

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        generate_all(Path(tmp))
        t = time.perf_counter() - t0
    print(f"  derivation + generation of all models (once)    {t:12.3f} s")
    from derivation.lagrange import derive
    from derivation.models import build

    t = median_time(lambda: derive(build("coach17")), repeat=3, number=1)  # warm: SymPy's caches filled above
    print(f"  derive coach17 (warm, median of 3)              {t:12.3f} s")


def main() -> int:
    model = railhunt.load_model("coach17")
    params = model.parameters()
    system = model.system(params)
    v = 50.0

    def unit() -> float:
        """One eigen-decomposition of A(v), s; measured again before each section (a virtual machine's speed
        wanders within a run: session 12's first unit was 677 us, its speed goals' eigvals 0.20 ms)."""
        return median_time(lambda: np.linalg.eig(system.state_matrix(v)), repeat=9, number=50)

    t_eig = unit()
    print("railhunt benchmark (coach17, Table 1)")
    print(f"  unit: one eigen-decomposition of A(v), 34 x 34 = {t_eig * 1e6:.1f} us\n")

    def again() -> float:
        t = unit()
        print(f"\n  (the unit measured again for the rows below: {t * 1e6:.1f} us)")
        return t

    if "--vehicle" in sys.argv:  # the unit and the nonlinear vehicle's two rows alone (issue 22, item 7)
        bench_vehicle(model, params, t_eig, _s1002_polach(model, params)[0])
        return 0
    bench_derivation()
    t_mat = median_time(lambda: model.module.matrices(params), number=50)
    row("one matrix assembly (generated matrices())", t_mat, t_eig)
    t_sys = median_time(lambda: model.system(params), number=50)
    row("matrices + state form (LinearSystem)", t_sys, t_eig)
    row("one eigen-decomposition (np.linalg.eig)", t_eig, t_eig)
    t_eigvals = median_time(lambda: np.linalg.eigvals(system.state_matrix(v)), number=50)
    row("one eigenvalues-only solve (np.linalg.eigvals)", t_eigvals, t_eig)
    result = railhunt.critical_speed(system)
    t_cs = median_time(lambda: railhunt.critical_speed(system), repeat=5)
    row("one critical-speed search (adaptive march)", t_cs, t_eig, f"{result.eigensolves} eigensolves")
    grid = np.linspace(1, 150, 299)
    t_batch = median_time(lambda: spectral_abscissa(system, grid), repeat=5)
    row("  of which: batched sweep of 299 speeds", t_batch, t_eig)
    print(f"\n  critical speed {result.speed:.3f} m/s with {result.eigensolves} eigen-decompositions")
    bench_time_response(model, params)
    from goals import print_goals

    quick = "--quick" in sys.argv
    print_goals(1000 if quick else 10_000)
    t_c = again()  # and the eigenvalues-only solve beside it, the comfort rows' second unit
    bench_comfort(model, params, system, t_c, median_time(lambda: np.linalg.eigvals(system.state_matrix(v)), number=50))
    bench_nonlinear(model, params, again())
    bench_compile()
    bench_contact(again())
    bench_curving(model, params, again())
    if not quick:  # path following against the stepped continuation on S1002/60E1, a few minutes
        from bifurcation import bench_rows

        bench_rows(again())
    return 0


def bench_comfort(model, params, system, t_eig, t_eigvals) -> None:
    """FRF at 1000 frequencies, comfort at one speed, comfort against speed (50 speeds)."""
    from railhunt.comfort import comfort_at, comfort_vs_speed
    from railhunt.response.frf import frequency_response, output_set

    print("\n  frequency response and ride comfort (ERRI-low, coach17 floor points)")
    out = output_set(model, params, None, system)
    pos = model.module.input_positions(params)
    freqs = np.geomspace(0.1, 20.0, 1000)
    t_frf = median_time(lambda: frequency_response(system, 19.3, freqs, pos, out), number=10)
    row("FRF, 3 floor points x 1000 frequencies (modal)", t_frf, t_eig, f"{t_frf / t_eigvals:.1f} x eigvals")
    t_direct = median_time(lambda: frequency_response(system, 19.3, freqs, pos, out, "direct"), repeat=3)
    row("the same by one LU per frequency (direct)", t_direct, t_eig)
    t_one = median_time(lambda: comfort_at(model, params, 20.0, "erri-low"), repeat=5)
    row("comfort at one speed (Wz, C_Cy, its p95)", t_one, t_eig)
    t_fast = median_time(lambda: comfort_at(model, params, 20.0, "erri-low", percentile=False), repeat=5)
    row("comfort at one speed without the p95", t_fast, t_eig)
    speeds = np.linspace(5.0, 30.0, 50)
    t_curve = median_time(lambda: comfort_vs_speed(model, params, speeds, "erri-low"), repeat=3)
    row("comfort against speed, 50 speeds", t_curve, t_eig)


def bench_contact(t_eig) -> None:
    """Wheel-rail contact: one geometry table, one conicity curve, one Hertz + Kalker evaluation."""
    from railhunt.contact.conicity import equivalent_conicity
    from railhunt.contact.geometry import contact_table
    from railhunt.contact.hertz import hertz
    from railhunt.contact.kalker import creep_coefficients

    print("\ncontact: S1002 on 60E1 1:40, gauge 1.435 m, flange-back 1.360 m")
    table = contact_table("S1002", "60E1", inclination="1/40", y_max=0.010, step=1e-4)
    t_table = median_time(lambda: contact_table("S1002", "60E1", inclination="1/40", y_max=0.010, step=1e-4), repeat=3)
    row("contact table +-10 mm at 0.1 mm (201 positions)", t_table, t_eig)
    amps = np.arange(2, 13) * 0.5e-3
    t_con = median_time(lambda: equivalent_conicity(table, amps), repeat=5)
    row("conicity curve, 11 amplitudes (EN 15302 integration)", t_con, t_eig)
    t_hk = median_time(lambda: creep_coefficients(hertz(1.087, 0.375, 51250.0)), repeat=7, number=50)
    row("one Hertz ellipse + Kalker f11, f22, f23", t_hk, t_eig)


def _s1002_polach(model, params):
    """coach17's vehicle on S1002/60E1, Polach's law (its spin with the centred Hertz ellipse's semi-axes, the
    default on a profile table), the flange in the geometry; and the table's time, s."""
    from railhunt.contact.geometry import contact_table
    from railhunt.nonlinear.vehicle import vehicle

    t0 = time.perf_counter()
    table = contact_table("S1002", "60E1", inclination=1 / 40)
    t_table = time.perf_counter() - t0
    return vehicle(model, params, contact=table, creep="polach", flange="geometry"), t_table


def bench_vehicle(model, params, t_eig, veh) -> None:
    """One right-hand side and one linearisation (x' and the Jacobian) of the nonlinear vehicle ``veh`` at 30 m/s,
    the leading wheelset 5 mm off centre (``make bench``'s rows; ``bench/bench.py --vehicle`` runs them alone)."""
    v = 30.0
    x = np.zeros(veh.n_states)
    x[model.coordinates.index("y1")] = 0.005
    eta = np.zeros(len(model.inputs))
    t_rhs = median_time(lambda: veh.rhs(x, eta, v), number=200, repeat=5)
    t_jac = median_time(lambda: veh.linearise(x, eta, v), number=200, repeat=5)
    print(f"  one right-hand side (Polach, flange geometry)     {t_rhs * 1e6:8.1f} us  {t_rhs / t_eig:9.2f} x eig")
    print(f"  one linearisation (x', Jacobian; one evaluation)  {t_jac * 1e6:8.1f} us  {t_jac / t_eig:9.2f} x eig")
    from kernel import kernel_parts

    parts = kernel_parts(veh, x, v, lambda fn: median_time(fn, number=200, repeat=5))
    print("  the right-hand side's wheel-rail forces, part by part (calls per evaluation):")
    for label, t, calls in parts:
        print(f"    {label:<46} {t * 1e6:8.1f} us  x {calls}  {calls * t / t_eig:9.2f} x eig")
    total = sum(t * calls for _, t, calls in parts)
    print(f"    {'the parts together':<46} {total * 1e6:8.1f} us       {total / t_eig:9.2f} x eig")
    rest = t_rhs - total
    print(
        f"    {'the rest (calls between them, the vehicle x)':<46} {rest * 1e6:8.1f} us       {rest / t_eig:9.2f} x eig"
    )


def bench_nonlinear(model, params, t_eig) -> None:
    """10 s of coach17 nonlinear (S1002/60E1, Polach, flange from the geometry) at 1 kHz output, beside the
    linear exact response of the same run: the default ROS34PW2, one right-hand side and one linearisation,
    and SciPy's RK45 over the first second; and a continuation (bifurcation diagram) over 20 speeds."""
    from railhunt.nonlinear.critical import continuation
    from railhunt.nonlinear.simulate import simulate as nonlinear_simulate
    from railhunt.nonlinear.vehicle import vehicle
    from railhunt.response.timeresp import simulate
    from railhunt.response.track import FlatTrack

    v, T, dt = 30.0, 10.0, 1e-3
    print(f"\nnonlinear: coach17, {v:g} m/s, y1 = 5 mm initial, {T:g} s at {1 / dt:g} Hz output")
    veh, t_table = _s1002_polach(model, params)
    print(f"  contact table S1002/60E1 (+-10 mm, 0.1 mm)        {t_table:8.3f} s")
    x0 = np.zeros(2 * len(model.coordinates))
    x0[model.coordinates.index("y1")] = 0.005
    t_lin = median_time(lambda: simulate(model, params, v, FlatTrack(), T, dt, "exact", x0=x0), repeat=3)
    runs = []
    d5 = {"y1": 0.005}
    t_nl = median_time(lambda: runs.append(nonlinear_simulate(veh, v, None, T, dt, disturb=d5)), repeat=1)
    st = runs[-1].settings
    t_rk = median_time(lambda: nonlinear_simulate(veh, v, None, 1.0, dt, disturb=d5, method="RK45"), repeat=1)
    print(f"  linear exact                                      {t_lin:8.3f} s   {t_lin / t_eig:9.0f} x eig")
    bench_vehicle(model, params, t_eig, veh)
    label = f"nonlinear ROS34PW2 (default), {st['steps']} steps"
    print(f"  {label:<48}  {t_nl:8.3f} s   {t_nl / t_lin:9.1f} x linear exact")
    ratio = T * t_rk / t_nl
    print(f"  the same with SciPy RK45, first 1 s only          {t_rk:8.3f} s   {ratio:9.1f} x ROS34PW2 per s")
    veh_c = vehicle(model, params, creep="she", flange="spring")
    t0 = time.perf_counter()
    res = continuation(veh_c, 5.0, 40.0, 35.0 / 19, refine=0, window=1.5, max_windows=4, tol=0.03)
    t_c = time.perf_counter() - t0
    print(f"  continuation, 20 speeds (conical, SHE, spring)    {t_c:8.3f} s   fold {res.nonlinear_critical_speed}")


_COMPILE_RUN = """
import time
import numpy as np
import railhunt
from railhunt.contact.geometry import contact_table
from railhunt.nonlinear.vehicle import vehicle
m = railhunt.load_model("coach17")
table = contact_table("S1002", "60E1", inclination=1 / 40)
t1 = time.perf_counter()
veh = vehicle(m, m.parameters(), contact=table, creep="polach", flange="geometry")
veh.linearise(np.zeros(veh.n_states), None, 30.0)
print(time.perf_counter() - t1)
"""


def bench_compile() -> None:
    """The nonlinear kernel's compilation (Numba, railhunt.nonlinear.compiled) in a fresh process: the bench's Polach
    vehicle built and linearised once with an empty cache (the first nonlinear run after an install), then again
    with that cache (every later run), wall seconds after the model and the table are loaded."""
    import subprocess

    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        run = [sys.executable, "-c", _COMPILE_RUN]
        cold = float(subprocess.run(run, capture_output=True, text=True, check=True, env=env).stdout)
        warm = min(
            float(subprocess.run(run, capture_output=True, text=True, check=True, env=env).stdout) for _ in range(3)
        )
    print(f"  the kernel compiled, empty cache (a first run)      {cold:8.3f} s   (vehicle() and one linearisation)")
    print(f"  the same, the compiled kernel cached (later runs)   {warm:8.3f} s")


def bench_curving(model, params, t_eig) -> None:
    """Steady-state curving of coach17 in a 600 m curve (150 mm cant, 100 mm deficiency) and a 150 m one
    (flange contact): linear (one solve) in eigen-decomposition units; nonlinear with S1002/60E1 and
    Shen-Hedrick-Elkins, beside 1 s of simulated nonlinear time of the same vehicle (issue 24, item 8)."""
    from railhunt.contact.geometry import contact_table
    from railhunt.curving import speed_for_cant_deficiency, steady_curving
    from railhunt.nonlinear.simulate import simulate as nonlinear_simulate
    from railhunt.nonlinear.vehicle import vehicle

    print("\ncurving: coach17, steady state (600 m, 150 mm cant, 100 mm cant deficiency)")
    v = speed_for_cant_deficiency(600.0, 0.15, 0.1)
    t_lin = median_time(lambda: steady_curving(model, params, 600.0, 0.15, v, method="linear"), repeat=5)
    row("steady curving, linear (conical, linear creep)", t_lin, t_eig)
    veh = vehicle(model, params, contact=contact_table("S1002", "60E1", inclination=1 / 40), creep="she")
    t_nl = median_time(lambda: steady_curving(model, params, 600.0, 0.15, v, vehicle=veh), repeat=3)
    v150 = speed_for_cant_deficiency(150.0, 0.0, 0.3)
    t_150 = median_time(lambda: steady_curving(model, params, 150.0, 0.0, v150, vehicle=veh), repeat=1)
    d5 = {"y1": 0.005}
    t_sim = median_time(lambda: nonlinear_simulate(veh, v, None, 1.0, 1e-3, disturb=d5), repeat=1)
    row("steady curving, S1002/60E1, SHE (600 m)", t_nl, t_eig, f"{t_nl / t_sim:.3f} x 1 s simulated")
    row("steady curving, S1002/60E1, SHE (150 m, flange)", t_150, t_eig, f"{t_150 / t_sim:.3f} x 1 s simulated")
    row("1 s of nonlinear simulation, same vehicle", t_sim, t_eig)


def bench_time_response(model, params) -> None:
    """A 20 s run at 1 kHz output, 30 m/s, sine track: exact against SciPy RK45 (max_step = dt)."""
    from railhunt.response.timeresp import simulate
    from railhunt.response.track import SineTrack

    track, v, T, dt = SineTrack(0.005, 20.0), 30.0, 20.0, 1e-3
    print(f"\ntime response: coach17, {v:g} m/s, sine 5 mm / 20 m, {T:g} s at {1 / dt:g} Hz output")
    ref = simulate(model, params, v, track, T, dt, "scipy", scipy_method="DOP853", rtol=1e-12, atol=1e-15)
    scale = np.abs(ref.q).max()
    runs = {
        "exact": lambda: simulate(model, params, v, track, T, dt, "exact"),
        "scipy RK45 (max_step = dt)": lambda: simulate(
            model, params, v, track, T, dt, "scipy", scipy_method="RK45", rtol=1e-3, atol=1e-6, max_step=dt
        ),
        "rk4 (dt, sub-stepped where needed)": lambda: simulate(model, params, v, track, T, dt, "rk4"),
    }
    times, errors = {}, {}
    for name, fn in runs.items():
        times[name] = median_time(fn, repeat=3 if "scipy" in name else 7)
        errors[name] = float(np.abs(fn().q - ref.q).max() / scale)
    base = times["exact"]
    for name in runs:
        print(
            f"  {name:<38} {times[name]:8.3f} s   {times[name] / base:7.1f} x exact   "
            f"max error {errors[name]:.2e} of peak (vs DOP853 rtol 1e-12)"
        )
    print(f"  exact is {times['scipy RK45 (max_step = dt)'] / base:.0f} times faster than scipy RK45")


if __name__ == "__main__":
    tee = _Tee(sys.stdout)
    sys.stdout = tee
    try:
        code = main()
    finally:
        sys.stdout = tee.stream
    if code == 0 and "--quick" not in sys.argv and "--vehicle" not in sys.argv:
        import platform

        when = f"{time.strftime('%Y-%m-%d', time.gmtime())}, {os.cpu_count()} cores, {platform.machine()}"
        write_between_markers(DOCS_PAGE, "".join(tee.parts), when)
        print(f"bench: wrote the tables into {DOCS_PAGE.relative_to(DOCS_PAGE.parents[2])}")
    sys.exit(code)
