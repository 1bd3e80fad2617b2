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

toppra's wrapper (constraints, parametrization, ``ToppFailure``) is in
:mod:`planners.topp.adapter`, the two paths in :mod:`planners.topp.paths`.
"""

from __future__ import annotations

import time

import numpy as np

from dynamics.errors import InvalidRequest
from planners.motion import Plan
from planners.problem import Problem
from planners.topp.adapter import METHOD, SOLVER, ToppFailure
from planners.topp.paths import linear, spline

PATHS = ("linear", "spline")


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
    return np.where(np.isnan(q), problem.filled()[0], q), qd, notes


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
        runner = linear if kind == "linear" else spline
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
