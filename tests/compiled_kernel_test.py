"""The compiled runtime arithmetic (railhunt.nonlinear.compiled): the laws' closed forms at edge cases, the same
numbers whatever the operands' shape or layout, one signature per function, and Numba only where it is used."""

import subprocess
import sys

import numpy as np
import pytest

from railhunt.nonlinear import creep
from railhunt.nonlinear.creepkernel import compiled

F = dict(f11=1.2e7, f22=9.9e6, f23=1.9e4)
G = np.array([0.0, -0.0, 1e-12, -1e-7, 1e-4, -3e-3, 2e-2, -0.3, 1.0, 5.0])


def grid():
    return np.meshgrid(G, G, G * 3, indexing="ij")


def test_kalker_is_its_closed_form():
    xi_x, xi_y, phi = grid()
    Fx, Fy, Mz = creep.kalker_linear(xi_x, xi_y, phi, f33=2e3, **F)
    assert np.array_equal(Fx, -F["f11"] * xi_x)
    assert np.array_equal(Fy, -(F["f22"] * xi_y + F["f23"] * phi))
    assert np.array_equal(Mz, F["f23"] * xi_y - 2e3 * phi)


@pytest.mark.parametrize("N", [5e4, 1e2, 0.0, -100.0])
def test_she_is_its_closed_form(N):
    """1 - b/3 + b^2/27 below beta = 3, 1/beta beyond; a wheel with N <= 0 is not saturated (Kalker's forces)."""
    xi_x, xi_y, phi = grid()
    mu = 0.3
    Fx, Fy, Mz = creep.shen_hedrick_elkins(xi_x, xi_y, phi, N, mu=mu, f33=2e3, **F)
    kx, ky, km = creep.kalker_linear(xi_x, xi_y, phi, f33=2e3, **F)
    if N <= 0:
        assert np.array_equal(Fx, kx) and np.array_equal(Fy, ky) and np.array_equal(Mz, km)
        return
    beta = np.hypot(kx, ky) / (mu * N)
    factor = np.where(beta < 3, 1 - beta / 3 + beta**2 / 27, 1 / np.maximum(beta, 3))
    for got, lin in ((Fx, kx), (Fy, ky), (Mz, km)):
        assert np.allclose(got, lin * factor, rtol=1e-14, atol=0)
    far = beta > 3  # beyond saturation the resultant is mu N
    assert far.any() and np.allclose(np.hypot(Fx, Fy)[far], mu * N, rtol=1e-14)
    assert not np.any((xi_x == 0) & (xi_y == 0) & (phi == 0) & ((Fx != 0) | (Fy != 0)))  # zero creepage: no force


@pytest.mark.parametrize("k", [(1.0, 1.0), (0.7, 0.4)])
def test_polach_is_its_closed_form(k):
    """F = (2 mu N / pi)(k_a eps / (1 + (k_a eps)^2) + arctan(k_s eps)) along Kalker's force (no semi-axes: the spin as
    lateral creepage); zero creepage: no force; N < 0: eps clamped, Kalker's slope (k_a + k_s)/2."""
    k_a, k_s = k
    xi_x, xi_y, phi = grid()
    mu, N = 0.3, 5e4
    Fx, Fy, Mz = creep.polach(xi_x, xi_y, phi, N, mu=mu, k_a=k_a, k_s=k_s, **F)
    gx, gy = F["f11"] * xi_x, F["f22"] * (xi_y + F["f23"] * phi / F["f22"])
    lin = np.hypot(gx, gy)
    eps = np.pi * lin / (4 * mu * N)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = (k_a * eps / (1 + (k_a * eps) ** 2) + np.arctan(k_s * eps)) / (2 * eps)
        scale = np.where(eps > 0, ratio, 0.5 * (k_a + k_s))
    assert np.allclose(Fx, -scale * gx, rtol=1e-13, atol=1e-300)
    assert np.allclose(Fy, -scale * gy, rtol=1e-12, atol=1e-9)
    zero = (xi_x == 0) & (xi_y == 0) & (phi == 0)
    assert np.all(Fx[zero] == 0) and np.all(Fy[zero] == 0)
    Fx, Fy, _ = creep.polach(xi_x, xi_y, phi, -1.0, mu=mu, k_a=k_a, k_s=k_s, **F)
    assert np.allclose(Fx, -0.5 * (k_a + k_s) * gx, rtol=1e-14, atol=0)


