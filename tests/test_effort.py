"""Effort-limited switching plans against independent answers: the closed form of
a vertical prismatic joint lifting a mass, Pinocchio's torques (built independently
from the same parameters) densely along seeded random plans of every built-in arm
and the real URDF arms, the kinematic verifier, IPOPT's torque-limited optimum, and
the bad inputs of torque-limited requests."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from dynamics import oracle, robots
from dynamics.errors import InfeasibleProblem, InvalidRequest
from dynamics.model import Arm
from dynamics.robots import urdf, user
from planners import optimal, request, switching
from planners.checks.verify import verify
from planners.motion import Plan, Trajectory

G = 9.81
URDF = Path(__file__).parent / "data" / "urdf"


def _lifter(mass: float, force: float) -> Arm:
    """One vertical prismatic joint (DH: along z0, gravity -z) carrying ``mass``."""
    return user.arm_from_dh_table("lifter", [{
        "type": "prismatic", "mass": mass, "max_effort": force, "max_velocity": 1e3,
        "max_acceleration": 1e4, "min_position": 0.0, "max_position": 5.0}])


@pytest.mark.parametrize(("start", "goal"), [(0.5, 2.0), (2.0, 0.5)])
def test_vertical_lift_matches_the_closed_form(start: float, goal: float) -> None:
    """Rest to rest under |F| <= F_max: upward, accelerate at (F - m g)/m and brake at
    (F + m g)/m; downward, the mirror. T = v/a1 + v/a3 with v² = 2 L a1 a3/(a1 + a3)."""
    m, f = 3.0, 50.0
    arm = _lifter(m, f)
    prob = request.build(arm, [{"q": [start]}, {"q": [goal]}], torque_limits=True)
    plan = switching.plan(prob)
    assert plan.ok, plan.reason
    up, down = (f - m * G) / m, (f + m * G) / m
    a1, a3 = (up, down) if goal > start else (down, up)
    length = abs(goal - start)
    v = math.sqrt(2.0 * length * a1 * a3 / (a1 + a3))
    assert plan.duration == pytest.approx(v / a1 + v / a3, rel=1e-9)
    first, last = plan.segments[0], plan.segments[-1]
    assert abs(first.qdd[0]) == pytest.approx(a1, rel=1e-9)
    assert abs(last.qdd[0]) == pytest.approx(a3, rel=1e-9)
    assert verify(plan, prob).ok


def _pinocchio_ratio(arm: Arm, plan: Plan, effort: np.ndarray, per: int = 101) -> float:
    """max |tau| / effort by Pinocchio's RNEA at ``per`` points of every segment."""
    orc = oracle.for_arm(arm)
    worst = 0.0
    for s in plan.segments:
        for tau in np.linspace(0.0, s.duration, per):
            q, qd = s.state_at(tau)
            worst = max(worst, float(np.max(np.abs(orc.rnea(q, qd, s.qdd)) / effort)))
    return worst


def _random_problem(arm: Arm, rng: np.random.Generator, waypoints: int,
                    scaling: float = 1.0) -> dict[str, Any]:
    lo, hi = arm.min_position, arm.max_position
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    wps = [{"q": (mid + rng.uniform(-0.6, 0.6, arm.dof) * half).tolist()}
           for _ in range(waypoints)]
    return {"waypoints": wps, "limits": {"max_acceleration": (10 * arm.max_acceleration).tolist()},
            "effort_scaling": scaling}


def _arms() -> list[Arm]:
    arms = [robots.get(n) for n in ("puma560", "stanford", "ur5", "panda")]
    arms.append(urdf.arm_from_urdf_file("ur5_gripper", URDF / "ur5_gripper.urdf"))
    return arms


