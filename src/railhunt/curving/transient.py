"""Transient curving: the nonlinear vehicle along a designed track (curve entry and exit through transitions).

The vehicle's coordinates are measured in the track-following frame (:mod:`railhunt.curving.frame`):
with the centre of the vehicle at distance s along the track, each body at x ahead of it sees the
curvature kappa(s + x) and the cant theta(s + x). The equations are the nonlinear vehicle's
(:class:`railhunt.nonlinear.vehicle.Vehicle`) with

* the frame's yaw rate v kappa(s + x_w) added to each wheelset's yaw rate in its creepages (and not
  in the suspension's dampers, which see relative rates);
* the suspension's force per unit curvature (the derived G_0) at the curvature at the centre, and the
  model's nonlinear suspension laws at the strokes of q + kappa offsets there (as in the steady balance);
* each body's inertial force in its local frame, -M (a_j u_j) with a_j = v^2 kappa cos theta - g sin
  theta (towards the centre) at the body, and -M (alpha_j e_yaw) with alpha_j = v^2 dkappa/ds, the
  frame's yaw acceleration in a transition.

Railhunt departs from a full track-following formulation in: the twist of a transition (the roll of
the track plane between bodies), the damper forces of the changing track offsets and the frame's roll
acceleration are left out; first order in the curvature. Inside a circular curve the equations are the
steady balance of :func:`railhunt.curving.steady.steady_curving` plus the vehicle's inertia, so a run
settles on the steady solution there.

Integration: the Rosenbrock-W method of the nonlinear simulation
(:func:`railhunt.nonlinear.rosenbrock.rosenbrock`, ROS34PW2) with the vehicle's vectorised
linearisation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from railhunt.curving.frame import curving_terms
from railhunt.curving.quantities import wheelset_quantities
from railhunt.curving.track import GRAVITY, DesignedTrack
from railhunt.errors import RailhuntError

__all__ = ["TransientCurving", "coordinate_positions", "transient_curving"]


def coordinate_positions(model, terms) -> np.ndarray:
    """The longitudinal position of each coordinate's body (m ahead of the centre), from the derived offsets.

    Parameters
    ----------
    model : Model
        The vehicle model.
    terms : CurvingTerms
        Its curving terms (the yaw offset per unit curvature of a body is its position).

    Returns
    -------
    numpy.ndarray
        x per coordinate (n,), m.
    """
    mod = model.module
    bodies, motions = mod.COORDINATE_BODIES, mod.COORDINATE_MOTIONS
    x_body = {}
    for b, mo, off in zip(bodies, motions, terms.offsets):
        if mo == "yaw":
            x_body[b] = float(off)
    for b, mo, off in zip(bodies, motions, terms.offsets):
        if b not in x_body and mo == "lateral":
            x_body[b] = math.sqrt(2.0 * max(float(off), 0.0))
    return np.array([x_body.get(b, 0.0) for b in bodies])


@dataclass(frozen=True)
class TransientCurving:
    """A run along a designed track, with the curving quantities at each output sample.

    Attributes
    ----------
    t : numpy.ndarray
        Time, s.
    s : numpy.ndarray
        Distance of the vehicle centre along the track, m.
    speed : float
        Speed, m/s.
    names : tuple of str
        The wheelsets.
    quantities : dict
        Key (as :meth:`WheelsetCurving.to_dict`: ``lateral_shift``, ``angle_of_attack``, ``sum_Y``,
        ``Y_left`` ...) -> array (samples, wheelsets), SI.
    q : numpy.ndarray
        The coordinates at each sample (samples, n).
    qd : numpy.ndarray
        Their rates relative to the track-following frame (samples, n).
    stats : dict
        Steps and evaluations of the integrator.
    """

    t: np.ndarray
    s: np.ndarray
    speed: float
    names: tuple
    quantities: dict = field(repr=False)
    q: np.ndarray = field(repr=False)
    qd: np.ndarray = field(repr=False, default=None)
    stats: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """The samples as lists (SI).

        Returns
        -------
        dict
            ``t``, ``s``, ``speed``, ``wheelsets`` (names) and each quantity per wheelset.
        """
        out = {"t": self.t.tolist(), "s": self.s.tolist(), "speed": self.speed, "wheelsets": list(self.names)}
        for key, arr in self.quantities.items():
            out[key] = np.asarray(arr, dtype=float).T.tolist()
        out["stats"] = dict(self.stats)
        return out


def transient_curving(
    veh,
    track: DesignedTrack,
    speed: float,
    *,
    dt: float = 0.01,
    start: float = 0.0,
    end=None,
    rtol: float = 1e-5,
    irregularity=None,
) -> TransientCurving:
    """Run the nonlinear vehicle ``veh`` along ``track`` at ``speed``.

    Parameters
    ----------
    veh : Vehicle
        The nonlinear vehicle (:func:`railhunt.nonlinear.vehicle.vehicle`).
    track : DesignedTrack
        The designed track (curvature and cant against the distance).
    speed : float
        Speed, m/s.
    dt : float, optional
        Output step, s.
    start, end : float, optional
        Distances of the vehicle centre where the run starts and ends, m (default: the whole track).
    rtol : float, optional
        Relative tolerance of the integrator.
    irregularity : Track, optional
        A lateral irregularity on top of the designed geometry (:mod:`railhunt.response.track`), seen by
        each wheelset at the distance of the centre plus its position.

    Returns
    -------
    TransientCurving
        The run and its curving quantities.
    """
    from railhunt.nonlinear.rosenbrock import rosenbrock

    if not (math.isfinite(speed) and speed > 0):
        raise RailhuntError(f"--speed must be a positive speed, got {speed:g} m/s")
    model, params = veh.model, veh.params
    if veh.first_order:  # the curving terms are over q: the massless nodes' curving forces are not derived
        raise RailhuntError(
            f"model {model.name!r}: curving does not support first-order states ({', '.join(veh.first_order)})"
        )
    terms = curving_terms(model, params)
    n = veh.n
    end = float(track.s[-1]) if end is None else float(end)
    duration = (end - start) / speed
    if not duration > 0:
        raise RailhuntError("transient curving: the run must end after it starts (end > start along the track)")
    xq = coordinate_positions(model, terms)[:n]
    xw = np.asarray(veh.positions, dtype=float)
    wr = veh.wheelrail
    motions = model.module.COORDINATE_MOTIONS[:n]
    lateral = np.array([m == "lateral" for m in motions], dtype=float)
    yaw = np.array([m == "yaw" for m in motions], dtype=float)
    C = np.array(veh.C_D, dtype=float) + sum(
        (float(speed) ** k * Ck for k, (Ck, _) in (veh.speed_terms or {}).items()), np.zeros((n, n))
    )
    Minv = np.linalg.inv(veh.M)
    direction = float(np.sign(track.curvature[np.argmax(np.abs(track.curvature))]) or 1.0)
    eta = np.zeros(len(model.inputs))
    h = 0.5  # m, central difference of the curvature along the track (its kinks are the transitions' ends)

    def frame(tt):
        s = start + speed * tt
        shift = np.zeros(n)
        shift[wr.ipsi] = speed * track.curvature_at(s + xw[wr.ieta])
        k_j = track.curvature_at(s + xq)
        theta = np.arcsin(track.cant_at(s + xq) / track.base)
        a_j = speed**2 * k_j * np.cos(theta) - GRAVITY * np.sin(theta) * direction
        alpha = speed**2 * (track.curvature_at(s + xq + h) - track.curvature_at(s + xq - h)) / (2 * h)
        force = terms.suspension[:n] * float(track.curvature_at(s)) - veh.M @ (a_j * lateral + alpha * yaw)
        extra = np.zeros(2 * n)
        extra[:n] = -shift  # q' is the state's rate: the frame's yaw rate enters the creepages only
        extra[n:] = Minv @ (force + C @ shift)
        return shift, extra

    def eta_of(tt):  # None: no irregularity (the force evaluation then skips the inputs)
        if irregularity is None:
            return None
        out = np.zeros(len(model.inputs))
        out[wr.ieta] = irregularity.alignment(start + speed * tt + xw[wr.ieta])
        return out

    laws, offsets = veh.suspension, np.asarray(terms.offsets[:n], dtype=float)

    def in_curve(tt, x, xm):
        """The suspension laws at the curve's strokes (q + kappa offsets) and relative rates, for the vehicle's
        (at q and the rates with the frame's yaw rate)."""
        if laws is None:
            return 0.0
        kappa = float(track.curvature_at(start + speed * tt))
        out = np.zeros(2 * n)
        out[n:] = Minv @ (laws(x[:n] + kappa * offsets, x[n:]) - laws(x[:n], xm[n:]))
        return out

    def rhs(tt, x):
        shift, extra = frame(tt)
        xm = x.copy()
        xm[n:] += shift
        return veh.rhs(xm, eta_of(tt), speed) + extra + in_curve(tt, x, xm)

    def linearise(tt, x):  # the W-method's Jacobian: the vehicle's (its suspension laws at q)
        shift, extra = frame(tt)
        xm = x.copy()
        xm[n:] += shift
        f, J, _ = veh.linearise(xm, eta_of(tt), speed)
        tau = 1e-4
        f_t = (rhs(tt + tau, x) - rhs(tt, x)) / tau
        return f + extra + in_curve(tt, x, xm), J, f_t

    steps = int(round(duration / dt))
    t = np.arange(steps + 1) * dt
    X, stats = rosenbrock(rhs, linearise, t[-1], np.zeros(2 * n), t, rtol=rtol, atol=1e-8, controlled=slice(0, n))
    keys = None
    out = {}
    for i, tt in enumerate(t):
        shift, _ = frame(tt)
        q, qd = X[i, :n], X[i, n:] + shift
        e = eta_of(tt)
        ws = wheelset_quantities(veh, terms, q, qd, eta if e is None else e, speed, direction)
        rows = [w.to_dict() for w in ws]
        if keys is None:
            keys = [k for k in rows[0] if k != "name"]
            out = {k: np.empty((t.size, len(ws))) for k in keys}
        for k in keys:
            out[k][i] = [np.nan if r[k] is None else float(r[k]) for r in rows]
    return TransientCurving(
        t=t, s=start + speed * t, speed=float(speed), names=tuple(wr.names), quantities=out, q=X[:, :n], qd=X[:, n:],
        stats=dict(stats),
    )  # fmt: skip
