"""The comparison table: hand-checkable distances, the verifier's numbers passed
through unchanged, JSON-ready rows, ratios to the best."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

from dynamics import robots
from dynamics.kinematics import hand_state
from planners import optimal, switching, topp
from planners.checks import compare
from planners.checks.verify import verify
from planners.motion import Plan, Segment
from planners.problem import Limits, Problem, Waypoint
from service.codec import comparison as comparison_json
from tests.reference import deviation as ref_deviation

ARM = robots.get("puma560")
LIM = Limits.from_arm(ARM)


def _problem() -> Problem:
    rng = np.random.default_rng(12)
    lo, hi = LIM.min_position, LIM.max_position
    qs = [lo + (hi - lo) * (0.2 + 0.6 * rng.random(6)) for _ in range(3)]
    return Problem(ARM, (Waypoint(qs[0], np.zeros(6)), Waypoint(qs[1], np.full(6, np.nan)),
                         Waypoint(qs[2], np.zeros(6))), LIM)


def test_polyline_distance_hand_checked() -> None:
    vertices = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    points = np.array([[1.0, 1.0], [3.0, 1.0], [-1.0, 0.0], [2.0, 3.0], [1.5, 0.0]])
    np.testing.assert_allclose(ref_deviation.polyline_distance(points, vertices),
                               [1.0, 1.0, 1.0, 1.0, 0.0], atol=1e-15)


def test_rows_are_json_ready_and_carry_the_verifier_numbers() -> None:
    prob = _problem()
    sw = switching.plan(prob)
    plans = {"switching": sw, "optimal": optimal.plan(prob, warm_start=sw),
             "topp": topp.plan(prob, reference=sw),
             "broken": Plan.failed("broken", "failed", "on purpose")}
    comp = compare.compare(plans, prob)
    out = comparison_json(comp)
    json.dumps(out, allow_nan=False)
    rows = {r["method"]: r for r in out["rows"]}
    assert list(rows) == list(plans)
    best = min(p.duration for p in plans.values() if p.ok)
    assert out["best_duration"] == pytest.approx(best)
    assert rows[out["best"]]["duration_ratio"] == pytest.approx(1.0)
    for name, plan in plans.items():
        row = rows[name]
        assert row["status"] == plan.status
        if not plan.ok:
            assert row["duration"] is None and row["duration_ratio"] is None
            assert row["reason"] == "on purpose"
            continue
        rep = verify(plan, prob)
        assert row["max_violation"] == rep.max_violation and row["verified"] == rep.ok
        assert row["duration_ratio"] == pytest.approx(plan.duration / best)
        assert row["duration_ratio"] >= 1.0
    # The stop-at-every-corner linear TOPP plan lies on the polyline; the others do not.
    assert rows["topp"]["joint_deviation"] < 1e-9
    assert rows["topp"]["hand_deviation"] < 1e-3  # the hand path is sampled (100 per piece)
    assert rows["switching"]["joint_deviation"] > 1e-3
    table = compare.format_table(comp)
    for name in plans:
        assert name in table
    assert "max violation" in table.splitlines()[0]


def test_hand_deviation_of_a_known_detour() -> None:
    """A straight joint move, then a detour of one joint and back: the plan's
    hand deviation is the detour's largest hand distance from the straight path."""
    prob = _problem()
    q0 = prob.waypoints[0].q
    q1 = q0.copy()
    q1[0] += 0.3
    # 2 s along the line at constant speed, waypoints at both ends; joint 2 bulges.
    seg = [Segment(0.0, 1.0, q0, np.r_[0.3, 0.2, 0, 0, 0, 0], np.r_[0, -0.4, 0, 0, 0, 0])]
    plan = Plan("detour", "ok", seg, [0.0, 1.0])
    joint_dev, hand_dev = compare.deviations(plan, prob)
    # The joint detour peaks at tau = 0.5: q2 offset 0.2*0.5 - 0.2*0.25 = 0.05 rad.
    assert joint_dev == pytest.approx(0.05, rel=1e-9)
    # Hand: recompute independently at a finer resolution (2001 samples of both).
    end = seg[0].end_state()[0]
    line = q0 + np.linspace(0, 1, 2001)[:, None] * (end - q0)
    hand_line = hand_state(ARM, line).position
    hand = hand_state(ARM, seg[0].state_at(np.linspace(0, 1, 2001))[0]).position
    fine = float(np.max(_slow_polyline_distance(hand, hand_line)))
    assert fine > 1e-2
    assert hand_dev == pytest.approx(fine, abs=1e-5)