@pytest.mark.parametrize("arm", _arms(), ids=lambda a: a.name)
def test_random_plans_keep_every_torque_by_pinocchio(arm: Arm) -> None:
    """Seeded 2-5 waypoint moves (free vias, acceleration limits widened tenfold so
    that the effort binds, effort_scaling 1 and 0.9): every plan verifies, and
    Pinocchio's torques at 101 points per segment stay within effort_scaling x
    max_effort to 1e-6; the effort binds on some of them (others are velocity
    limited)."""
    rng = np.random.default_rng([77, arm.dof])
    used = []
    for k in range(4):
        req = _random_problem(arm, rng, 2 + k, scaling=(1.0, 0.9)[k % 2])
        prob = request.build(arm, req["waypoints"], req["limits"], torque_limits=True,
                             effort_scaling=req["effort_scaling"])
        plan = switching.plan(prob)
        where = f"{arm.name} case {k}: {req}"
        assert plan.ok, (where, plan.reason)
        rep = verify(plan, prob)
        assert rep.ok, (where, rep.violations)
        ratio = _pinocchio_ratio(arm, plan, prob.limits.max_effort)
        assert ratio <= prob.effort_scaling * (1 + 1e-6), (where, ratio)
        used.append(ratio / prob.effort_scaling)
    assert max(used) >= 0.995, used  # the effort binds somewhere (durations to 0.1 %)


def test_default_limits_keep_the_panda_and_stanford_within_effort() -> None:
    """With their default limits the kinematic plans of the Panda and the Stanford
    arm exceed their effort on some seeded moves; with torque_limits none does."""
    for name in ("panda", "stanford"):
        arm = robots.get(name)
        rng = np.random.default_rng(5)
        over = 0
        for _ in range(6):
            wps = _random_problem(arm, rng, 4)["waypoints"]
            kin = request.build(arm, wps)
            over += _pinocchio_ratio(arm, switching.plan(kin), arm.max_effort, 21) > 1.0
            prob = request.build(arm, wps, torque_limits=True)
            plan = switching.plan(prob)
            assert plan.ok and verify(plan, prob).ok, (name, wps)
            assert _pinocchio_ratio(arm, plan, arm.max_effort) <= 1 + 1e-6, (name, wps)
        assert over > 0, name  # the kinematic plans did exceed: the test can fail


@pytest.mark.parametrize("seed", [3])
def test_never_shorter_than_the_ipopt_optimum(seed: int) -> None:
    """IPOPT with torque limits, warm-started from the switching plan (which it may
    only improve), is at most as long; the switching plan is within 5 % of it."""
    arm = robots.get("puma560")
    req = _random_problem(arm, np.random.default_rng(seed), 3)
    prob = request.build(arm, req["waypoints"], req["limits"], torque_limits=True)
    ours = switching.plan(prob)
    best = optimal.plan(prob, warm_start=ours, time_limit=120.0)
    assert best.ok, best.reason
    assert best.duration <= ours.duration * (1 + 1e-6)
    assert ours.duration <= 1.05 * best.duration, (ours.duration, best.duration)


def test_gravity_beyond_the_effort_at_a_waypoint_is_infeasible() -> None:
    arm = _lifter(10.0, 50.0)  # gravity needs 98.1 N > 50 N
    with pytest.raises(InfeasibleProblem) as exc:
        request.build(arm, [{"q": [0.5]}, {"q": [1.0]}], torque_limits=True)
    e = exc.value
    assert e.pointer == "/waypoints/0" and e.values["joint"] == 0
    assert e.values["gravity"] == pytest.approx(10.0 * G) and e.values["limit"] == 50.0
    request.build(arm, [{"q": [0.5]}, {"q": [1.0]}])  # without torque limits: fine


def test_effort_scaling_counts_against_gravity() -> None:
    arm = _lifter(4.0, 50.0)  # gravity 39.2 N: within 50, not within 0.7 x 50
    request.build(arm, [{"q": [0.5]}, {"q": [1.0]}], torque_limits=True)
    with pytest.raises(InfeasibleProblem):
        request.build(arm, [{"q": [0.5]}, {"q": [1.0]}], torque_limits=True,
                      effort_scaling=0.7)


def test_a_robot_without_effort_limits_needs_them_in_the_request() -> None:
    arm = user.arm_from_dh_table("vague", [{"a": 0.3, "mass": 1.0}, {"a": 0.2, "mass": 0.5}])
    wps = [{"q": [0.0, 0.0]}, {"q": [0.5, 0.5]}]
    with pytest.raises(InvalidRequest) as exc:
        request.build(arm, wps, torque_limits=True)
    assert exc.value.pointer == "/limits/max_effort" and exc.value.values["joints"] == [0, 1]
    prob = request.build(arm, wps, {"max_effort": [5.0, 2.0]}, torque_limits=True)
    plan = switching.plan(prob)
    assert plan.ok and verify(plan, prob).ok
    assert not arm.joints[0].limits.hard()["effort"]


