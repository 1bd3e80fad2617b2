"""The compiled verifier (``planners.checks.verify`` with ``checks.fast``) against its
numpy statement (``verify._verify_numpy``, which words the failures): the same report,
field for field (ok, the three errors, the torque ratio and its joint, beyond_effort,
the messages), and the compiled torque check (``torque.peak_ratio``) against its numpy
statement, the oracle ``tests/reference/verify.py``, on planners' plans and on seeded
defects of every kind (limits
exceeded by amounts around the tolerance, jumps, time gaps, missed waypoints,
waypoint times out of order, non-finite numbers, negative durations), kinematic and
torque-limited, with and without the hard effort. And the blocked polyline distance
of the comparison against the all-segments one on long polylines.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from dynamics import robots
from planners import request
from planners.checks import deviation
from planners.checks import torque as torque_check
from planners.checks.verify import _verify_numpy, verify
from planners.motion import Plan
from planners.problem import Problem
from planners.switching import plan as switching_plan
from tests.reference import deviation as ref_deviation
from tests.reference import verify as ref_verify

ARMS = ("puma560", "stanford", "ur5", "panda")
DEFECTS = ("none", "velocity", "acceleration", "position", "jump", "gap", "waypoint",
           "times", "nan", "negative", "tiny")


def _problem(rng: np.random.Generator, arm: Any, torque: bool) -> Problem:
    """A seeded feasible problem: 2-5 waypoints well inside the limits, at rest or
    moving slowly, free via velocities."""
    span = arm.max_position - arm.min_position
    lo, hi = arm.min_position + 0.2 * span, arm.max_position - 0.2 * span
    count = int(rng.integers(2, 6))
    wps: list[dict[str, Any]] = [{"q": rng.uniform(lo, hi).tolist()} for _ in range(count)]
    wps[0]["qd"] = (0.1 * rng.uniform(-1, 1, arm.dof) * arm.max_velocity).tolist()
    return request.build(arm, wps, torque_limits=torque)


def _defect(plan: Plan, kind: str, rng: np.random.Generator) -> Plan:
    """The plan with one seeded defect (arrays copied)."""
    a = {k: np.array(getattr(plan, k), dtype=float) for k in
         ("starts", "durations", "q", "qd", "qdd", "waypoint_times")}
    k, j = int(rng.integers(plan.segment_count)), int(rng.integers(plan.dof))
    size = float(rng.choice([1e-12, 1e-10, 1e-9, 2e-9, 1e-6, 0.1]))
    if kind == "velocity":
        a["qd"][k, j] *= 1.0 + size + 2.0 * rng.random()
    elif kind == "acceleration":
        a["qdd"][k, j] = 3.0 * a["qdd"][k, j] + 100.0
    elif kind == "position":
        a["q"][k, j] += rng.choice([-1.0, 1.0]) * 10.0
    elif kind == "jump":
        a["q"][k, j] += size
    elif kind == "gap":
        a["starts"][k:] += size
    elif kind == "waypoint":
        a["durations"][-1] *= 1.0 + size
        a["waypoint_times"][-1] = a["starts"][-1] + a["durations"][-1]
    elif kind == "times":
        a["waypoint_times"] = a["waypoint_times"][::-1].copy()
    elif kind == "nan":
        a[str(rng.choice(["q", "qd", "qdd"]))][k, j] = rng.choice([np.nan, np.inf])
    elif kind == "negative":
        a["durations"][k] = -abs(a["durations"][k]) - 1e-3
    elif kind == "tiny":
        a["qd"][k, j] += size * rng.choice([-1.0, 1.0])
    return Plan.from_arrays(plan.method, plan.status, a["starts"], a["durations"], a["q"],
                            a["qd"], a["qdd"], a["waypoint_times"])


@pytest.mark.parametrize("name", ARMS)
@pytest.mark.parametrize("torque", [False, True])
def test_compiled_verifier_is_the_numpy_verifier(name: str, torque: bool) -> None:
    arm = robots.get(name)
    rng = np.random.default_rng(4500 + 2 * ARMS.index(name) + torque)
    seen = {"ok": 0, "not ok": 0}
    for case in range(12 if torque else 40):
        prob = _problem(rng, arm, torque)
        plan = switching_plan(prob)
        assert plan.ok, plan.reason
        for kind in DEFECTS:
            bad = _defect(plan, kind, rng) if kind != "none" else plan
            for tol, hard in ((1e-9, True), (1e-9, False), (1e-6, True)):
                label = f"{name} torque={torque} case {case} {kind} tol={tol} hard={hard}"
                got = verify(bad, prob, tol, 1e-6, hard_effort=hard)
                want = _verify_numpy(bad, prob, tol, 1e-6, hard_effort=hard)
                assert vars(got) == vars(want), label
                seen["ok" if got.ok else "not ok"] += 1
            finite = all(np.isfinite(a).all() for a in (bad.q, bad.qd, bad.qdd, bad.durations))
            for samples in (torque_check.DENSE, torque_check.SPARSE) if finite else ():
                effort = prob.limits.max_effort
                assert np.array_equal(torque_check.peak_ratio(arm, bad, effort, samples),
                                      ref_verify.peak_ratio(arm, bad, effort, samples),
                                      equal_nan=True), f"{name} case {case} {kind} {samples}"
    assert min(seen.values()) > 50, seen


@pytest.mark.parametrize("seed", range(4))
def test_blocked_polyline_distance_is_every_segments(seed: int) -> None:
    """Long polylines (thousands of segments, repeated vertices), points near and far:
    the blocked scan's maximum equals the all-segments maximum exactly (the same
    squared distances, only skipped where a box proves them larger)."""
    rng = np.random.default_rng(5500 + seed)
    dim = (3, 6)[seed % 2]
    size = (3000, 8000)[seed // 2]
    walk = np.cumsum(rng.normal(size=(size, dim)) * rng.choice([0.0, 0.01, 0.1], (size, 1)), 0)
    walk[100:110] = walk[100]
    points = walk[rng.integers(0, size, 1500)] + rng.normal(size=(1500, dim)) * 0.02
    points[::97] += rng.normal(size=(len(points[::97]), dim))  # a few far ones
    got = deviation.max_polyline_distance(points, walk)
    want = ref_deviation.max_polyline_distance(points, walk)
    assert got == pytest.approx(want, rel=1e-12, abs=1e-15), f"seed={seed}"
