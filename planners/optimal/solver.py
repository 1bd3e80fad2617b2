"""Built IPOPT solvers of the optimal baseline: a per-process cache keyed by problem
shape, ahead-of-time building (``prebuild``) and one deadline-bounded solve.

A solver depends only on the shape (robot, M intervals, K segments per interval,
torque limits on/off, graph, wall-time bucket); each request brings its bounds.
IPOPT (MUMPS) is not thread-safe: use one process per concurrent solve.

A build cannot be interrupted (a torque-limited NLP of 40 waypoints takes ~2 min
here), so the deadline includes it by estimation: before building a shape that is
not cached, ``build_estimate`` (s) is compared with the time left, and a build that
would not fit is not started (the plan is "timeout" at once). The estimate is a
per-unit cost (torque evaluations, segments) seeded with this machine kind's
measurements and corrected by every build this process makes. Units: SI (s).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from dynamics.model import Arm
from planners.motion import Status
from planners.optimal.nlp import TORQUE_FRACTIONS, TORQUE_SEGMENTS, Built, Layout, bounds, build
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


#: Seconds per unit of a build, at 6 joints (measured, PUMA 560 on this 2-core machine
#: kind, load ~2: 0.11 s per torque evaluation of the inlined recurrence, 1.3 ms per
#: kinematic segment); scaled by (dof / 6)^2 and (dof / 6).
TORQUE_EVALUATION_COST = 0.1
KINEMATIC_SEGMENT_COST = 1.5e-3
GRAPH_COST = {"sx": 1.0, "mx": 0.1}  # mx wraps the mapped recurrence: ~10x cheaper to build
_correction = [1.0]  # measured / estimated build time, smoothed over this process's builds


def build_units(problem: Problem, layout: Layout, graph: str = "sx") -> float:
    """The uncorrected build time estimate (s) of this shape."""
    scale = problem.dof / 6.0
    if problem.torque_limits:
        evaluations = len(TORQUE_FRACTIONS) * layout.segments
        return evaluations * TORQUE_EVALUATION_COST * scale ** 2 * GRAPH_COST[graph]
    return layout.segments * KINEMATIC_SEGMENT_COST * scale


def build_estimate(problem: Problem, layout: Layout, graph: str = "sx") -> float:
    """How long building this shape's solver is expected to take here (s)."""
    return build_units(problem, layout, graph) * _correction[0]


def cached(problem: Problem, per_interval: int, wall: float, graph: str = "sx") -> bool:
    """Whether the solver of this shape is built already in this process."""
    return _key(problem, Layout(problem.dof, len(problem.waypoints) - 1, per_interval),
                wall, graph) in _CACHE


def _key(problem: Problem, layout: Layout, wall: float, graph: str) -> tuple[Any, ...]:
    return (problem.arm, layout, problem.torque_limits, wall_bucket(wall),
            graph if problem.torque_limits else "sx")


def solver(problem: Problem, per_interval: int, wall: float, graph: str = "sx",
           budget: float | None = None) -> tuple[Built | None, bool]:
    """A cached solver for (robot, M, K = ``per_interval``, torque limits, graph,
    wall-time bucket of ``wall`` s); returns (built, fresh). The cache keeps the 16
    most recently built shapes (oldest evicted first). ``budget`` (s): a shape that
    is not cached is built only if ``build_estimate`` fits in it; else (None, False)."""
    layout = Layout(problem.dof, len(problem.waypoints) - 1, per_interval)
    key = _key(problem, layout, wall, graph)
    built = _CACHE.get(key)
    if built is not None:
        return built, False
    if budget is not None and build_estimate(problem, layout, graph) > budget:
        return None, False
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    built = build(problem, layout, wall_bucket(wall), graph)
    units = build_units(problem, layout, graph)
    if units > 0.05:  # tiny builds measure overheads, not the per-unit cost
        _correction[0] = 0.5 * _correction[0] + 0.5 * built.build_time / units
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
    assert built is not None  # no budget: always built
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
