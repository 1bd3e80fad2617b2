"""The IPOPT baseline against closed forms, the switching planner, the verifier
and Pinocchio. Few solves, small shapes (the solver cache is shared)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from dynamics import oracle, robots
from dynamics.errors import InvalidRequest
from planners import optimal, switching
from planners.checks.verify import verify
from planners.motion import chain
from planners.optimal import solver
from planners.optimal import starts as optimal_starts
from planners.problem import Limits, Problem, Waypoint

ARM = robots.get("puma560")
LIM = Limits.from_arm(ARM)
ZERO = np.zeros(6)


def _random_q(rng: np.random.Generator) -> np.ndarray:
    lo, hi = LIM.min_position, LIM.max_position
    return lo + (hi - lo) * (0.15 + 0.7 * rng.random(6))


def _problem(seed: int, points: int, *, free_position: bool = False,
             limits: Limits = LIM, torque: bool = False) -> Problem:
    rng = np.random.default_rng(seed)
    qs = [_random_q(rng) for _ in range(points)]
    vias = []
    for k, q in enumerate(qs[1:-1]):
        q = q.copy()
        if free_position and k == 1:
            q[1] = np.nan
        vias.append(Waypoint(q, np.full(6, np.nan)))
    wps = (Waypoint(qs[0], ZERO), *vias, Waypoint(qs[-1], ZERO))
    return Problem(ARM, wps, limits, torque_limits=torque)


def _rest_to_rest_time(q0: np.ndarray, q1: np.ndarray) -> float:
    """Closed form: each joint bang-(coast)-bang with symmetric limits; the slowest wins."""
    d, v, a = np.abs(q1 - q0), LIM.max_velocity, LIM.max_acceleration
    return float(np.max(np.where(d <= v * v / a, 2 * np.sqrt(d / a), d / v + v / a)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_two_point_rest_to_rest_equals_closed_form_and_switching(seed: int) -> None:
    prob = _problem(seed, 2)
    sw = switching.plan(prob)
    op = optimal.plan(prob, warm_start=sw)
    where = f"seed {seed}: q0={prob.waypoints[0].q.tolist()} q1={prob.waypoints[1].q.tolist()}"
    assert op.ok, (where, op.reason)
    exact = _rest_to_rest_time(prob.waypoints[0].q, prob.waypoints[1].q)
    assert op.duration == pytest.approx(exact, rel=1e-7), where
    assert op.duration == pytest.approx(sw.duration, rel=1e-7), where
    for plan in (sw, op):
        rep = verify(plan, prob)
        assert rep.ok, (where, plan.method, rep.violations)
    assert op.info["solver_status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    assert op.info["iterations"] > 0


def test_without_warm_start_matches_closed_form() -> None:
    prob = _problem(7, 2)
    op = optimal.plan(prob)
    assert op.ok, op.reason
    assert op.info["warm_start"] is None
    exact = _rest_to_rest_time(prob.waypoints[0].q, prob.waypoints[1].q)
    assert op.duration == pytest.approx(exact, rel=1e-7)
    assert verify(op, prob).ok


@pytest.mark.parametrize("seed,free_position", [(3, False), (4, True)])
def test_five_waypoints_switching_within_one_percent(seed: int, free_position: bool) -> None:
    prob = _problem(seed, 5, free_position=free_position)
    sw = switching.plan(prob)
    op = optimal.plan(prob, warm_start=sw, extra_starts=1)
    where = f"seed {seed}: waypoints={[(w.q.tolist(), w.qd.tolist()) for w in prob.waypoints]}"
    assert op.ok, (where, op.reason)
    rep = verify(op, prob)
    assert rep.ok, (where, rep.violations)
    assert len(op.info["starts"]) == 2
    # Warm-started from the switching plan, IPOPT never ends worse than it.
    assert op.duration <= sw.duration * (1 + 1e-7), where
    assert sw.duration <= 1.01 * op.duration, (where, sw.duration, op.duration)


def _tight_effort(prob: Problem, plan_: optimal.Plan) -> np.ndarray:
    """Effort limits at half the kinematic plan's peak torques, but above gravity."""
    orc = oracle.for_arm(ARM)
    peak, grav = np.zeros(6), np.zeros(6)
    for s in plan_.segments:
        for tau in (0.0, s.duration):
            q, qd = s.state_at(tau)
            peak = np.maximum(peak, np.abs(orc.rnea(q, qd, s.qdd)))
            grav = np.maximum(grav, np.abs(orc.gravity(q)))
    return np.maximum(0.5 * peak, 1.3 * grav)


