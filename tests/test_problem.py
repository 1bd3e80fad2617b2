"""problem.build: defaults, limits, hand waypoints, and validation errors that
name the waypoint, the joint, the value and the limit."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from dynamics import ik, kinematics, robots
from dynamics.errors import InfeasibleProblem, InvalidRequest, UnreachablePose
from planners import problem as pb
from planners import request

ARM = robots.get("puma560")
N = ARM.dof
MID = 0.5 * (ARM.min_position + ARM.max_position)


def _wps(*extra: dict[str, Any]) -> list[dict[str, Any]]:
    return [{"q": MID.tolist()}, *extra, {"q": (MID + 0.1).tolist()}]


def test_defaults() -> None:
    prob = request.build(ARM, _wps({"q": [None, *(MID[1:] + 0.05).tolist()]}))
    start, via, goal = prob.waypoints
    assert np.all(start.qd == 0) and np.all(goal.qd == 0)
    assert np.all(via.free_qd) and via.free_q.tolist() == [True] + [False] * (N - 1)
    assert np.allclose(prob.limits.max_velocity, ARM.max_velocity)
    assert np.allclose(prob.limits.min_acceleration, -ARM.max_acceleration)


def test_limits_override_and_scaling() -> None:
    limits = {"max_velocity": [1.0] * N, "min_velocity": [-0.5] * N}
    prob = request.build(ARM, _wps(), limits, velocity_scaling=0.5, acceleration_scaling=0.25)
    assert np.allclose(prob.limits.max_velocity, 0.5)
    assert np.allclose(prob.limits.min_velocity, -0.25)
    assert np.allclose(prob.limits.max_acceleration, 0.25 * ARM.max_acceleration)


def test_max_effort_limit_is_accepted_and_checked() -> None:
    effort = (0.5 * ARM.max_effort).tolist()
    prob = request.build(ARM, _wps(), {"max_effort": effort}, torque_limits=True)
    assert np.array_equal(prob.limits.max_effort, 0.5 * ARM.max_effort)
    assert np.array_equal(request.build(ARM, _wps()).limits.max_effort, ARM.max_effort)
    for bad in (0.0, -2.0, float("inf")):
        with pytest.raises(InvalidRequest) as exc:
            request.build(ARM, _wps(), {"max_effort": [*effort[:2], bad, *effort[3:]]})
        assert exc.value.pointer == "/limits/max_effort/2", str(exc.value)
        assert str(bad) in str(exc.value), str(exc.value)


@pytest.mark.parametrize(("wps", "limits", "kw", "pointer"), [
    ([{"q": MID.tolist()}], None, {}, "/waypoints"),
    (_wps({"q": [0.0] * (N - 1)}), None, {}, "/waypoints/1/q"),
    (_wps({"q": [0.0] * (N - 1) + [float("nan")]}), None, {}, f"/waypoints/1/q/{N - 1}"),
    (_wps({"q": [0.0] * (N - 1) + [True]}), None, {}, f"/waypoints/1/q/{N - 1}"),
    (_wps({"q": [0.0] * N, "qd": [0.0, "x"] + [0.0] * (N - 2)}), None, {}, "/waypoints/1/qd/1"),
    ([{"q": [None, *MID[1:].tolist()]}, {"q": MID.tolist()}], None, {}, "/waypoints/0/q/0"),
    (_wps({"q": [0.0] * N, "extra": 1}), None, {}, "/waypoints/1/extra"),
    (_wps(), {"max_speed": [1.0] * N}, {}, "/limits/max_speed"),
    (_wps(), {"max_velocity": [1.0] * (N - 1)}, {}, "/limits/max_velocity"),
    (_wps(), {"max_velocity": [1.0, -1.0] + [1.0] * (N - 2)}, {}, "/limits/max_velocity/1"),
    (_wps(), {"min_acceleration": [1.0] * N}, {}, "/limits/min_acceleration/0"),
    (_wps(), None, {"velocity_scaling": 0.0}, "/options/velocity_scaling"),
    (_wps(), None, {"acceleration_scaling": 1.5}, "/options/acceleration_scaling"),
    (_wps(), None, {"velocity_scaling": float("nan")}, "/options/velocity_scaling"),
    (_wps(), {"min_velocity": [0.5] * N}, {}, "/limits/min_velocity/0"),
    (_wps(), {"max_acceleration": [1.0, float("nan")] + [1.0] * (N - 2)}, {},
     "/limits/max_acceleration/1"),
    (_wps(), {"min_position": [0.0] * N, "max_position": [-1.0] * N}, {},
     "/limits/min_position/0"),
    (_wps(), [1.0], {}, "/limits"),
    (_wps({"hand": {"position": [0.1, 0.2], "angles": [0, 0, 0]}}), None, {},
     "/waypoints/1/hand/position"),
    (_wps({"hand": "x"}), None, {}, "/waypoints/1/hand"),
    ("x", None, {}, "/waypoints"),
])
def test_invalid_requests_name_the_field(wps: list[dict[str, Any]], limits: Any,
                                         kw: dict[str, Any], pointer: str) -> None:
    with pytest.raises(InvalidRequest) as exc:
        request.build(ARM, wps, limits, **kw)
    assert exc.value.pointer == pointer, str(exc.value)


def test_position_outside_limits() -> None:
    q = MID.copy()
    q[2] = ARM.max_position[2] + 0.01
    with pytest.raises(InvalidRequest) as exc:
        request.build(ARM, _wps({"q": q.tolist()}))
    e = exc.value
    assert e.pointer == "/waypoints/1/q/2"
    assert e.values["waypoint"] == 1 and e.values["joint"] == 2
    assert e.values["value"] == pytest.approx(q[2])
    assert e.values["limit"] == pytest.approx(ARM.max_position[2])


def test_velocity_above_limit() -> None:
    qd = [0.0] * N
    qd[4] = -1.01 * ARM.max_velocity[4]
    with pytest.raises(InvalidRequest) as exc:
        request.build(ARM, [{"q": MID.tolist(), "qd": qd}, {"q": MID.tolist()}])
    assert exc.value.pointer == "/waypoints/0/qd/4"
    assert exc.value.values["limit"] == pytest.approx(-ARM.max_velocity[4])


def test_braking_impossible_is_infeasible() -> None:
    q = MID.copy()
    q[0] = ARM.max_position[0] - 0.01  # 1 cm from the stop, moving towards it
    qd = [0.0] * N
    qd[0] = 0.9 * ARM.max_velocity[0]  # needs v²/(2a) = 0.32 rad to stop
    with pytest.raises(InfeasibleProblem) as exc:  # the goal MID lies behind: it must turn
        request.build(ARM, [{"q": q.tolist(), "qd": qd}, {"q": MID.tolist()}])
    assert exc.value.pointer == "/waypoints/0/qd/0"
    assert "takes 0.324 " in str(exc.value) and "0.01 away" in str(exc.value)
    # ...but a goal beyond, still moving on, is reached without turning (issue 15)
    goal, on = q.copy(), list(qd)
    goal[0] += 0.005
    request.build(ARM, [{"q": q.tolist(), "qd": qd}, {"q": goal.tolist(), "qd": on}])
    # the same velocity away from the stop is fine at the start...
    qd[0] = -qd[0]
    request.build(ARM, [{"q": q.tolist(), "qd": qd}, {"q": MID.tolist()}])
    # ...but not at a via after rest at MID: the motion must have turned beyond the stop
    with pytest.raises(InfeasibleProblem) as exc:
        request.build(ARM, _wps({"q": q.tolist(), "qd": qd}))
    assert exc.value.pointer == "/waypoints/1/qd/0"


def test_the_first_bad_waypoint_is_reported() -> None:
    """build checks all waypoints at once but reports what a waypoint-by-waypoint pass
    would: the first waypoint with a problem, a limit check before a malformed later
    waypoint, a position before a velocity of the same joint, the lowest joint first."""
    far = MID.copy()
    far[3] = ARM.max_position[3] + 0.5
    fast = [0.0] * N
    fast[1] = 2.0 * ARM.max_velocity[1]
    cases = [
        (_wps({"q": far.tolist()}, {"q": [1.0]}), InvalidRequest, "/waypoints/1/q/3"),
        (_wps({"q": MID.tolist()}, {"q": [1.0]}), InvalidRequest, "/waypoints/2/q"),
        (_wps({"q": MID.tolist(), "qd": fast}, {"q": far.tolist()}), InvalidRequest,
         "/waypoints/1/qd/1"),
        (_wps({"q": far.tolist(), "qd": fast}), InvalidRequest, "/waypoints/1/qd/1"),
        ([{"q": MID.tolist()}, {"q": far.tolist(), "qd": [0.0] * N}], InvalidRequest,
         "/waypoints/1/q/3"),
    ]
    edge = MID.copy()
    edge[0] = ARM.max_position[0] - 0.01
    toward = [0.0] * N
    toward[0] = 0.9 * ARM.max_velocity[0]
    # a segment without a motion inside the limits: after every waypoint's own checks
    cases.append((_wps({"q": edge.tolist(), "qd": toward}, {"q": MID.tolist()}),
                  InfeasibleProblem, "/waypoints/1/qd/0"))
    for k, (wps, kind, pointer) in enumerate(cases):
        with pytest.raises(kind) as exc:
            request.build(ARM, wps)
        assert exc.value.pointer == pointer, f"case {k}: {exc.value.pointer}"


def test_velocity_window_is_the_braking_bound() -> None:
    lim = pb.Limits.from_arm(ARM)
    x = ARM.max_position - 0.02
    lo, hi = pb.velocity_window(x, lim, backward=False)
    assert np.allclose(hi, np.minimum(ARM.max_velocity, np.sqrt(2 * ARM.max_acceleration * 0.02)))
    assert np.allclose(lo, -ARM.max_velocity)


def test_hand_waypoint_uses_ik_nearest_previous() -> None:
    q_goal = MID + np.array([0.2, -0.1, 0.1, 0.3, 0.2, -0.2])
    hand = kinematics.hand_state(ARM, q_goal)
    wps = [{"q": MID.tolist()},
           {"hand": {"position": hand.position.tolist(), "angles": hand.angles.tolist(),
                     "velocity": [0.01, 0.0, 0.0]}},
           {"q": MID.tolist()}]
    prob = request.build(ARM, wps)
    q = prob.waypoints[1].q
    back = kinematics.hand_state(ARM, q)
    assert np.allclose(back.position, hand.position, atol=1e-9)
    assert np.allclose(q, ik.solve(ARM, hand.position, hand.angles, near=MID)[0])
    # the resolved-rate velocity reproduces the hand velocity
    jac = kinematics.hand_coordinates_jacobian(ARM, q)
    assert np.allclose(jac @ prob.waypoints[1].qd, [0.01, 0, 0, 0, 0, 0], atol=1e-9)


def test_unreachable_hand_waypoint_has_a_pointer() -> None:
    wps = [{"q": MID.tolist()}, {"hand": {"position": [9.0, 9.0, 9.0], "angles": [0, 0, 0]}}]
    with pytest.raises(UnreachablePose) as exc:
        request.build(ARM, wps)
    assert exc.value.pointer == "/waypoints/1/hand"


@pytest.mark.parametrize(("key", "factor", "joint"), [
    ("max_velocity", 1.5, 0), ("min_velocity", 1.01, 3), ("max_position", 1.0, 2),
    ("min_position", 1.0, 5), ("max_effort", 2.0, 1)])
def test_hard_limits_may_be_tightened_never_exceeded(key: str, factor: float,
                                                     joint: int) -> None:
    """Position, velocity and effort limits are the robot's hardware: a request wider
    than the robot on one joint is limits_exceed_robot naming the joint, the field,
    the requested and the robot's value; the same limits tightened are accepted."""
    from dynamics.errors import LimitsExceedRobot

    robot = {"max_velocity": ARM.max_velocity, "min_velocity": -ARM.max_velocity,
             "max_position": ARM.max_position, "min_position": ARM.min_position,
             "max_effort": ARM.max_effort}[key]
    wide = robot.copy()
    wide[joint] = robot[joint] * factor if factor != 1.0 else robot[joint] + np.sign(
        robot[joint]) * 0.1
    with pytest.raises(LimitsExceedRobot) as exc:
        request.build(ARM, _wps(), {key: wide.tolist()})
    e = exc.value
    assert e.code == "limits_exceed_robot" and e.pointer == f"/limits/{key}/{joint}"
    assert e.values["joint"] == joint and e.values["field"] == key
    assert e.values["value"] == wide[joint] and e.values["limit"] == robot[joint]
    tight = robot * (0.5 if "velocity" in key or key == "max_effort" else 1.0)
    prob = request.build(ARM, _wps(), {key: tight.tolist()})
    assert np.array_equal(getattr(prob.limits, key), tight)


