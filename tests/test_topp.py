"""The toppra baseline against closed forms, the switching planner, the verifier
and Pinocchio."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from dynamics import oracle, robots
from dynamics.errors import InvalidRequest
from planners import switching, topp
from planners.checks.verify import verify
from planners.problem import Limits, Problem, Waypoint

ARM = robots.get("puma560")
LIM = Limits.from_arm(ARM)
ZERO = np.zeros(6)
FREE = np.full(6, np.nan)


def _problem(seed: int, points: int, free_position: bool = False) -> Problem:
    rng = np.random.default_rng(seed)
    lo, hi = LIM.min_position, LIM.max_position
    qs = [lo + (hi - lo) * (0.15 + 0.7 * rng.random(6)) for _ in range(points)]
    vias = []
    for k, q in enumerate(qs[1:-1]):
        q = q.copy()
        if free_position and k == 0:
            q[2] = np.nan
        vias.append(Waypoint(q, FREE.copy()))
    return Problem(ARM, (Waypoint(qs[0], ZERO), *vias, Waypoint(qs[-1], ZERO)), LIM)


def _line_time(q0: np.ndarray, q1: np.ndarray) -> float:
    """Closed form along a straight line from rest to rest: the path speed and
    acceleration are bounded by the most restrictive joint."""
    d = np.abs(q1 - q0)
    v = float(np.min(LIM.max_velocity / np.maximum(d, 1e-300)))
    a = float(np.min(LIM.max_acceleration / np.maximum(d, 1e-300)))
    return 2 * np.sqrt(1 / a) if v * v / a >= 1 else 1 / v + v / a


@pytest.mark.parametrize("seed", [0, 1])
def test_linear_two_point_matches_the_straight_line_closed_form(seed: int) -> None:
    prob = _problem(seed, 2)
    p = topp.plan(prob, gridpoints=200)
    assert p.ok, p.reason
    exact = _line_time(prob.waypoints[0].q, prob.waypoints[1].q)
    # The grid cannot place the switch exactly: within 0.1%, never faster.
    assert exact * (1 - 1e-9) <= p.duration <= exact * 1.001, (seed, exact, p.duration)
    rep = verify(p, prob)
    assert rep.waypoint_error < 1e-12 and rep.continuity_error < 1e-12
    # Limits hold at gridpoints only; toppra's tolerance shows up here and is reported.
    assert rep.max_violation < 1e-6, rep.violations


@pytest.mark.parametrize("seed,free_position", [(2, False), (3, True)])
def test_switching_is_no_slower_than_topp(seed: int, free_position: bool) -> None:
    prob = _problem(seed, 5, free_position)
    sw = switching.plan(prob)
    where = f"seed {seed}: {[w.q.tolist() for w in prob.waypoints]}"
    for path in ("linear", "spline"):
        p = topp.plan(prob, reference=sw, path=path)
        assert p.ok, (where, path, p.reason)
        assert sw.duration <= p.duration * (1 + 1e-9), (where, path, sw.duration, p.duration)
        assert verify(p, prob).waypoint_error < 1e-9
        assert p.info["path"] == path and p.info["notes"]


def test_free_via_positions_come_from_the_reference() -> None:
    prob = _problem(3, 4, free_position=True)
    sw = switching.plan(prob)
    p = topp.plan(prob, reference=sw)
    assert p.ok, p.reason
    at_sw = sw.trajectory().at_time(np.array(sw.waypoint_times))[0]
    at_tp = p.trajectory().at_time(np.array(p.waypoint_times))[0]
    np.testing.assert_allclose(at_tp, at_sw, atol=1e-12)
    assert any("switching plan" in n for n in p.info["notes"])
    # The linear path stops at every via.
    qd = p.trajectory().at_time(np.array(p.waypoint_times))[1]
    assert np.max(np.abs(qd)) < 1e-9


def test_linear_segments_follow_the_polyline_exactly() -> None:
    prob = _problem(4, 3)
    p = topp.plan(prob, gridpoints=50)
    q0, q1, q2 = (w.q for w in prob.waypoints)
    t1 = p.waypoint_times[1]
    for s in p.segments:
        a, b = (q0, q1) if s.t < t1 - 1e-12 else (q1, q2)
        d = b - a
        for tau in (0.0, 0.5 * s.duration):
            q, qd = s.state_at(tau)
            r = q - a
            np.testing.assert_allclose(r - (r @ d / (d @ d)) * d, 0, atol=1e-12)
            np.testing.assert_allclose(qd - (qd @ d / (d @ d)) * d, 0, atol=1e-12)


def test_spline_represents_toppra_closely_and_says_so() -> None:
    prob = _problem(5, 4)
    p = topp.plan(prob, path="spline", gridpoints=60)
    assert p.ok, p.reason
    assert p.info["representation_error"] < 1e-3
    assert "two constant-acceleration segments" in p.info["representation"]
    assert len(p.segments) > 100
    assert verify(p, prob).waypoint_error < 1e-9


def test_torque_limits_hold_at_gridpoints_by_pinocchio() -> None:
    base = _problem(6, 2)
    free = topp.plan(base)
    orc = oracle.for_arm(ARM)
    peak = np.max([np.abs(orc.rnea(s.q, s.qd, s.qdd)) for s in free.segments], axis=0)
    grav = np.max([np.abs(orc.gravity(s.q)) for s in free.segments], axis=0)
    limits = replace(LIM, max_effort=np.maximum(0.5 * peak, 1.3 * grav))
    prob = replace(base, limits=limits, torque_limits=True)
    p = topp.plan(prob)
    assert p.ok, p.reason
    assert p.duration > free.duration * 1.001  # the limit binds
    # Segment starts are gridpoints; the segment's constant acceleration is toppra's.
    ratio = max(float(np.max(np.abs(orc.rnea(s.q, s.qd, s.qdd)) / limits.max_effort))
                for s in p.segments)
    assert ratio <= 1 + 1e-6, ratio


def test_failures_are_a_status() -> None:
    prob = _problem(7, 3)
    via = prob.waypoints[1]
    moving = replace(prob, waypoints=(prob.waypoints[0], Waypoint(via.q, np.full(6, 0.1)),
                                      prob.waypoints[2]))
    p = topp.plan(moving)
    assert p.status == "infeasible" and "stops at every via" in p.reason
    sideways = replace(prob, waypoints=(Waypoint(prob.waypoints[0].q, np.full(6, 0.1)),
                                        prob.waypoints[2]))
    assert topp.plan(sideways).status == "infeasible"
    assert topp.plan(sideways, path="spline").status == "infeasible"
    same = replace(prob, waypoints=(prob.waypoints[0], prob.waypoints[0]))
    assert topp.plan(same).status == "failed"


def test_bad_options_name_the_field() -> None:
    prob = _problem(0, 2)
    with pytest.raises(InvalidRequest) as err:
        topp.plan(prob, path="bezier")
    assert err.value.pointer == "/options/topp_path"
    with pytest.raises(InvalidRequest):
        topp.plan(prob, gridpoints=1)
    assert topp.plan(prob, path=None).info["path"] == "linear"


def test_importing_the_module_does_not_import_toppra() -> None:
    code = "import sys, planners.topp; print('toppra' in sys.modules, 'matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "False"]


def test_effort_below_gravity_is_infeasible_not_a_crash() -> None:
    prob = _problem(8, 2)
    weak = replace(prob, limits=replace(LIM, max_effort=LIM.max_effort * 0.01),
                   torque_limits=True)
    p = topp.plan(weak)
    assert p.status == "infeasible" and "not controllable" in p.reason
