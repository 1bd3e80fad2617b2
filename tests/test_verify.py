"""The independent verifier catches each kind of defect on hand-made plans."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import robots
from planners import problem as pb
from planners import request
from planners.checks.verify import verify
from planners.motion import Plan, Segment
from service.codec import verification

ARM = robots.get("puma560")
N = ARM.dof
MID = 0.5 * (ARM.min_position + ARM.max_position)
A = 0.5 * ARM.max_acceleration  # well inside the limits


def _problem(d: float = 0.1) -> pb.Problem:
    return request.build(ARM, [{"q": MID.tolist()}, {"q": (MID + d).tolist()}])


def _rest_to_rest(d: float = 0.1) -> Plan:
    """Bang-bang at a = A on every joint for a move d, synchronized per joint."""
    t = np.sqrt(d / A)  # per joint half time
    T = float(t.max())
    a = d / T**2  # all joints take T; a <= A
    s1 = Segment(0.0, T, MID.copy(), np.zeros(N), a * np.ones(N))
    q1, v1 = s1.end_state()
    s2 = Segment(T, T, q1, v1, -a * np.ones(N))
    return Plan("test", "ok", [s1, s2], [0.0, 2 * T])


def test_accepts_a_correct_plan() -> None:
    rep = verify(_rest_to_rest(), _problem())
    assert rep.ok, rep.violations
    assert rep.max_violation == 0.0
    assert verification(rep)["ok"] is True  # the JSON of the report


def test_velocity_and_acceleration_excess() -> None:
    prob = _problem()
    plan = _rest_to_rest()
    fast = Segment(0.0, 1e-3, MID.copy(), 1.1 * ARM.max_velocity, np.zeros(N))
    rep = verify(Plan("x", "ok", [fast], [0.0, 1e-3]), prob)
    assert not rep.ok and rep.max_violation == pytest.approx(0.1, rel=1e-9)
    assert any("velocity" in v for v in rep.violations)
    s = plan.segments[0]
    hard = Segment(s.t, s.duration, s.q, s.qd, 3.0 * ARM.max_acceleration)
    rep = verify(Plan("x", "ok", [hard, plan.segments[1]], plan.waypoint_times), prob)
    assert any("acceleration" in v for v in rep.violations)


def test_position_peak_inside_a_segment() -> None:
    # starts and ends inside the limits but turns around beyond the upper one
    prob = request.build(ARM, [{"q": MID.tolist()}, {"q": MID.tolist()}])
    x0 = ARM.max_position - 0.05
    v0 = np.full(N, 1.0)
    acc = -ARM.max_acceleration * 0.9
    T = 2.0 / (-acc)  # back to the start point with velocity -1
    seg = Segment(0.0, float(T[0]), x0, v0, acc)
    q_end, _ = seg.end_state()
    assert np.all(q_end <= ARM.max_position)
    rep = verify(Plan("x", "ok", [seg], [0.0, float(T[0])]), prob)
    assert any("position" in v for v in rep.violations)


def test_discontinuity_and_time_gap() -> None:
    prob = _problem()
    plan = _rest_to_rest()
    s2 = plan.segments[1]
    jumped = Segment(s2.t + 1e-3, s2.duration, s2.q + 1e-4, s2.qd, s2.qdd)
    rep = verify(Plan("x", "ok", [plan.segments[0], jumped], plan.waypoint_times), prob)
    assert not rep.ok and rep.continuity_error > 1e-5


def test_missed_waypoint_and_final_state() -> None:
    plan = _rest_to_rest(0.1)
    rep = verify(plan, _problem(0.1 + 1e-6))
    assert not rep.ok and rep.waypoint_error > 1e-7
    assert any("waypoint 1" in v for v in rep.violations)
    wrong_times = Plan("x", "ok", plan.segments, [0.0, 0.5 * plan.duration])
    assert not verify(wrong_times, _problem()).ok


def test_failed_plan_is_not_ok() -> None:
    rep = verify(Plan.failed("x", "infeasible", "no way"), _problem())
    assert not rep.ok and "no way" in rep.violations[0]


@pytest.mark.parametrize("field", ["q", "qd", "qdd", "duration"])
def test_non_finite_numbers_are_not_ok(field: str) -> None:
    # NaN compares False with every bound: the verifier must reject it outright
    plan = _rest_to_rest()
    s = plan.segments[1]
    arrays = {"q": s.q.copy(), "qd": s.qd.copy(), "qdd": s.qdd.copy()}
    if field in arrays:
        arrays[field][3] = np.nan
    duration = float("nan") if field == "duration" else s.duration
    bad = Segment(s.t, duration, arrays["q"], arrays["qd"], arrays["qdd"])
    rep = verify(Plan("x", "ok", [plan.segments[0], bad], plan.waypoint_times), _problem())
    assert not rep.ok, rep


def test_asymmetric_limits_use_the_lower_bound() -> None:
    # min_velocity/min_acceleration tighter than max: a reverse move that is
    # inside the max bounds but not the min ones fails, relative to |min|
    lim = {"max_velocity": ARM.max_velocity.tolist(),
           "min_velocity": (-0.5 * ARM.max_velocity).tolist(),
           "max_acceleration": ARM.max_acceleration.tolist(),
           "min_acceleration": (-0.25 * ARM.max_acceleration).tolist()}
    prob = request.build(ARM, [{"q": MID.tolist()}, {"q": MID.tolist()}], lim)
    slow = Segment(0.0, 1e-3, MID.copy(), -0.6 * ARM.max_velocity, np.zeros(N))
    rep = verify(Plan("x", "ok", [slow], [0.0, 1e-3]), prob)
    assert rep.max_violation == pytest.approx(0.2, rel=1e-9), rep.violations
    brake = Segment(0.0, 1e-3, MID.copy(), np.zeros(N), -0.3 * ARM.max_acceleration)
    rep = verify(Plan("x", "ok", [brake], [0.0, 1e-3]), prob)
    assert rep.max_violation == pytest.approx(0.2, rel=1e-9), rep.violations
    assert any("acceleration" in v for v in rep.violations)
