"""The two fixed paths toppra parametrizes, as constant-acceleration segments.

- :func:`linear`: the piecewise-linear joint-space path through the
  waypoints, one toppra run per straight piece, stopping at every corner;
  with constant path acceleration between gridpoints every joint's
  acceleration is constant, so the grid maps exactly onto segments.
- :func:`spline`: toppra's not-a-knot cubic spline through the waypoints
  (chord-length parameter), rest to rest, represented by two
  constant-acceleration segments per grid interval matching toppra's position
  and velocity at both gridpoints; the largest distance from the spline at the
  interval midpoints is ``representation_error``.

Each takes the problem, the fixed waypoint positions and velocities (M+1, n)
and the grid intervals per waypoint interval, and returns (segments,
waypoint times in s, info) or raises ``ToppFailure``. Units: SI.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from planners.motion import Plan, Segment, chain
from planners.problem import Problem
from planners.topp.adapter import METHOD, ToppFailure, grid_times, parametrize, toppra_module


def _line(q0: np.ndarray, q1: np.ndarray) -> Any:
    """The straight path q0 + s (q1 - q0), s in [0, 1], as a toppra geometric path."""
    ta = toppra_module()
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


def linear(problem: Problem, q: np.ndarray, qd: np.ndarray, gridpoints: int,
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
        sd = parametrize(problem, _line(q[m], q[m + 1]), grid, sd0, sd1)
        sdd = 0.5 * np.diff(sd * sd) / np.diff(grid)
        part = chain(q_now, qd_now, grid_times(grid, sd), sdd[:, None] * d[None, :], t)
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


def spline(problem: Problem, q: np.ndarray, qd: np.ndarray, gridpoints: int,
            ) -> tuple[list[Segment], list[float], dict[str, Any]]:
    """toppra along a not-a-knot cubic spline through the waypoints (chord-length
    parameter), rest to rest; represented by two segments per grid interval."""
    ta = toppra_module()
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
    sd = parametrize(problem, path, grid, 0.0, 0.0)
    dt = grid_times(grid, sd)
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