def test_torque_ratio_against_pinocchio() -> None:
    """The verifier's max_torque_ratio under torque limits (33 samples per segment plus
    the bound between them) is at least Pinocchio's largest |tau| / effort on 65 points
    per segment and within 3e-4 of it (1.2e-4 measured; without torque limits: 5 samples,
    within 1 %);
    under torque limits a plan over the effort is not ok, within it is; comparison
    rows carry the ratio."""
    from dataclasses import replace

    from dynamics import oracle

    prob = _problem()
    sw = switching.plan(prob)
    orc = oracle.for_arm(ARM)
    peak = np.zeros(6)
    for s in sw.segments:
        for frac in np.linspace(0.0, 1.0, 65):
            q, qd = s.state_at(frac * s.duration)
            peak = np.maximum(peak, np.abs(orc.rnea(q, qd, s.qdd)))
    want = float(np.max(peak / LIM.max_effort))
    dense = verify(sw, replace(prob, torque_limits=True))  # dense under torque limits
    assert want <= dense.max_torque_ratio <= want * (1 + 3e-4), (dense.max_torque_ratio, want)
    sparse = verify(sw, prob)  # informational without them: 5 samples and the bound
    assert want <= sparse.max_torque_ratio <= want * 1.01, (sparse.max_torque_ratio, want)
    tight = replace(prob, limits=replace(LIM, max_effort=peak / 1.25), torque_limits=True)
    bad = verify(sw, tight)
    assert not bad.ok and bad.max_torque_ratio == pytest.approx(1.25, rel=2e-4)
    assert any("torque of joint" in v for v in bad.violations), bad.violations
    loose = replace(tight, limits=replace(LIM, max_effort=2 * peak))
    assert verify(sw, loose).ok
    row = compare.compare({"switching": sw}, tight).rows[0]
    assert row.torque_ratio == pytest.approx(1.25, rel=2e-4)
    assert "torque ratio" in compare.format_table(compare.compare({"switching": sw}, tight))


