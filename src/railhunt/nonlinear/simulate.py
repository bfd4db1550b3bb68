"""Nonlinear time integration of a vehicle on a track, with the wheel-rail forces as outputs."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from railhunt.errors import RailhuntError
from railhunt.model.system import check_speed
from railhunt.nonlinear.rosenbrock import rosenbrock
from railhunt.response.timeresp import Response, body_points
from railhunt.response.track import FlatTrack, SineTrack, Track

__all__ = ["NonlinearResponse", "integrate", "simulate", "METHODS", "WHEELRAIL_OUTPUTS"]

#: Integration methods: the default ROS34PW2 (railhunt.nonlinear.rosenbrock, linearly implicit, order 3,
#: L-stable) and the solve_ivp methods; the implicit ones get the structured Jacobian of Vehicle.jacobian.
METHODS = ("ROS34PW2", "RK45", "DOP853", "LSODA", "Radau", "BDF")

#: Per-wheelset outputs (name, unit) added to the response columns, one column per wheelset.
WHEELRAIL_OUTPUTS = (
    ("u", "m"),
    ("Y_left", "N"),
    ("Y_right", "N"),
    ("sum_Y", "N"),
    ("Q_left", "N"),
    ("Q_right", "N"),
    ("Y_Q_left", "1"),
    ("Y_Q_right", "1"),
    ("Fx_left", "N"),
    ("Fx_right", "N"),
    ("Fy_left", "N"),
    ("Fy_right", "N"),
    ("creep_left", "N"),
    ("creep_right", "N"),
    ("N_left", "N"),
    ("N_right", "N"),
    ("delta_left", "rad"),
    ("delta_right", "rad"),
)


def _origin(track: Track, positions: np.ndarray) -> float:
    # the convention of railhunt.response.timeresp: 0 for the sinusoid, the rearmost wheelset at 0 otherwise
    return 0.0 if isinstance(track, SineTrack) or positions.size == 0 else -float(np.min(positions))


@dataclass(frozen=True, eq=False)
class NonlinearResponse(Response):
    """A :class:`~railhunt.response.timeresp.Response` of the nonlinear model, plus the wheel-rail forces.

    ``accel`` holds q'' (from the nonlinear equations), ``wheelrail`` the per-wheelset outputs of
    :data:`WHEELRAIL_OUTPUTS` (arrays of shape (time, wheelset)), ``speeds`` the speed at each time.

    Attributes
    ----------
    accel : numpy.ndarray
        q'' at each output time, shape (time, n), SI (m/s**2, rad/s**2).
    wheelrail : dict
        Per-wheelset outputs of :data:`WHEELRAIL_OUTPUTS` (lateral offset u in m, Y and Q in N, Y/Q,
        sum Y in N), each of shape (time, wheelset).
    wheelset_names : tuple of str
        The wheelsets' names, in the model's order.
    speeds : numpy.ndarray or None
        The speed at each output time, m/s (a ramp), or None at constant speed.
    """

    accel: np.ndarray = field(default=None)
    wheelrail: dict = field(default_factory=dict)
    wheelset_names: tuple[str, ...] = ()
    speeds: np.ndarray | None = None

    @functools.cached_property
    def qdd(self) -> np.ndarray:
        return self.accel

    def columns(self) -> dict[str, tuple[np.ndarray, str]]:
        cols = super().columns()
        units = dict(WHEELRAIL_OUTPUTS)
        for name, values in self.wheelrail.items():
            for k in range(values.shape[1]):
                cols[f"{name}_{k + 1}"] = (values[:, k], units[name])
        if self.speeds is not None:
            cols["speed"] = (self.speeds, "m/s")
        return cols

    def summary(self) -> dict:
        out = super().summary()
        out["max_Y_Q"] = float(np.max([np.max(np.abs(self.wheelrail[k])) for k in ("Y_Q_left", "Y_Q_right")]))
        out["max_abs_sum_Y_N"] = float(np.max(np.abs(self.wheelrail["sum_Y"])))
        return out


def _wheelrail_outputs(vehicle, q, qd, eta, v) -> dict:
    c = vehicle.wheelrail.contact(q, qd, eta, v)
    Q = vehicle.wheelrail.Q
    Qs = np.broadcast_to(Q, c["u"].shape)
    return {
        "u": c["u"],
        "Y_left": c["Y_left"],
        "Y_right": c["Y_right"],
        "sum_Y": c["Y_left"] + c["Y_right"],
        "Q_left": np.array(Qs),
        "Q_right": np.array(Qs),
        "Y_Q_left": c["Y_left"] / Q,  # outward on the left rail is +y
        "Y_Q_right": -c["Y_right"] / Q,  # outward on the right rail is -y
        "Fx_left": c["Fx_left"],
        "Fx_right": c["Fx_right"],
        "Fy_left": c["Fy_left"],
        "Fy_right": c["Fy_right"],
        "creep_left": np.hypot(c["Fx_left"], c["Fy_left"]),
        "creep_right": np.hypot(c["Fx_right"], c["Fy_right"]),
        "N_left": c["N_left"],
        "N_right": c["N_right"],
        "delta_left": c["delta_left"],
        "delta_right": c["delta_right"],
    }


#: The physical bounds of a run (SI): a lateral displacement beyond 1 m or an angle beyond 1 rad means the
#: vehicle has left the track; the integration stops there with one line instead of following the overflow.
DIVERGENCE_BOUNDS = {"m": 1.0, "rad": 1.0}


def _divergence_bound(model, n: int) -> np.ndarray:
    units = list(model.coordinate_units)[:n]
    return np.array([DIVERGENCE_BOUNDS.get(u, np.inf) for u in units] + [np.inf] * (n - len(units)))


def _fast_bound(bound: np.ndarray, size: int) -> np.ndarray:
    """The fast path's caps of |x| (size,): the bounds of the coordinates, the largest float where a bound is
    infinite and for the rates; |x| <= cap fails for inf and NaN, so it passes exactly the finite states within the
    bounds."""
    cap = np.full(size, np.finfo(float).max)
    np.minimum(bound, cap[: bound.size], out=cap[: bound.size])
    return cap


def _check_diverged(x, bound: np.ndarray, t: float, model, speed: float, cap: np.ndarray | None = None) -> None:
    """Stop a run whose state is not finite, or beyond :data:`DIVERGENCE_BOUNDS` (checked at every evaluation).

    With ``cap`` (:func:`_fast_bound`, one state: the integrator's) one comparison passes the finite states within
    the bounds; a state it does not pass goes to the full check, which raises its errors or passes it.
    """
    if cap is not None and np.ndim(x) == 1 and (np.abs(x) <= cap).all():
        return
    x = np.asarray(x)
    q = x[: bound.size]
    b = bound.reshape((-1,) + (1,) * (q.ndim - 1))
    if np.all(np.isfinite(x)) and np.all(np.abs(q) <= b):
        return
    bad = np.flatnonzero(np.any((~np.isfinite(q) | (np.abs(q) > b)).reshape(bound.size, -1), axis=1))
    if bad.size:
        k = int(bad[0])
        name, unit = model.coordinates[k], model.coordinate_units[k]
        value = float(np.ravel(q[k])[np.argmax(np.abs(np.nan_to_num(np.ravel(q[k]), nan=np.inf)))])
        where = f"the nonlinear run diverged at t = {t:.4g} s ({speed:g} m/s)"
        if not np.isfinite(value):
            raise RailhuntError(f"{where}: {name} is not finite (check --disturb, --speed and the parameters)")
        raise RailhuntError(
            f"{where}: {name} = {value:.3g} {unit} is beyond {bound[k]:g} {unit}, the vehicle has left the track "
            "(check --disturb, --speed and the parameters)"
        )
    raise RailhuntError(
        f"the nonlinear run diverged at t = {t:.4g} s ({speed:g} m/s): a velocity is not finite "
        "(check --disturb, --speed and the parameters)"
    )


def integrate(
    vehicle,
    speed,
    track: Track,
    duration: float,
    dt: float = 1e-3,
    *,
    x0: np.ndarray | None = None,
    method: str = "ROS34PW2",
    rtol: float | None = None,
    atol: float | None = None,
    max_step: float | None = None,
    deceleration: float = 0.0,
) -> NonlinearResponse:
    """Integrate the nonlinear ``vehicle`` for ``duration`` s from ``x0``, output every ``dt`` s.

    Parameters
    ----------
    vehicle : railhunt.nonlinear.vehicle.Vehicle
    speed : float
        Speed at t = 0, m/s; it falls at ``deceleration`` (m/s^2) for a ramp.
    track : Track
        Track alignment (``FlatTrack()``, a sine, a random or measured profile).
    duration, dt : float
        Length and output step, s.
    x0 : ndarray, optional
        Initial state [q, q', z] (``vehicle.n_states`` entries, z the massless coordinates if the
        model has any; default: at rest, centred).
    method : str
        One of :data:`METHODS`. The default ``"ROS34PW2"`` is the adaptive Rosenbrock-W method of
        :func:`railhunt.nonlinear.rosenbrock.rosenbrock` (order 3, L-stable: its step follows the
        accuracy of the motion, not the stiff yaw creep damping; each step costs one vectorised
        linearisation and three force evaluations). The others are SciPy's solve_ivp methods
        (``"RK45"`` was the default before; it is held by stability to ~0.4 ms steps).
    rtol, atol, max_step :
        Tolerances of the local error (the norm of solve_ivp; default 1e-5 and 1e-8 for ROS34PW2, which
        controls the error of the coordinates q only, and 1e-6 and 1e-9 for solve_ivp) and the largest step, s.
    deceleration : float
        Ramp rate, m/s^2 (0: constant speed).

    Returns
    -------
    NonlinearResponse
    """
    speed = check_speed(speed)
    for name, value in (("duration", duration), ("dt", dt)):
        if not (math.isfinite(value) and value > 0):
            raise RailhuntError(f"{name} must be a positive number of seconds, got {value!r}")
    if method not in METHODS:
        raise RailhuntError(f"unknown integration method {method!r}; methods: {', '.join(METHODS)}")
    if deceleration < 0 or speed - deceleration * duration <= 0:
        raise RailhuntError(
            f"the ramp from {speed:g} m/s at {deceleration:g} m/s^2 must stay above 0 for {duration:g} s"
        )
    n, size = vehicle.n, vehicle.n_states
    steps = int(round(duration / dt))
    t = np.arange(steps + 1) * dt
    pos = vehicle.positions
    s0 = _origin(track, pos)
    if pos.size:
        track.check_extent(float(pos.min()) + s0, speed * t[-1] + float(pos.max()) + s0)
    x = np.zeros(size) if x0 is None else np.asarray(x0, dtype=float)
    if x.shape != (size,):
        layout = "[q, q', z]" if size > 2 * n else "[q, q']"
        raise RailhuntError(f"initial state must have {size} entries ({layout}), got {x.shape}")
    flat = isinstance(track, FlatTrack)
    n_in = len(vehicle.model.inputs)

    def v_of(tt):
        return speed - deceleration * tt

    def s_of(tt):
        return speed * tt - 0.5 * deceleration * tt * tt

    def eta_of(tt):  # None: a perfect track (the force evaluation then skips the inputs)
        return None if flat else track.alignment(s_of(tt) + pos + s0)

    bound = _divergence_bound(vehicle.model, n)
    cap = _fast_bound(bound, size)

    def rhs(tt, xx):
        _check_diverged(xx, bound, tt, vehicle.model, speed, cap)
        return vehicle.rhs(xx, eta_of(tt), v_of(tt))

    if rtol is None:
        rtol = 1e-5 if method == "ROS34PW2" else 1e-6
    if atol is None:
        atol = 1e-8 if method == "ROS34PW2" else 1e-9
    if method == "ROS34PW2":
        autonomous = flat and deceleration == 0
        tau = 1e-6  # forward difference in time of the forces (track inputs, speed ramp)

        def linearise(tt, xx):
            if autonomous:
                return vehicle.linearise(xx, None, speed)
            later = (tau, eta_of(tt + tau), v_of(tt + tau))
            return vehicle.linearise(xx, eta_of(tt), v_of(tt), later=later)

        X, stats = rosenbrock(
            rhs,
            linearise,
            t[-1],
            x,
            t,
            rtol=rtol,
            atol=atol,
            max_step=math.inf if max_step is None else max_step,
            controlled=slice(0, n) if size == 2 * n else np.r_[0:n, 2 * n : size],  # q and z, not the rates
        )
        counts = {"rhs_evaluations": stats["rhs_evaluations"], "steps": stats["steps"], "jacobians": stats["jacobians"]}
    else:
        kwargs = {}
        if method in ("Radau", "BDF", "LSODA"):
            kwargs["jac"] = lambda tt, xx: vehicle.jacobian(xx, eta_of(tt), v_of(tt))
        if max_step is not None:
            kwargs["max_step"] = max_step
        sol = solve_ivp(rhs, (0.0, t[-1]), x, method=method, t_eval=t, rtol=rtol, atol=atol, **kwargs)
        if not sol.success:
            raise RailhuntError(f"nonlinear integration ({method}) failed at {speed:g} m/s: {sol.message}")
        X = sol.y.T
        counts = {"rhs_evaluations": int(sol.nfev), "jacobians": int(sol.njev)}
    if not np.all(np.isfinite(X)):
        raise RailhuntError(f"the nonlinear response overflowed at {speed:g} m/s")
    v_t = v_of(t)
    U = np.zeros((t.size, n_in)) if flat else track.alignment(s_of(t)[:, None] + pos[None, :] + s0)
    q, qd = X[:, :n], X[:, n : 2 * n]
    acc = vehicle.accelerations(q, qd, U, v_t, z=X[:, 2 * n :])
    outputs = _wheelrail_outputs(vehicle, q, qd, U, v_t)
    notes = []
    if vehicle.wheelrail.outside_table(outputs["u"]):  # refused: beyond its range the table knows no contact
        lo, hi = vehicle.wheelrail.geometry.y_range
        u = outputs["u"]
        k, j = np.unravel_index(int(np.argmax(np.maximum(u - hi, lo - u))), u.shape)
        raise RailhuntError(
            f"contact table {vehicle.wheelrail.geometry.name!r}: {vehicle.wheelrail.names[j]} reached "
            f"y - eta = {u[k, j] * 1e3:.3g} mm at t = {t[k]:.3g} s ({speed:g} m/s), outside the column y's range "
            f"[{lo * 1e3:g}, {hi * 1e3:g}] mm: widen the table"
        )
    model = vehicle.model
    mod = model.module
    p = vehicle.params
    settings = {
        "duration_s": duration,
        "dt_s": dt,
        "method": method,
        "rtol": rtol,
        "atol": atol,
        "track": track.describe(),
        "deceleration_m_per_s2": deceleration,
        "contact": vehicle.wheelrail.geometry.name,
        "creep": vehicle.wheelrail.law,
        "friction": vehicle.wheelrail.mu,
        "flange": vehicle.wheelrail.flange,
        **counts,
    }
    return NonlinearResponse(
        t=t,
        state=X,
        eta=U,
        A=np.zeros((size, size)),
        G=np.zeros((size, n_in)),
        coordinates=model.coordinates,
        units=model.coordinate_units,
        inputs=model.inputs,
        speed=speed,
        method=f"nonlinear {method}",
        stroke_matrix=mod.stroke_matrix(p),
        stroke_names=tuple(mod.STROKES),
        body_points=body_points(model, p),
        bodies=model.bodies,
        motions=model.motions,
        settings=settings,
        notes=notes,
        accel=acc,
        wheelrail=outputs,
        wheelset_names=vehicle.wheelrail.names,
        speeds=v_t if deceleration else None,
    )


def simulate(
    vehicle, speed, track: Track | None = None, duration: float = 10.0, dt: float = 1e-3, *, disturb=None, **options
):
    """The nonlinear response at ``speed`` on ``track`` (default: perfect track), from a disturbance.

    ``disturb`` maps coordinate names to initial displacements (m or rad), e.g. ``{"y1": 0.005}``;
    ``options`` go to :func:`integrate`.

    Parameters
    ----------
    vehicle : NonlinearVehicle
        The nonlinear vehicle.
    speed : float
        Running speed, m/s.
    track : Track, optional
        Track irregularity; default a perfect (flat) track.
    duration : float, optional
        Simulated time, s.
    dt : float, optional
        Time step, s.
    disturb : dict, optional
        Coordinate name -> initial displacement, m or rad.
    **options
        Keyword arguments of :func:`integrate` (``x0`` the full initial state among them).

    Returns
    -------
    NonlinearResponse
        Times (s), coordinates, their derivatives and the wheel-rail quantities.

    Examples
    --------
    >>> import railhunt
    >>> from railhunt.nonlinear.vehicle import vehicle
    >>> m = railhunt.load_model("wheelset")
    >>> ws = [{"name": "w", "lateral": "y", "yaw": "psi", "input": "eta", "wheel_load": "Q",
    ...        "half_gauge": "e", "rolling_radius": "r0"}]
    >>> veh = vehicle(m, m.parameters(), creep="she", wheelsets=ws)
    >>> r = simulate(veh, 30.0, duration=1.0, disturb={"y": 0.003})
    >>> r.q.shape
    (1001, 2)
    """
    x0 = options.pop("x0", None)
    x0 = np.zeros(vehicle.n_states) if x0 is None else np.array(x0, dtype=float)
    for name, value in (disturb or {}).items():
        if name not in vehicle.model.coordinates:
            raise RailhuntError(f"--disturb: unknown coordinate {name!r} of model {vehicle.model.name!r}")
        x0[vehicle.model.coordinates.index(name)] = float(value)
    return integrate(vehicle, speed, track or FlatTrack(), duration, dt, x0=x0, **options)