def test_falling_friction_is_its_closed_form():
    """mu(w) = mu ((1 - A) exp(-B s v) + A) in Polach's resultant (no semi-axes, k_a = k_s = 1)."""
    xi_x, xi_y, phi = grid()
    mu, N, A, B, v = 0.3, 5e4, 0.4, 0.6, 30.0
    Fx, _, _ = creep.polach(xi_x, xi_y, phi, N, mu=mu, friction_ratio=A, friction_decay=B, speed=v, **F)
    sy = xi_y + F["f23"] * phi / F["f22"]
    m = mu * ((1 - A) * np.exp(-B * np.hypot(xi_x, sy) * v) + A)
    gx, gy = F["f11"] * xi_x, F["f22"] * sy
    eps = np.pi * np.hypot(gx, gy) / (4 * m * N)
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.where(eps > 0, (eps / (1 + eps**2) + np.arctan(eps)) / (2 * eps), 1.0)
    assert np.allclose(Fx, -scale * gx, rtol=1e-13, atol=1e-300)


@pytest.mark.parametrize(
    "law, options",
    [
        ("linear", {}),
        ("she", dict(mu=0.3, f33=2e3)),
        ("polach", dict(mu=0.3, semi_axes=(4.4e-3, 9e-3))),
        ("polach", dict(mu=0.3, friction_ratio=0.4, friction_decay=0.6, speed=30.0, k_a=0.8, k_s=0.5, f33=2e3)),
    ],
)
def test_the_same_numbers_whatever_the_shape_and_layout(law, options):
    """A law on a 3-d grid, on its transpose (not contiguous), read-only, element by element: the same bits; and each
    compiled function keeps one signature (the callers hand it flat contiguous float64 arrays)."""
    xi_x, xi_y, phi = grid()
    N = np.linspace(-1e3, 9e4, xi_x.size).reshape(xi_x.shape)
    ref = creep.creep_forces(law, xi_x, xi_y, phi, N, **F, **options)
    t = [a.transpose(2, 0, 1) for a in (xi_x, xi_y, phi, N)]
    for a in t:
        a.flags.writeable = False
    got = creep.creep_forces(law, *t, **F, **options)
    for r, g in zip(ref, got):
        assert np.array_equal(r.transpose(2, 0, 1), g)
    for i in (0, 17, 999):
        idx = np.unravel_index(i, xi_x.shape)
        one = creep.creep_forces(law, xi_x[idx], xi_y[idx], phi[idx], N[idx], **F, **options)
        assert all(np.array_equal(r[idx], o) for r, o in zip(ref, one))
    ints = creep.creep_forces(law, 1, 0, 0, 50000, **F, **options)  # integers are converted
    assert all(np.array_equal(a, b) for a, b in zip(ints, creep.creep_forces(law, 1.0, 0.0, 0.0, 5e4, **F, **options)))
    from numba.core.registry import CPUDispatcher

    for name, fn in vars(compiled()).items():  # (whatever ran before in this process: vehicles, laws, geometry)
        if isinstance(fn, CPUDispatcher):
            assert len(fn.signatures) <= 1, (name, fn.signatures)


