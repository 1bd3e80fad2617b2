"""TOPP baseline: toppra (reachability analysis) along a fixed geometric path.

Two paths through the waypoints, whose free components are fixed first to the
values a reference plan (normally the switching plan) chose — toppra cannot
choose them:

- ``path="linear"``: the piecewise-linear joint-space path. It must stop at
  every corner; each straight piece is parametrized separately, and with
  constant path acceleration between gridpoints (toppra's
  ``ParametrizeConstAccel`` timing) every joint's acceleration is constant, so
  the grid maps exactly onto our segments.
- ``path="spline"``: toppra's native mode, a cubic spline through the
  waypoints (rest at start and goal). The joint motion is then not piecewise
  constant in acceleration; it is represented by two constant-acceleration
  segments per grid interval that match toppra's position and velocity at both
  gridpoints, and the largest distance from the spline between gridpoints is
  reported (``info["representation_error"]``).

Constraints: joint velocity, acceleration and, with ``problem.torque_limits``,
joint torque with the paper's recurrence as ``inv_dyn`` (batched). They hold
at the gridpoints only; the verifier reports what happens between them.
toppra (which imports matplotlib) is imported on first use; its failures
(None, NaN, exceptions) become a status. Only the ``seidel`` solver wrapper
works in this environment. Units: SI.
"""

from __future__ import annotations

import itertools
import time
from typing import Any

import numpy as np

from dynamics import recurrence
from dynamics.errors import InvalidRequest
from planners.optimal_starts import fill_free
from planners.plan import Plan, Segment, Status, chain
from planners.problem import Problem

METHOD = "topp"
PATHS = ("linear", "spline")
SOLVER = "seidel"


class ToppFailure(Exception):
    """A method-level failure with the status to report."""

    def __init__(self, status: Status, reason: str) -> None:
        super().__init__(reason)
        self.status: Status = status
        self.reason = reason


def fixed_waypoints(problem: Problem, reference: Plan | None,
                    ) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Waypoint positions and velocities (M+1, n) with every free component fixed.
    Free positions: from ``reference`` at its waypoint times, else interpolated along
    the waypoint index. Free velocities: 0 (the linear path stops at every corner;
    the spline path does not use via velocities). Returns (q, qd, notes)."""
    q = np.array([wp.q for wp in problem.waypoints], float)
    qd = np.nan_to_num(np.array([wp.qd for wp in problem.waypoints], float))
    notes: list[str] = []
    if not np.isnan(q).any():
        return q, qd, notes
    if reference is not None and reference.ok and len(reference.waypoint_times) == len(q):
        rq = reference.trajectory().at_time(np.asarray(reference.waypoint_times))[0]
        notes.append(f"free via positions fixed to the values the {reference.method} plan "
                     "chose (toppra cannot choose them)")
        return np.where(np.isnan(q), rq, q), qd, notes
    notes.append("no reference plan: free via positions interpolated along the waypoint "
                 "index (toppra cannot choose them)")
    return np.where(np.isnan(q), fill_free(problem)[0], q), qd, notes


def _toppra() -> Any:
    """Import toppra on first use (it imports matplotlib: ~1 s)."""
    import logging

    import toppra
    import toppra.algorithm
    import toppra.constraint

    logging.getLogger("toppra").setLevel(logging.ERROR)
    return toppra


def _constraints(problem: Problem) -> list[Any]:
    ta = _toppra()
    lim = problem.limits
    out = [ta.constraint.JointVelocityConstraint(np.column_stack([lim.min_velocity,
                                                                  lim.max_velocity])),
           ta.constraint.JointAccelerationConstraint(np.column_stack([lim.min_acceleration,
                                                                      lim.max_acceleration]))]
    if problem.torque_limits:
        out.append(_torque_constraint(problem))
    return out


def _torque_constraint(problem: Problem) -> Any:
    """toppra's JointTorqueConstraint with our recurrence as ``inv_dyn``, evaluated
    in one batched call per coefficient instead of one call per gridpoint."""
    ta = _toppra()
    arm = problem.arm

    def inv_dyn(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        return np.asarray(recurrence.torques(arm, q, qd, qdd))

    class BatchedTorque(ta.constraint.JointTorqueConstraint):  # type: ignore[misc,name-defined]
        def compute_constraint_params(self, path: Any, gridpoints: np.ndarray) -> Any:
            p, ps, pss = path.eval(gridpoints), path.evald(gridpoints), path.evaldd(gridpoints)
            zero = np.zeros_like(p)
            c = inv_dyn(p, zero, zero)
            a = inv_dyn(p, zero, ps) - c
            b = inv_dyn(p, ps, pss) - c
            dof = path.dof
            f = np.vstack([np.eye(dof), -np.eye(dof)])
            g = np.concatenate([self.tau_lim[:, 1], -self.tau_lim[:, 0]])
            return ta.constraint.canlinear_colloc_to_interpolate(
                a, b, c, f, g, None, None, gridpoints, identical=True)

    eff = problem.limits.max_effort
    return BatchedTorque(inv_dyn, np.column_stack([-eff, eff]), np.zeros(arm.dof))


def _parametrize(problem: Problem, path: Any, grid: np.ndarray, sd_start: float,
                 sd_end: float) -> np.ndarray:
    """toppra's time-optimal path velocities ṡ at ``grid`` (raises ToppFailure)."""
    ta = _toppra()
    try:
        algo = ta.algorithm.TOPPRA(_constraints(problem), path, gridpoints=grid,
                                   solver_wrapper=SOLVER)
        _, sd, _ = algo.compute_parameterization(sd_start, sd_end)
    except Exception as exc:  # toppra raises assorted errors on bad instances
        raise ToppFailure("failed", f"toppra raised {type(exc).__name__}: {exc}") from exc
    if sd is None or not np.all(np.isfinite(sd)):
        code = str(getattr(algo.problem_data.return_code, "value", "no parametrization"))
        status: Status = "infeasible" if "controllable" in code else "failed"
        raise ToppFailure(status, f"toppra: {code}")
    return np.clip(np.asarray(sd, float), 0.0, None)


