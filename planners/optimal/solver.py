"""Built IPOPT solvers of the optimal baseline: a per-process cache keyed by problem
shape, ahead-of-time building (``prebuild``) and one deadline-bounded solve.

A solver depends only on the shape (robot, M intervals, K segments per interval,
torque limits on/off, graph, wall-time bucket); each request brings its bounds.
IPOPT (MUMPS) is not thread-safe: use one process per concurrent solve.
Units: SI (s).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from dynamics.model import Arm
from planners.motion import Status
from planners.optimal.nlp import TORQUE_SEGMENTS, Built, Layout, bounds, build
from planners.problem import Limits, Problem, Waypoint

WALL_BUCKETS = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0)
_CACHE: dict[tuple[Any, ...], Built] = {}
_CACHE_SIZE = 16
_OK = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
_TIMEOUT = ("Maximum_WallTime_Exceeded", "Maximum_CpuTime_Exceeded", "User_Requested_Stop")
_INFEASIBLE = ("Infeasible_Problem_Detected",)


def wall_bucket(time_limit: float) -> float:
    """IPOPT's ``max_wall_time`` for a time limit (s): the limit rounded up to one of
    ``WALL_BUCKETS`` so that solvers are shared across nearby limits; the exact limit
    is enforced between iterations by the deadline callback."""
    return next((b for b in WALL_BUCKETS if b >= time_limit), float(time_limit))


def solver(problem: Problem, per_interval: int, wall: float,
           graph: str = "sx") -> tuple[Built, bool]:
    """A cached solver for (robot, M, K = ``per_interval``, torque limits, graph,
    wall-time bucket of ``wall`` s); returns (built, fresh). The cache keeps the 16
    most recently built shapes (oldest evicted first)."""
    layout = Layout(problem.dof, len(problem.waypoints) - 1, per_interval)
    bucket = wall_bucket(wall)
    key = (problem.arm, layout, problem.torque_limits, bucket,
           graph if problem.torque_limits else "sx")
    built = _CACHE.get(key)
    if built is not None:
        return built, False
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    built = build(problem, layout, bucket, graph)
    _CACHE[key] = built
    return built, True


def prebuild(arm: Arm, n_waypoints: int, *, time_limit: float = 10.0,
             graph: str = "sx") -> float:
    """Build (and cache) the torque-limited solver for ``arm`` with ``n_waypoints``
    waypoints ahead of the first request, e.g. in a worker's initializer: its build
    (PUMA 560, 5 check points per segment: ~4 s for 2 waypoints, ~15 s for 5, on
    a loaded 2-core machine) is then not charged to a request's
    time limit. Only the shape matters (bounds come with each request).
    Returns the build time (s; 0 if already cached)."""
    dummy = Waypoint(np.zeros(arm.dof), np.zeros(arm.dof))
    prob = Problem(arm, (dummy,) * n_waypoints, Limits.from_arm(arm), torque_limits=True)
    built, fresh = solver(prob, TORQUE_SEGMENTS, time_limit, graph)
    return built.build_time if fresh else 0.0


def status_of(ipopt: str, timed_out: bool) -> Status:
    """Our status for IPOPT's return status (``timed_out``: the deadline passed)."""
    if ipopt in _OK:
        return "ok"
    if ipopt in _TIMEOUT or timed_out:
        return "timeout"
    if ipopt in _INFEASIBLE:
        return "infeasible"
    return "failed"


def solve_once(problem: Problem, x0: np.ndarray, built: Built, deadline: float,
               ) -> dict[str, Any]:
    """One IPOPT solve from x0 (packed as ``built.layout``) until ``deadline``
    (perf_counter s). Returns a dict: x, status, solver_status (IPOPT's), iterations,
    solve_time (s), duration (s, the sum of the solution's durations)."""
    lbx, ubx, lbg, ubg = bounds(problem, built)
    x0 = np.clip(x0, lbx, ubx)
    built.deadline.deadline = deadline
    t0 = time.perf_counter()
    sol = built.solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    solve_time = time.perf_counter() - t0
    stats = built.solver.stats()
    ipopt = str(stats.get("return_status", "unknown"))
    built.uses += 1
    x = np.asarray(sol["x"]).ravel()
    duration = float(np.sum(np.clip(x[:built.layout.segments], 0, None)))
    return {"x": x, "status": status_of(ipopt, time.perf_counter() > deadline),
            "solver_status": ipopt, "iterations": int(stats.get("iter_count", -1)),
            "solve_time": solve_time, "duration": duration}