@pytest.mark.parametrize("value", [0.0, -0.5, 1.5, float("nan")])
def test_effort_scaling_outside_zero_one_is_refused(value: float) -> None:
    with pytest.raises(InvalidRequest) as exc:
        request.build(robots.get("puma560"), [{"q": [0.0] * 6}, {"q": [0.1] * 6}],
                      torque_limits=True, effort_scaling=value)
    assert exc.value.pointer == "/options/effort_scaling"


@pytest.mark.parametrize(("points", "seed"), [(2, 3), (2, 5), (5, 2)])
def test_effort_just_above_gravity_still_plans(points: int, seed: int) -> None:
    """Effort at half the kinematic plan's peak torques (at least 1.3x gravity along
    it): the torques fall slowly as the motion slows (gravity does not scale), and the
    plan is still found and verified (these found none before the search's growth
    doubled its steps)."""
    from benchmarks import bench_baselines as bb
    from planners.problem import Limits

    arm = robots.get("puma560")
    kin = bb._problem(arm, Limits.from_arm(arm), seed, points)
    prob = bb._tight(kin, switching.plan(kin))
    plan = switching.plan(prob)
    assert plan.ok, plan.reason
    assert verify(plan, prob).ok
    assert _pinocchio_ratio(arm, plan, prob.limits.max_effort) <= 1 + 1e-6


@pytest.mark.parametrize(("name", "seed"), [("puma560", 3), ("stanford", 3), ("stanford", 5)])
def test_rest_to_rest_on_the_line_is_as_fast_as_toppra(name: str, seed: int) -> None:
    """Tight effort (bench_baselines' set), rest to rest: the segment is retimed on
    its straight line (the phase plane in the path coordinate), and lands within
    1 % of toppra's TOPP on the same line (which checks only its gridpoints), while
    Pinocchio's torques at 101 points of every piece stay within the effort. The
    gentle profiles alone were 13-39 % slower on the two Stanford cases."""
    from benchmarks import bench_baselines as bb
    from planners import topp
    from planners.problem import Limits

    arm = robots.get(name)
    kin = bb._problem(arm, Limits.from_arm(arm), seed, 2)
    prob = bb._tight(kin, switching.plan(kin))
    plan = switching.plan(prob)
    assert plan.ok, plan.reason
    assert plan.info["effort"]["straight_segments"] == 1
    assert verify(plan, prob).ok
    assert _pinocchio_ratio(arm, plan, prob.limits.max_effort) <= 1 + 1e-6
    ref = topp.plan(prob, reference=plan, path="linear")
    assert ref.ok, ref.reason
    assert 0.995 * ref.duration <= plan.duration <= 1.01 * ref.duration, (
        plan.duration, ref.duration)


def test_a_worse_round_does_not_end_the_rounds() -> None:
    """PUMA 560, the tight 5-waypoint set's seed 1: the second round's plan is longer
    than the first (6.71 s vs 6.63 s), the third shorter (6.42 s). The rounds used to
    end at the worse one (6.635 s answered; IPOPT's torque-limited optimum 5.93 s, run
    beside it in benchmarks/bench_baselines.py: 11.9 % -> 7.5 % longer). The plan is
    the third round's, certified: verified, and within the effort by Pinocchio."""
    from benchmarks import bench_baselines as bb
    from planners.problem import Limits

    arm = robots.get("puma560")
    kin = bb._problem(arm, Limits.from_arm(arm), 1, 5)
    prob = bb._tight(kin, switching.plan(kin))
    ours = switching.plan(prob)
    assert ours.ok and verify(ours, prob).ok, ours.reason
    rounds = ours.info["effort"]["rounds"]
    assert len(rounds) == 3 and rounds[1] > rounds[0] > rounds[2], rounds
    assert ours.duration < rounds[0], (ours.duration, rounds)
    assert _pinocchio_ratio(arm, ours, prob.limits.max_effort, per=21) <= 1 + 1e-6