def _slow_polyline_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Reference: one segment at a time, every point against every segment."""
    best = np.full(len(points), np.inf)
    for a, b in itertools.pairwise(vertices):
        d = b - a
        s = np.clip((points - a) @ d / max(float(d @ d), 1e-300), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(points - a - s[:, None] * d, axis=1))
    return best


@pytest.mark.parametrize("seed", range(6))
def test_pruned_polyline_distance_equals_every_segment(seed: int,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """The k-d-tree-pruned distance (and its max) is the all-segments distance, also
    when few neighbours force the exact fallback and for degenerate segments."""
    rng = np.random.default_rng(seed)
    dim = (2, 3, 6)[seed % 3]
    walk = np.cumsum(rng.normal(size=(300, dim)) * rng.choice([0.0, 0.01, 0.1], (300, 1)), 0)
    walk[50:55] = walk[50]  # repeated vertices: zero-length segments
    points = walk[rng.integers(0, 300, 400)] + rng.normal(size=(400, dim)) * 0.05
    ref = _slow_polyline_distance(points, walk)
    for neighbours in (16, 2):
        monkeypatch.setattr(ref_deviation, "_NEIGHBOURS", neighbours)
        got = ref_deviation.polyline_distance(points, walk)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-15,
                                   err_msg=f"seed={seed} neighbours={neighbours}")
        assert ref_deviation.max_polyline_distance(points, walk) == pytest.approx(
            float(np.max(ref)), rel=1e-12), f"seed={seed} neighbours={neighbours}"


def test_switching_deviations_match_a_dense_independent_grid() -> None:
    """The plan's deviations against an independent computation: hand positions from
    Pinocchio (not our kinematics) at the same times, every segment evaluated; and
    a 4x denser time grid bounds them from above within the sampling error."""
    from dynamics import oracle

    prob = _problem()
    plan = switching.plan(prob)
    joint_dev, hand_dev = compare.deviations(plan, prob)
    orc = oracle.for_arm(ARM)
    traj = plan.trajectory()
    vertices = traj.at_time(np.asarray(plan.waypoint_times, float))[0]
    s = np.linspace(0.0, 1.0, compare.HAND_PATH_SAMPLES + 1)[:-1]
    line = np.concatenate([a + s[:, None] * (b - a) for a, b in itertools.pairwise(vertices)]
                          + [vertices[-1:]])

    def hand(qs: np.ndarray) -> np.ndarray:
        return np.array([np.asarray(orc.hand_transform(q))[:3, 3] for q in qs])

    hand_line = hand(line)
    same = traj.at_time(compare._sample_times(plan))[0]
    assert joint_dev == pytest.approx(
        float(np.max(_slow_polyline_distance(same, vertices))), rel=1e-12)
    assert hand_dev == pytest.approx(
        float(np.max(_slow_polyline_distance(hand(same), hand_line))), rel=1e-9, abs=1e-12)
    dense = traj.at_time(np.linspace(0.0, plan.duration, 4 * compare.TIME_SAMPLES + 1))[0]
    fine = float(np.max(_slow_polyline_distance(hand(dense), hand_line)))
    assert hand_dev <= fine + 1e-12
    assert hand_dev == pytest.approx(fine, rel=1e-3)


@pytest.mark.parametrize("seed", range(6))
def test_compiled_max_distance_equals_every_segment(seed: int) -> None:
    """The compiled early-break maximum (``compare_kernels``) is the all-segments
    maximum: random walks with repeated vertices, points near and far."""
    from planners.checks import deviation as compare_kernels

    rng = np.random.default_rng(100 + seed)
    dim = (2, 3, 6)[seed % 3]
    walk = np.cumsum(rng.normal(size=(200, dim)) * rng.choice([0.0, 0.01, 0.1], (200, 1)), 0)
    walk[20:25] = walk[20]
    for few in (walk[:2], walk[:5], walk):
        points = few[rng.integers(0, len(few), 300)] + rng.normal(size=(300, dim)) * 0.05
        ref = float(np.max(_slow_polyline_distance(points, few)))
        got = compare_kernels.max_polyline_distance(points, few)
        assert got == pytest.approx(ref, rel=1e-12, abs=1e-15), f"seed={seed} V={len(few)}"


@pytest.mark.parametrize("name", ["puma560", "stanford", "ur5", "panda"])
def test_compiled_hand_points_match_pinocchio(name: str) -> None:
    """``compare_kernels.hand_points`` (tool-inwards products) against Pinocchio's hand
    frame, on every built-in arm (the Stanford arm has a prismatic joint); and the
    compiled positions against ``Trajectory.at_time``."""
    from dynamics import oracle
    from planners.checks import deviation as compare_kernels

    arm = robots.get(name)
    rng = np.random.default_rng(7)
    lo, hi = arm.min_position, arm.max_position
    qs = lo + (hi - lo) * rng.random((20, arm.dof))
    orc = oracle.for_arm(arm)
    ref = np.array([np.asarray(orc.hand_transform(q))[:3, 3] for q in qs])
    np.testing.assert_allclose(compare_kernels.hand_points(arm, qs), ref, atol=1e-12,
                               err_msg=name)
    prob = _problem()
    plan = switching.plan(prob)
    times = np.r_[compare._sample_times(plan), plan.waypoint_times, plan.duration + 1.0]
    np.testing.assert_allclose(compare_kernels.positions(plan, times),
                               plan.trajectory().at_time(times)[0], rtol=0, atol=1e-14)