def test_acceleration_limits_are_free_planning_parameters() -> None:
    """URDF carries no acceleration limits: a request may raise them above the
    robot's nominal values (and the plan uses them)."""
    fast = (4.0 * ARM.max_acceleration).tolist()
    prob = request.build(ARM, _wps(), {"max_acceleration": fast})
    assert np.allclose(prob.limits.max_acceleration, 4.0 * ARM.max_acceleration)
    assert np.allclose(prob.limits.min_acceleration, -4.0 * ARM.max_acceleration)


def test_a_continuous_joints_position_box_is_soft() -> None:
    """A continuous joint (URDF 'continuous': no position limits) has a nominal ±2π
    box that a request may widen; its velocity stays hard, and the other joints'
    positions too."""
    from dataclasses import replace

    from dynamics.errors import LimitsExceedRobot

    j = ARM.joints[5]
    joints = (*ARM.joints[:5], replace(j, limits=replace(j.limits, continuous=True)))
    arm = replace(ARM, joints=joints)
    wide = ARM.max_position.copy()
    wide[5] += 10.0
    prob = request.build(arm, _wps(), {"max_position": wide.tolist()})
    assert prob.limits.max_position[5] == wide[5]
    wide[4] += 0.1
    with pytest.raises(LimitsExceedRobot) as exc:
        request.build(arm, _wps(), {"max_position": wide.tolist()})
    assert exc.value.pointer == "/limits/max_position/4"