@pytest.mark.parametrize("seed", [2, 3])
def test_near_gravity_the_arm_may_stop_at_free_vias(seed: int) -> None:
    """Stanford arm, 5 waypoints with free via velocities, effort just above gravity:
    the velocities chosen for the capacities could not be made at all (seed 3: 422
    before) or only slowly (seed 2: 19.6 s moving through the vias, 10.7 s stopping);
    the plan stops at the vias, its segments straight, and holds the effort by
    Pinocchio at 101 points of every piece."""
    from benchmarks import bench_baselines as bb
    from planners.problem import Limits

    arm = robots.get("stanford")
    kin = bb._problem(arm, Limits.from_arm(arm), seed, 5)
    prob = bb._tight(kin, switching.plan(kin))
    plan = switching.plan(prob)
    assert plan.ok, plan.reason
    assert plan.info["search"]["stops_at_vias"]
    assert plan.info["effort"]["straight_segments"] >= 3
    assert verify(plan, prob).ok
    assert _pinocchio_ratio(arm, plan, prob.limits.max_effort, per=21) <= 1 + 1e-6
    _, qd, _ = Trajectory(plan).at_time(np.asarray(plan.waypoint_times[1:-1]))
    assert np.abs(qd).max() <= 1e-9  # at rest at every via


def test_a_kinematic_plan_beyond_the_arms_effort_is_replanned_within_it() -> None:
    """The effort is hard: a default-limits Panda request whose kinematic switching
    plan demands more than max_effort (Pinocchio) is planned with torque limits by
    the pipeline (what the service, CLI and ``planners.plan`` answer), says so, and
    holds the effort by Pinocchio; a plan over the effort is never ok."""
    import planners
    from benchmarks.bench_effort import _exceeding
    from planners import pipeline

    arm = robots.get("panda")
    wps = _exceeding(arm)
    kinematic = switching.plan(request.build(arm, wps))
    assert _pinocchio_ratio(arm, kinematic, arm.max_effort, 21) > 1.0  # the premise
    assert verify(kinematic, request.build(arm, wps)).ok  # within its kinematic limits
    assert not verify(kinematic, request.build(arm, wps), hard_effort=True).ok  # not the arm's
    res = planners.plan("panda", wps)
    plan = res.plans["switching"]
    assert plan.ok, plan.reason
    assert plan.info["effort"]["enforced"]["ratio"] > 1.0
    assert res.problem.torque_limits
    assert res.results["switching"].verification.ok
    assert _pinocchio_ratio(arm, plan, arm.max_effort) <= 1 + 1e-6
    assert plan.duration >= kinematic.duration * (1 - 1e-9)  # the box still holds
    # within the effort already: planned as asked, nothing enforced
    easy = pipeline.run(request.build(robots.get("puma560"),
                                      [{"q": [0.0] * 6}, {"q": [0.5] * 6}]))
    assert not easy.problem.torque_limits
    assert "enforced" not in easy.plans["switching"].info.get("effort", {})



def test_a_nominal_effort_is_not_enforced() -> None:
    """A DH row without max_effort gets a nominal one (500 N, for reports): not the
    robot's, so a kinematic plan beyond it (a 100 kg lift needs ~981 N) is answered
    as asked, ok, nothing enforced; with the effort given in the row it is replanned."""
    from planners import pipeline

    def lift(row: dict[str, Any]) -> Arm:
        return user.arm_from_dh_table("lift", [{
            "type": "prismatic", "mass": 100.0, "max_velocity": 1.0, "max_acceleration": 2.0,
            "min_position": 0.0, "max_position": 2.0, **row}])

    wps = [{"q": [0.2]}, {"q": [1.5]}]
    nominal = pipeline.run(request.build(lift({}), wps))
    plan = nominal.plans["switching"]
    assert plan.ok and "enforced" not in plan.info.get("effort", {})
    assert nominal.results["switching"].verification.max_torque_ratio > 1.0
    known = pipeline.run(request.build(lift({"max_effort": 1100.0}), wps))  # < 981 + 200 N
    assert known.plans["switching"].ok
    assert known.plans["switching"].info["effort"]["enforced"]["ratio"] > 1.0
