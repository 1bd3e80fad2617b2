"""Exact time-optimal baseline: the planning problem as a free-time NLP (CasADi + IPOPT).

Each of the M waypoint intervals is split into K segments of constant joint
acceleration and free duration; the switching times are decision variables,
not grid points (the NLP: ``planners.optimal.nlp``). Waypoints and limits are
variable bounds, so one built solver serves every request of the same shape
(``planners.optimal.solver`` caches them; ``prebuild`` builds one ahead of a
request). With torque limits, |F(q, q̇, a_k)| <= max_effort at the
``TORQUE_FRACTIONS`` of every segment, F the paper's recurrence in casadi
symbols; at the quarter points the Bézier control points of the quadratics
through (0, ¼, ½) and (½, ¾, 1) are bounded instead (``TORQUE_HULL``), so the
quadratic interpolant of the torque stays inside. Between the check points the
torque can still exceed: measured up to +0.24% of max_effort
(``TORQUE_BETWEEN_CHECKS``, also in ``info``; before: up to +12.6% with checks at
0, ½, 1 only). ``python -m benchmarks.bench_baselines --between`` measures it.
The switching plan's duration is then reported as the kinematic lower bound
(a true bound only where the switching plan is the kinematic optimum).

The answer is re-integrated exactly from the start state after a minimum-norm
correction of the accelerations (``planners.optimal.polish``) that removes IPOPT's
accumulated integration defects (~1e-9), so waypoints are met to rounding error.

The solve is warm-started from a plan (normally the switching plan); without
one, from a synchronised three-phase profile that stops at every via
(``planners.optimal.starts``). IPOPT (MUMPS, inside the casadi wheel) is not
thread-safe: run solves in processes (``plan_in_subprocess`` gives a hard kill
at the time limit). Units: SI (rad or m, s, N·m).
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import numpy as np

from dynamics.errors import InvalidRequest
from planners.motion import Plan, Status
from planners.optimal.nlp import (
    TORQUE_FRACTIONS,
    Layout,
    ipopt_options,
)
from planners.optimal.polish import to_plan
from planners.optimal.solver import build_estimate, solve_once, solver, wall_bucket
from planners.optimal.starts import initial_points, per_interval
from planners.problem import Problem

METHOD = "optimal"
#: Measured: how far |τ| / max_effort exceeds 1 between the check points (PUMA 560).
TORQUE_BETWEEN_CHECKS = ("|τ| may exceed max_effort between the check points: measured up to "
                         "+0.24% (PUMA 560, benchmarks.bench_baselines torque-limited set, "
                         "65 Pinocchio points per segment)")
#: The worst measured excess between check points, as a fraction of max_effort.
TORQUE_BETWEEN_CHECKS_MAX = 0.0024
#: The verifier's kinematic tolerance for this method (relative): IPOPT may leave a
#: bound by its relaxation (bound_relax_factor 1e-10 of the bound's magnitude, plus
#: its constraint tolerance): seen 1.25e-9 on an acceleration bound.
TOLERANCE = 1e-8
#: The verifier's tolerance on this method's torques (relative): the checks hold the
#: effort at 5 points of every piece, and between them it was measured up to +0.24 %.
TORQUE_TOLERANCE = 0.003


def check_time_limit(time_limit: float) -> float:
    """``time_limit`` (s) as a float; raises InvalidRequest unless positive and finite."""
    if not (isinstance(time_limit, int | float) and np.isfinite(time_limit) and time_limit > 0):
        raise InvalidRequest(f"allowed_planning_time must be a positive finite number of "
                             f"seconds, got {time_limit!r}",
                             pointer="/options/allowed_planning_time", value=str(time_limit))
    return float(time_limit)


def _kinematic_first(problem: Problem, time_limit: float) -> Plan | None:
    """Without a warm start, a torque-limited solve starts from the kinematic optimum."""
    if time_limit <= 0:
        return None
    kin = plan(replace(problem, torque_limits=False), time_limit=time_limit)
    return kin if kin.ok else None


def _warm_start(problem: Problem, warm_start: Plan | None, deadline: float,
                info: dict[str, Any]) -> Plan | None:
    """The usable warm start (one of this problem's shape), noted in ``info``; with
    torque limits and none given, the kinematic optimum (its duration reported as
    ``info["kinematic_lower_bound"]``)."""
    warm = warm_start if warm_start is not None and warm_start.ok else None
    info["warm_start"] = warm.method if warm is not None else None
    if warm is not None and (len(warm.waypoint_times) != len(problem.waypoints)
                             or warm.dof != problem.dof):
        info.update(warm_start=None, warm_start_ignored="it does not match the problem's "
                    "waypoints or joints")
        warm = None
    if problem.torque_limits and warm is None:
        warm = _kinematic_first(problem, deadline - time.perf_counter())
        info["warm_start"] = "optimal_kinematic" if warm is not None else None
        info["kinematic_lower_bound"] = warm.duration if warm is not None else None
    if warm is not None:
        info["warm_start_duration"] = warm.duration
    return warm


def plan(problem: Problem, *, warm_start: Plan | None = None, time_limit: float = 10.0,
         extra_starts: int = 0, segments: int | None = None, graph: str = "sx") -> Plan:
    """Minimum-time plan by IPOPT, in this process (not thread-safe: use processes).

    ``warm_start``: a plan of the same problem (normally the switching plan, torque
    limited when the problem is) used as the first initial point (its duration in
    ``info["warm_start_duration"]``); without one under torque limits, the kinematic
    optimum is the start and its duration ``info["kinematic_lower_bound"]``.
    ``time_limit`` (s) bounds build plus solves: a solver that is not cached is built
    only if its estimated build time fits in what is left (else "timeout" at once,
    ``info["build_estimate"]``), IPOPT stops at the deadline (``max_wall_time`` and an
    iteration callback); ``extra_starts`` more initial points are tried and the best
    is kept. ``segments``: pieces per interval (default:
    from the warm start; ``TORQUE_SEGMENTS`` with torque limits). ``graph``: "mx" or
    "sx" for the torque-limited NLP (see ``planners.optimal.nlp.build``).
    Returns a Plan with method "optimal"; status "timeout" if the limit was reached
    before any solve succeeded.
    """
    t_start = time.perf_counter()
    time_limit = check_time_limit(time_limit)
    if graph not in ("sx", "mx"):
        raise InvalidRequest(f"graph must be 'sx' or 'mx', got {graph!r}",
                             pointer="/options/optimal_graph", value=str(graph))
    deadline = t_start + time_limit
    info: dict[str, Any] = {}
    warm = _warm_start(problem, warm_start, deadline, info)
    k = per_interval(problem, warm, segments)
    left = deadline - time.perf_counter()
    built, fresh = solver(problem, k, time_limit, graph, budget=left)
    if built is None:  # the build would not end before the deadline: not started
        layout = Layout(problem.dof, len(problem.waypoints) - 1, k)
        estimate = build_estimate(problem, layout, graph)
        info.update(build_estimate=estimate, time_left=left, solver_status="not_built",
                    segments_per_interval=k)
        return Plan.failed(METHOD, "timeout", f"building the IPOPT solver for this shape "
                           f"({layout.segments} segments, {problem.dof} joints"
                           f"{', torque limits' if problem.torque_limits else ''}) takes "
                           f"~{estimate:.3g} s here, more than the {max(left, 0.0):.3g} s left "
                           "of the time limit, allowed_planning_time (allow more, or "
                           "prebuild the shape: PHASEPLAN_PREBUILD)",
                           time.perf_counter() - t_start, **info)
    info.update(build_time=built.build_time if fresh else 0.0, solver_reused=not fresh,
                segments_per_interval=k, graph=graph if built.torque else "sx",
                ipopt_options=dict(ipopt_options(built.torque),
                                   max_wall_time=wall_bucket(time_limit)))
    if built.torque:
        info.update(torque_check_fractions=list(TORQUE_FRACTIONS),
                    torque_between_checks=TORQUE_BETWEEN_CHECKS,
                    torque_between_checks_max=TORQUE_BETWEEN_CHECKS_MAX)
    starts, notes = initial_points(problem, built.layout, warm, extra_starts)
    info.update(notes)
    runs: list[dict[str, Any]] = []
    for name, x0 in starts:
        if time.perf_counter() >= deadline:
            break
        run = solve_once(problem, x0, built, deadline)
        run["start"] = name
        runs.append(run)
    return _result(problem, built.layout, runs, info, time.perf_counter() - t_start)


def _result(problem: Problem, layout: Layout, runs: list[dict[str, Any]], info: dict[str, Any],
            elapsed: float) -> Plan:
    info["starts"] = [{k: v for k, v in r.items() if k != "x"} for r in runs]
    info["solve_time"] = float(sum(r["solve_time"] for r in runs))
    good = [r for r in runs if r["status"] == "ok"]
    if not good:
        last = runs[-1] if runs else None
        status: Status = last["status"] if last else "timeout"
        info.update(solver_status=last["solver_status"] if last else "not_started",
                    iterations=last["iterations"] if last else 0)
        reason = (f"IPOPT: {info['solver_status']}" if last else
                  f"time limit reached before the first IPOPT solve (build and warm start "
                  f"took {elapsed:.3g} s)")
        return Plan.failed(METHOD, status, reason, elapsed, **info)
    best = min(good, key=lambda r: r["duration"])
    info.update(solver_status=best["solver_status"], iterations=best["iterations"],
                best_start=best["start"])
    segs, times = to_plan(problem, layout, best["x"])
    return Plan(METHOD, "ok", segs, times, elapsed, "", info)
