"""The phase-space switching-point planner (the paper's section III).

Per waypoint segment every joint runs one accelerate–coast–accelerate
profile (``phase.py``) and all joints take the same duration: the smallest
T that every joint can meet *exactly* (T >= each joint's minimum and outside
each joint's infeasible gap). The choice among a joint's profiles of
duration T, aiming at the straight joint-space line between the waypoints:

- if its boundary velocities are proportional to its displacement with the
  ratio of the critical (slowest) joint — rest-to-rest, say — it runs the
  critical joint's profile scaled by D_j / D_lead (reduced accelerations,
  the same switching times: exactly on the line) when that respects its
  limits (``follow_lead``);
- otherwise the profile with full-acceleration ramps whose coast velocity is
  nearest D/T (``phase.profile_from``).

``info["path_deviation"]`` measures the distance from the polyline.

Free via velocities (and free via positions) are chosen by ``freevia.py``
to minimise the total time; the plan is the union of all joints' switching
points: contiguous segments of constant acceleration.

Everything after the via choice is one compiled call
(``segments.plan_arrays``: ``sync`` for the durations and profiles, then
the segments and the path deviation); Python only wraps the arrays into
``Segment`` s. The numpy statement of ``follow_lead`` is the test oracle
``tests/reference/switching.py``.
"""

from __future__ import annotations

import math
import time

import numpy as np

from dynamics import fast
from planners import jit
from planners.motion import Plan
from planners.problem import Problem
from planners.switching import effort, freevia, segments

#: Switching times closer than this (relative to the segment duration) merge.
MERGE_TOL = segments.MERGE_TOL
#: Samples per waypoint segment for ``info["path_deviation"]``.
DEVIATION_SAMPLES = 16
#: Free via positions are searched on two grids (m and m + 1 candidates) up to this
#: many waypoints (``freevia.PLAN_SCHEDULE``'s full-search row); the shorter is kept.
SECOND_GRID_UP_TO = 32


def plan(problem: Problem, *, levels: int | None = None,
         time_limit: float = math.inf) -> Plan:
    """Minimum-time plan through the waypoints (method "switching").

    ``info``: ``search`` (free-via search facts: levels, sweeps, the
    stop-at-every-via duration ``stop_duration`` when there are free vias),
    ``path_deviation`` (largest joint-space distance from the polyline through
    the waypoint positions, rad or m, and relative to that segment's length).
    ``levels``: refinement levels of the free-via search (each about a third
    of the cost; beyond 3 the grid restarts wide, which finds better vias on
    hard problems with free positions).
    With ``problem.torque_limits`` the plan keeps every joint's torque within
    ``problem.effort`` at every instant (``planners.switching.effort``).
    ``time_limit`` (s): the free-via search stops by then with the best states
    found (``info["search"]["late"]``; at worst the stop-at-every-via plan), and the
    plan is made from them (linear in the waypoints, fast). A validated problem
    always has a plan; anything else is reported as status "failed" with the
    reason, never raised."""
    if problem.torque_limits:
        return effort.plan(problem, fast.compiled(problem.arm),
                           levels=freevia.LEVELS if levels is None else levels)
    start = time.perf_counter()
    acc = freevia.kinematic_bounds(problem)
    try:
        count, m = freevia.plan_schedule(len(problem.waypoints))
        schedule = ((count, m, freevia.PLAN_WIDTHS) if levels is None
                    else (levels, freevia.CANDIDATES, freevia.WIDTHS))
        q, v, search = freevia.choose(problem, acc, levels=schedule[0], m=schedule[1],
                                      deadline=start + time_limit, widths=schedule[2])
        if levels is None and _second_grid(problem, search):
            q2, v2, other = freevia.choose(problem, acc, levels=schedule[0], m=schedule[1] + 1,
                                           deadline=start + time_limit, widths=schedule[2])
            if other.get("duration", math.inf) < search["duration"]:
                q, v, search = q2, v2, {**other, "second_grid": True}
    except (ArithmeticError, ValueError) as exc:
        return Plan.failed("switching", "failed", f"{type(exc).__name__}: {exc}",
                           time.perf_counter() - start)
    return assemble(problem, q, v, acc, start, {"search": search})


def _second_grid(problem: Problem, search: dict[str, object]) -> bool:
    """Whether to search a second time on a grid of one more candidate: with free via
    positions (a non-convex search, sensitive to where the grid points fall: PUMA,
    bench_baselines' 5-waypoint seed 3 is 1.9 % above IPOPT on 9 candidates, 0.04 % on
    10) up to SECOND_GRID_UP_TO waypoints, when the first search finished in time."""
    return (len(problem.waypoints) <= SECOND_GRID_UP_TO and not search.get("late", False)
            and bool(search.get("free_positions", 0)))


def assemble(problem: Problem, q: np.ndarray, v: np.ndarray, acc: np.ndarray, start: float,
             info: dict[str, object]) -> Plan:
    """The plan through the waypoint states q, v (W, n) (free components chosen)
    under the acceleration bounds ``acc`` (2, K, n) of every segment: one compiled
    call (``segments.plan_arrays``). ``start``: the perf_counter of the request
    (for compute_time); ``info`` gains ``path_deviation``."""
    lim = problem.limits
    try:
        durations, td, states, times, worst, rel = segments.plan_arrays(
            np.ascontiguousarray(q, dtype=np.float64), np.ascontiguousarray(v, dtype=np.float64),
            np.ascontiguousarray(lim.min_position, dtype=np.float64),
            np.ascontiguousarray(lim.max_position, dtype=np.float64),
            np.ascontiguousarray(lim.min_velocity, dtype=np.float64),
            np.ascontiguousarray(lim.max_velocity, dtype=np.float64),
            np.ascontiguousarray(acc[0]), np.ascontiguousarray(acc[1]), DEVIATION_SAMPLES)
        if not all(math.isfinite(T) for T in durations.tolist()):
            raise FloatingPointError(f"non-finite segment durations {durations.tolist()}")
    except (ArithmeticError, ValueError) as exc:
        return Plan.failed("switching", "failed", f"{type(exc).__name__}: {exc}",
                           time.perf_counter() - start)
    if td.shape[1] == 0:  # every waypoint equal and at rest: one empty segment
        td = np.zeros((2, 1))
        states = np.stack([q[:1], v[:1], np.zeros((1, q.shape[1]))])
    info["path_deviation"] = {"max": worst, "relative": rel}
    return Plan.from_arrays("switching", "ok", td[0], td[1], states[0], states[1], states[2],
                            times, time.perf_counter() - start, "", info)


@jit.on_warm_up
def warm_up() -> None:
    """Compile (or load) the kernels of the 2-point path: a tiny plan through
    every public entry point."""
    from dynamics import robots
    from planners import request as pb

    arm = robots.get("puma560")
    prob = pb.build(arm, [{"q": [0.0] * arm.dof, "qd": [0.1] * arm.dof},
                          {"q": [0.5] * arm.dof, "qd": [-0.1] * arm.dof}])
    p = plan(prob)
    if not p.ok:
        raise RuntimeError(f"switching warm-up plan failed: {p.reason}")
