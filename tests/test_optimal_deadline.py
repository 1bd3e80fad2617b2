"""Issue 17 finding 5: the optimal method's deadline includes building its IPOPT
solver. A 40-waypoint torque-limited request with 2 s allowed used to build for ~2 min
(the job was killed at its 121 s hard limit); now the build that cannot fit is not
started and the method answers "timeout" saying why. No time assertions: the checks
are that nothing was built and the estimate the decision was made on."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import planners
from dynamics import robots
from planners.optimal import solver
from planners.optimal.nlp import TORQUE_FRACTIONS, TORQUE_SEGMENTS, Layout
from planners.problem import Limits, Problem, Waypoint


def _waypoints(arm_name: str, n: int, seed: int = 5) -> list[dict[str, list[float]]]:
    arm = robots.get(arm_name)
    rng = np.random.default_rng(seed)
    mid = 0.5 * (arm.min_position + arm.max_position)
    half = 0.25 * (arm.max_position - arm.min_position)
    return [{"q": (mid + rng.uniform(-half, half)).tolist()} for _ in range(n)]


def test_a_build_that_cannot_fit_is_not_started() -> None:
    arm = robots.get("puma560")
    res = planners.plan(arm, _waypoints("puma560", 40), methods=("switching", "optimal"),
                        torque_limits=True, allowed_planning_time=2.0)
    assert res.plans["switching"].status == "ok"
    opt = res.plans["optimal"]
    assert opt.status == "timeout" and not opt.ok
    assert opt.info["solver_status"] == "not_built"
    layout = Layout(6, 39, TORQUE_SEGMENTS)
    assert opt.info["build_estimate"] > 2.0
    assert opt.info["build_estimate"] >= 0.5 * len(TORQUE_FRACTIONS) * layout.segments * \
        solver.TORQUE_EVALUATION_COST  # the measured cost per evaluation, not a guess of 0
    assert "allowed_planning_time" in opt.reason and "prebuild" in opt.reason
    dummy = Waypoint(np.zeros(6), np.zeros(6))
    prob = Problem(arm, (dummy,) * 40, Limits.from_arm(arm), torque_limits=True)
    assert not solver.cached(prob, TORQUE_SEGMENTS, 2.0)  # nothing was built


def test_a_build_that_fits_is_made() -> None:
    """A small kinematic shape fits: built, solved, verified."""
    arm = robots.get("puma560")
    res = planners.plan(arm, _waypoints("puma560", 3, seed=9),
                        methods=("switching", "optimal"), allowed_planning_time=30.0)
    opt = res.plans["optimal"]
    assert opt.status == "ok", opt.reason
    assert res.results["optimal"].verification is not None
    assert res.results["optimal"].verification.ok


def test_builds_correct_the_estimate(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every build of a shape large enough to measure moves the correction halfway to
    its measured / estimated ratio (a slower machine or load: later estimates grow)."""
    arm = robots.get("puma560")
    dummy = Waypoint(np.zeros(6), np.zeros(6))
    prob = Problem(arm, (dummy,) * 3, Limits.from_arm(arm), torque_limits=True)
    units = solver.build_units(prob, Layout(6, 2, TORQUE_SEGMENTS))
    monkeypatch.setattr(solver, "_correction", [1.0])
    monkeypatch.setattr(solver, "_CACHE", {})

    def fake_build(*_: object) -> SimpleNamespace:
        return SimpleNamespace(build_time=3.0 * units)

    monkeypatch.setattr(solver, "build", fake_build)
    built, fresh = solver.solver(prob, TORQUE_SEGMENTS, 10.0)
    assert fresh and built is not None
    assert solver._correction[0] == pytest.approx(2.0)  # halfway from 1 to 3
    assert solver.build_estimate(prob, Layout(6, 2, TORQUE_SEGMENTS)) == pytest.approx(
        2.0 * units)
    # the budget decides on the corrected estimate; a cached shape needs none
    assert solver.solver(prob, TORQUE_SEGMENTS, 10.0, budget=0.0) == (built, False)
    other = Problem(arm, (dummy,) * 4, Limits.from_arm(arm), torque_limits=True)
    assert solver.solver(other, TORQUE_SEGMENTS, 10.0, budget=2.0 * units) == (None, False)


def test_estimate_scales_with_the_shape() -> None:
    arm6, arm7 = robots.get("puma560"), robots.get("panda")

    def est(arm: object, n: int, torque: bool) -> float:
        dof = arm.dof  # type: ignore[attr-defined]
        dummy = Waypoint(np.zeros(dof), np.zeros(dof))
        prob = Problem(arm, (dummy,) * n, Limits.from_arm(arm), torque_limits=torque)  # type: ignore[arg-type]
        return solver.build_units(prob, Layout(dof, n - 1, TORQUE_SEGMENTS if torque else 19))

    assert est(arm6, 40, True) == 39 * est(arm6, 2, True)  # linear in the segments
    assert est(arm7, 2, True) > est(arm6, 2, True)         # more joints cost more
    assert est(arm6, 40, False) < est(arm6, 2, True)       # kinematic NLPs are cheap