def test_numba_is_not_loaded_by_the_linear_path():
    """``import railhunt``, a linear critical speed and ``railhunt --help`` do not import Numba; the nonlinear
    kernel does."""
    code = (
        "import sys, railhunt\n"
        "m = railhunt.load_model('coach17')\n"
        "r = railhunt.critical_speed(m.system(m.parameters()))\n"
        "assert r.status == 'critical'\n"
        "print('numba' in sys.modules)\n"
        "from railhunt.nonlinear import creep\n"
        "creep.polach(1e-3, 0.0, 0.0, 5e4, f11=1e7, f22=1e7)\n"
        "print('numba' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "True"]
    code = (
        "import runpy, sys\n"
        "sys.argv = ['railhunt', '--help']\n"
        "try:\n"
        "    runpy.run_module('railhunt', run_name='__main__')\n"
        "except SystemExit:\n"
        "    pass\n"
        "print('numba' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "False"


def _generated_modules():
    import importlib
    from pathlib import Path

    import railhunt.generated as gen

    names = sorted(p.stem for p in Path(gen.__file__).parent.glob("*.py") if p.stem != "__init__")
    mods = [importlib.import_module(f"railhunt.generated.{n}") for n in names]
    return [m for m in mods if hasattr(m, "wheelrail_forces")]


#: A speed whose reciprocal the C library's pow rounds the other way (pow(v, -1.0) is within 0.52 ulp, 1/v within 0.5).
ODD_SPEED = 29.892562756055447


def test_the_compiled_power_of_a_float_is_the_array_arithmetics():
    """x ** -1.0 of a float is the correctly rounded 1/x compiled, as NumPy's array arithmetic gives it; Python's (and
    NumPy's scalar) power calls the C library's pow, which differs at some x (one speed in about 1400 here)."""
    from numba import njit

    power = njit(lambda x: x ** (-1.0))
    assert power(ODD_SPEED) == 1.0 / ODD_SPEED == float(np.asarray(ODD_SPEED) ** (-1.0))
    assert ODD_SPEED ** (-1.0) != 1.0 / ODD_SPEED


@pytest.mark.parametrize("ndim", [2, 3])
def test_the_compiled_formulation_is_the_generated_numpy(ndim):
    """Every shipped model's wheel-rail functions compiled (compiled.formulation) give the bits their NumPy
    expressions give on arrays, on the kernel's operand shapes (one state (2, wheelsets), a batch (2, rows,
    wheelsets)), with the speed a float (compared with NumPy's arithmetic of it as a 0-d array) or one per row; and
    the kernel calls the compiled ones."""
    from railhunt.nonlinear.vehicle import vehicle

    rng = np.random.default_rng(7)
    shape = (2, 5, 4) if ndim == 3 else (2, 4)
    side = np.broadcast_to(np.array([1.0, -1.0]).reshape((2,) + (1,) * (ndim - 1)), shape).copy()

    def arr(lo, hi):
        return rng.uniform(lo, hi, shape)

    mods = _generated_modules()
    assert len(mods) >= 9
    for mod in mods:
        fns = (mod.wheelrail_creepages, mod.wheelrail_normal_force, mod.wheelrail_forces)
        cre, nf, fo = compiled().formulation(fns)
        assert compiled().formulation(fns)[0] is cre  # one compiled tuple per model in a process
        d = arr(-0.9, 0.9)
        c, s = np.cos(d), np.sin(d)
        r, e = arr(0.42, 0.48), arr(0.7, 0.8)
        speeds = [27.5, ODD_SPEED] + ([arr(5.0, 60.0)[:1, :, :1].reshape(5, 1)] if ndim == 3 else [])
        for v in speeds:
            args = [side, v, arr(-1, 1), arr(-0.01, 0.01), arr(-1, 1), arr(-1e-3, 1e-3), r, c, s, e, arr(0.45, 0.46),
                    arr(0, 1)]  # fmt: skip
            got = cre(*args)
            args[1] = np.asarray(v)  # NumPy's array arithmetic (a float's power is the C library's pow)
            for g, ref in zip(got, fns[0](*args)):
                assert np.array_equal(g, ref), mod.__name__
        flip = [a[::-1].copy() for a in (r, c, s, e)]  # the other wheel's
        args = (arr(4e4, 6e4), arr(-2e4, 2e4), arr(-2e4, 2e4), r, flip[0], c, s, flip[1], flip[2], e, flip[3])
        for got, ref in zip(nf(*args), fns[1](*args)):
            assert np.array_equal(got, ref), mod.__name__
        args = (side, arr(0, 6e4), arr(-1e4, 1e4), arr(-1e4, 1e4), arr(-50, 50), c, s, e)
        for got, ref in zip(fo(*args), fns[2](*args)):
            assert np.array_equal(got, ref), mod.__name__
    import railhunt

    model = railhunt.load_model("coach17")
    wr = vehicle(model, model.parameters()).wheelrail
    assert [f.py_func for f in wr._formulation] == list(wr.formulation)


def test_a_model_loaded_from_its_path_runs_nonlinear_in_every_process(tmp_path):
    """A generated module loaded by path is not importable by its name, so Numba's cache could not load its functions
    again (a second process failed): its formulation, the shipped one's code, runs as coach17's compiled functions,
    in a first and a second process alike, and nothing is written beside the user's file."""
    import shutil
    from pathlib import Path

    import railhunt.generated as gen

    shutil.copy(Path(gen.__file__).parent / "wheelset.py", tmp_path / "mine.py")
    code = (
        "import sys, numpy as np, railhunt\n"
        "from railhunt.nonlinear.vehicle import vehicle\n"
        "m = railhunt.load_model(sys.argv[1])\n"
        "veh = vehicle(m, m.parameters())\n"
        "x = np.zeros(veh.n_states); x[0] = 1e-3\n"
        "ref = vehicle(railhunt.load_model('wheelset'), m.parameters())\n"
        "assert np.array_equal(veh.rhs(x, None, 30.0), ref.rhs(x, None, 30.0))\n"
        "print(sorted({f.py_func.__module__ for f in veh.wheelrail._formulation}))\n"
    )
    for _ in range(2):
        run = subprocess.run([sys.executable, "-c", code, str(tmp_path / "mine.py")], capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        assert run.stdout.split() == ["['railhunt.generated.coach17']"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.py"]