def _grid_times(grid: np.ndarray, sd: np.ndarray) -> np.ndarray:
    """Durations (N,) of the grid intervals under constant path acceleration."""
    ds = np.diff(grid)
    both = sd[:-1] + sd[1:]
    if np.any(both <= 0):
        raise ToppFailure("failed", "toppra returned zero path velocity on a whole interval")
    return 2 * ds / both


def _line(q0: np.ndarray, q1: np.ndarray) -> Any:
    """The straight path q0 + s (q1 - q0), s in [0, 1], as a toppra geometric path."""
    ta = _toppra()
    d = q1 - q0

    class Line(ta.interpolator.AbstractGeometricPath):  # type: ignore[misc,name-defined]
        def __call__(self, s: Any, order: int = 0) -> np.ndarray:
            s = np.asarray(s, float)
            if order == 0:
                return q0 + s[..., None] * d
            return np.broadcast_to(d if order == 1 else 0 * d, (*s.shape, d.size)).copy()

        @property
        def dof(self) -> int:
            return int(d.size)

        @property
        def path_interval(self) -> np.ndarray:
            return np.array([0.0, 1.0])

    return Line()


def _end_speed(qd: np.ndarray, d: np.ndarray, where: str) -> float:
    """ṡ such that qd = ṡ d on a straight piece (raises if qd is not along d)."""
    sd = float(qd @ d / (d @ d))
    if sd < -1e-12 or np.max(np.abs(qd - sd * d)) > 1e-9 * (1 + np.max(np.abs(qd))):
        raise ToppFailure("infeasible", f"the piecewise-linear path cannot meet the {where} "
                          f"velocity {qd.tolist()}: it is not along the path")
    return max(sd, 0.0)


def _linear(problem: Problem, q: np.ndarray, qd: np.ndarray, gridpoints: int,
            ) -> tuple[list[Segment], list[float], dict[str, Any]]:
    """Stop at every corner; one toppra run per straight piece."""
    vias = qd[1:-1]
    if np.any(np.abs(vias) > 1e-12):
        raise ToppFailure("infeasible", "the piecewise-linear path stops at every via, "
                          f"but a via velocity is given as nonzero: {vias.tolist()}")
    segs: list[Segment] = []
    times, t = [0.0], 0.0
    q_now, qd_now = q[0], qd[0]
    last = len(q) - 2
    for m in range(len(q) - 1):
        d = q[m + 1] - q[m]
        if np.max(np.abs(d)) < 1e-12:
            times.append(t)
            continue
        sd0 = _end_speed(qd[0], d, "start") if m == 0 else 0.0
        sd1 = _end_speed(qd[-1], d, "goal") if m == last else 0.0
        grid = np.linspace(0.0, 1.0, gridpoints + 1)
        sd = _parametrize(problem, _line(q[m], q[m + 1]), grid, sd0, sd1)
        sdd = 0.5 * np.diff(sd * sd) / np.diff(grid)
        part = chain(q_now, qd_now, _grid_times(grid, sd), sdd[:, None] * d[None, :], t)
        segs += part
        q_now, qd_now = part[-1].end_state()
        t = part[-1].t + part[-1].duration
        times.append(t)
    return segs, times, {"gridpoints_per_piece": gridpoints + 1}


def _two_piece(q: np.ndarray, v: np.ndarray, dt: np.ndarray) -> np.ndarray:
    """Accelerations (N, 2, n) of two equal halves of each interval that take
    (q_i, v_i) to (q_{i+1}, v_{i+1}) in dt_i exactly."""
    dq, dv, h = q[1:] - q[:-1], v[1:] - v[:-1], dt[:, None]
    a1 = 4 * (dq - v[:-1] * h) / (h * h) - dv / h
    a2 = 2 * dv / h - a1
    return np.stack([a1, a2], axis=1)