def test_torque_limited_node_torques_within_limits_by_pinocchio() -> None:
    kin = _problem(11, 2)
    sw = switching.plan(kin)
    limits = replace(LIM, max_effort=_tight_effort(kin, sw))
    prob = replace(kin, limits=limits, torque_limits=True)
    op = optimal.plan(prob, warm_start=sw, time_limit=120.0)  # the build: seconds
    assert op.ok, op.reason
    assert op.info["warm_start_duration"] == pytest.approx(sw.duration)
    # The limit binds: the dynamically feasible optimum is slower than the kinematic one.
    assert op.duration > sw.duration * 1.001
    rep = verify(op, prob, torque_tol=optimal.TORQUE_TOLERANCE)  # its checks: 5 per piece
    assert rep.ok, rep.violations
    orc = oracle.for_arm(ARM)
    worst = 0.0
    for s in op.segments:
        for frac in optimal.TORQUE_FRACTIONS:  # segment start, middle, end
            q, qd = s.state_at(frac * s.duration)
            worst = max(worst, float(np.max(np.abs(orc.rnea(q, qd, s.qdd)) / limits.max_effort)))
    assert worst <= 1 + 1e-6, worst
    assert worst > 1 - 1e-3  # and it is active somewhere
    # Between the check points (65 per segment): with quarter points and the Bézier hull
    # this case stays within 1e-6 (measured); start/middle/end checks reached +2.5%.
    between = 0.0
    for s in op.segments:
        qs, qds = s.state_at(np.linspace(0.0, s.duration, 65))
        for q, qd in zip(qs, qds, strict=True):
            between = max(between, float(np.max(np.abs(orc.rnea(q, qd, s.qdd))
                                                / limits.max_effort)))
    assert between <= 1 + 5e-3, (between, [(s.t, s.duration) for s in op.segments])


def test_second_request_reuses_the_solver() -> None:
    prob = _problem(0, 2)
    optimal.plan(prob, segments=5)
    again = optimal.plan(_problem(1, 2), segments=5)
    assert again.ok and again.info["solver_reused"] and again.info["build_time"] == 0.0


def test_tiny_time_limit_times_out() -> None:
    prob = _problem(5, 5)
    p = optimal.plan(prob, time_limit=1e-4, segments=24)
    assert p.status == "timeout" and not p.segments
    assert "time limit" in p.reason
    assert p.info["solver_status"] == "not_built"  # the build counts: it could not fit
    # Once the solver for this limit's bucket is built (here ahead of the request, as
    # PHASEPLAN_PREBUILD does), IPOPT itself is stopped at the deadline: this shape
    # needs ~100 iterations of ~1 ms from the three-phase start. 50 ms leaves room for
    # building the first guess on a loaded machine (seen: 18 ms).
    solver.solver(prob, 24, 0.05)
    p = optimal.plan(prob, time_limit=0.05, segments=24)
    assert p.status == "timeout", p.info
    assert p.info["solver_reused"]
    assert p.info["solver_status"] in ("User_Requested_Stop", "Maximum_WallTime_Exceeded")


def test_subprocess_kills_a_solve_that_ignores_the_limit() -> None:
    # Building the inlined-SX torque NLP takes seconds and cannot be interrupted
    # in-process; the parent kills the worker at time_limit + grace.
    prob = replace(_problem(6, 5), torque_limits=True)
    p = optimal.plan_in_subprocess(prob, time_limit=0.3, grace=0.3, graph="sx", segments=24,
                                   warm_start=None)
    assert p.status == "timeout", p.reason
    # the child does not even start a build estimated beyond the limit (issue 17); the
    # kill is the safety net for a build the estimate misjudges
    assert p.info["solver_status"] in ("killed", "not_built")


def test_subprocess_returns_the_in_process_answer() -> None:
    prob = _problem(2, 2)
    here = optimal.plan(prob, segments=5)
    there = optimal.plan_in_subprocess(prob, segments=5, time_limit=30.0)
    assert there.ok, there.reason
    assert there.duration == pytest.approx(here.duration, rel=1e-9)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_time_limit_names_the_field(bad: float) -> None:
    with pytest.raises(InvalidRequest) as err:
        optimal.plan(_problem(0, 2), time_limit=bad)
    assert err.value.pointer == "/options/allowed_planning_time"


def test_polish_removes_waypoint_miss() -> None:
    prob = _problem(8, 3)
    lay = optimal.Layout(6, 2, 4)
    x = optimal_starts.x_three_phase(prob, lay)
    h, a, _, _ = lay.split(x)
    a_bad = a + 1e-7  # a miss of ~1e-7 at every waypoint
    fixed = optimal.polish(prob, lay, h, a_bad)
    segs = chain(prob.waypoints[0].q, prob.waypoints[0].qd, h, fixed)
    q_end, qd_end = segs[-1].end_state()
    assert np.max(np.abs(q_end - prob.waypoints[-1].q)) < 1e-12
    assert np.max(np.abs(qd_end)) < 1e-12


def test_a_mismatched_warm_start_is_ignored_not_fatal() -> None:
    prob = _problem(9, 3)
    other = switching.plan(_problem(9, 2))
    op = optimal.plan(prob, warm_start=other, segments=5)
    assert op.ok, op.reason
    assert op.info["warm_start"] is None and "warm_start_ignored" in op.info
    assert verify(op, prob).ok


def test_prebuild_makes_the_first_torque_request_reuse_the_solver() -> None:
    assert optimal.prebuild(ARM, 2, time_limit=25.0) > 0
    assert optimal.prebuild(ARM, 2, time_limit=25.0) == 0.0
    kin = _problem(13, 2)
    sw = switching.plan(kin)
    p = optimal.plan(replace(kin, torque_limits=True), warm_start=sw, time_limit=25.0)
    assert p.ok and p.info["solver_reused"], p.info