def _spline(problem: Problem, q: np.ndarray, qd: np.ndarray, gridpoints: int,
            ) -> tuple[list[Segment], list[float], dict[str, Any]]:
    """toppra along a not-a-knot cubic spline through the waypoints (chord-length
    parameter), rest to rest; represented by two segments per grid interval."""
    ta = _toppra()
    if np.any(np.abs(qd[0]) > 1e-12) or np.any(np.abs(qd[-1]) > 1e-12):
        raise ToppFailure("infeasible", "the spline path is planned from rest to rest; the "
                          "start or goal velocity is nonzero")
    notes = []
    given = ~np.isnan(np.array([wp.qd for wp in problem.waypoints[1:-1]], float))
    if given.any():
        notes.append("via velocities given in the request are not enforced on the spline "
                     "path (it passes the vias without stopping)")
    keep = np.concatenate([[True], np.max(np.abs(np.diff(q, axis=0)), axis=1) > 1e-12])
    qk = q[keep]
    ss = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(qk, axis=0), axis=1))])
    ss = ss / ss[-1]
    path = ta.interpolator.SplineInterpolator(ss, qk, bc_type="not-a-knot")
    grid = np.unique(np.concatenate([np.linspace(a, b, gridpoints + 1)
                                     for a, b in itertools.pairwise(ss)]))
    sd = _parametrize(problem, path, grid, 0.0, 0.0)
    dt = _grid_times(grid, sd)
    qg, vg = path(grid), path(grid, 1) * sd[:, None]
    acc = _two_piece(qg, vg, dt)
    segs = chain(qk[0], np.zeros_like(qk[0]), np.repeat(dt / 2, 2),
                 acc.reshape(-1, qk.shape[1]))
    t_grid = np.concatenate([[0.0], np.cumsum(dt)])
    times = [float(t_grid[np.argmin(np.abs(grid - s))]) for s in ss]
    # Distance from the spline at the interval midpoints (constant path acceleration).
    u = 0.5 * np.diff(sd * sd) / np.diff(grid)
    s_mid = grid[:-1] + sd[:-1] * dt / 2 + 0.5 * u * (dt / 2) ** 2
    traj = Plan(METHOD, "ok", segs).trajectory()
    err = np.max(np.abs(traj.at_time(t_grid[:-1] + dt / 2)[0] - path(s_mid)))
    if not keep.all():
        notes.append("repeated consecutive waypoints were merged for the spline")
    dense = path(np.linspace(0.0, 1.0, 20 * grid.size))
    lim = problem.limits
    if np.any(dense < lim.min_position) or np.any(dense > lim.max_position):
        notes.append("the spline leaves the position limits between waypoints (toppra "
                     "parametrizes a fixed path and cannot move it)")
    return segs, times, {"gridpoints": int(grid.size), "representation_error": float(err),
                         "representation": "two constant-acceleration segments per grid "
                                           "interval, matching toppra's position and velocity "
                                           "at every gridpoint", "path_notes": notes}


def plan(problem: Problem, *, reference: Plan | None = None, path: str | None = "linear",
         gridpoints: int = 100) -> Plan:
    """Time-optimal parametrization by toppra along a fixed path (method "topp").

    ``reference``: the plan whose free via values are used (normally the switching
    plan); ``path``: "linear" (None means "linear") or "spline"; ``gridpoints``:
    grid intervals per waypoint interval. ``info``: path, notes (what was fixed or
    approximated), gridpoints, solver wrapper. Failures are a status, never raised.
    """
    start = time.perf_counter()
    kind = "linear" if path is None else path
    if kind not in PATHS:
        raise InvalidRequest(f"topp path must be one of {PATHS}, got {kind!r}",
                             pointer="/options/topp_path", value=str(kind))
    if isinstance(gridpoints, bool) or not isinstance(gridpoints, int) or gridpoints < 2:
        raise InvalidRequest(f"gridpoints must be an integer >= 2, got {gridpoints!r}",
                             pointer="/options/topp_gridpoints", value=str(gridpoints))
    q, qd, notes = fixed_waypoints(problem, reference)
    notes.append("limits are enforced at the gridpoints only (see the verifier for what "
                 "happens between them)")
    base = {"path": kind, "notes": notes, "solver_wrapper": SOLVER,
            "torque_limits": bool(problem.torque_limits)}
    try:
        runner = _linear if kind == "linear" else _spline
        segs, times, extra = runner(problem, q, qd, gridpoints)
    except ToppFailure as exc:
        return Plan.failed(METHOD, exc.status, exc.reason, time.perf_counter() - start, **base)
    if not segs:
        return Plan.failed(METHOD, "failed", "every waypoint is the same: nothing to move",
                           time.perf_counter() - start, **base)
    notes += extra.pop("path_notes", [])
    if kind == "linear":
        notes.append("the piecewise-linear path stops at every via")
    return Plan(METHOD, "ok", segs, times, time.perf_counter() - start, "", {**base, **extra})
