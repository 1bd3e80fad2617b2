"""Issue 15 item 4: ``planners.plan``'s common request is validated in one compiled
pass (``planners.quick``) and must answer exactly what the general path answers.

- the problem: on thousands of seeded requests (inside, at and beyond the limits,
  ints, arrays, free via velocities and positions, NaN, odd shapes) the fast
  problem is ``request.build``'s, field for field, and it declines (None) every
  request the general build refuses;
- the plan: status, reason, duration, every segment array, the waypoint times, the
  info and the verifier's report equal the general path's
  (``pipeline.run(request.build(...))``), and the deferred comparison equals
  ``compare`` computed directly;
- the duration: equal to Ruckig's (2nd order, an outside oracle) within 1e-9
  relative where Ruckig's own trajectory stays inside the position limits.
"""

from __future__ import annotations

import pickle
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

import planners
from dynamics import robots
from dynamics.errors import InfeasibleProblem, PhaseplanError
from planners import pipeline, quick, request
from planners.checks.compare import compare
from planners.problem import PlanOptions, Problem

ARMS = ("puma560", "stanford", "ur5", "panda")


@pytest.fixture(autouse=True, scope="module")
def _compiled() -> None:
    """Kernels compiled before the first plan: a compile inside the free-via search
    counts against its deadline (a cold first plan could stop early, "late")."""
    pipeline.warm_up()


def _vector(rng: np.random.Generator, lo: np.ndarray, hi: np.ndarray, edge: float) -> Any:
    """A random vector in [lo, hi], sometimes at or beyond a bound, as a list of
    floats, sometimes of ints or a float array."""
    x = rng.uniform(lo, hi)
    if rng.random() < edge:
        j = int(rng.integers(len(x)))
        x[j] = rng.choice([lo[j], hi[j], lo[j] - 1e-3, hi[j] + 1e-3, hi[j] * (1 + 1e-13)])
    kind = rng.random()
    if kind < 0.1:
        return np.round(x).astype(int).tolist()
    if kind < 0.2:
        return x
    return x.tolist()


def _request(rng: np.random.Generator, arm: Any) -> list[Any]:
    """Seeded waypoints: 2 to 6, velocities given or omitted, with rare odd items."""
    count = int(rng.choice([2, 2, 2, 3, 4, 6]))
    lo, hi = arm.min_position, arm.max_position
    vmax = arm.max_velocity * rng.choice([0.2, 0.6, 1.0])
    wps: list[Any] = []
    for _ in range(count):
        wp: dict[str, Any] = {"q": _vector(rng, lo, hi, 0.05)}
        if rng.random() < 0.7:
            wp["qd"] = _vector(rng, -vmax, vmax, 0.05)
        wps.append(wp)
    odd = rng.random()
    if odd < 0.03 and count > 2:
        q = list(np.asarray(wps[1]["q"], float).tolist())
        q[0] = None
        wps[1]["q"] = q
    elif odd < 0.05:
        wps[0]["q"] = list(wps[0]["q"])[:-1]
    elif odd < 0.07:
        wps[-1]["qd"] = [float("nan")] * arm.dof
    elif odd < 0.08:
        wps[0]["extra"] = 1
    elif odd < 0.09:
        wps[0]["q"] = [True] * arm.dof
    return wps


def _general(arm: Any, wps: list[Any]) -> Problem | PhaseplanError:
    try:
        return request.build(arm, wps)
    except PhaseplanError as exc:
        return exc


def _assert_same_problem(fast: Problem, general: Problem, label: str) -> None:
    assert fast.arm.content_hash == general.arm.content_hash, label
    assert (fast.torque_limits, fast.effort_scaling) == (general.torque_limits,
                                                         general.effort_scaling), label
    for key in ("min_position", "max_position", "min_velocity", "max_velocity",
                "min_acceleration", "max_acceleration", "max_effort"):
        np.testing.assert_array_equal(getattr(fast.limits, key), getattr(general.limits, key),
                                      err_msg=f"{label} {key}")
    np.testing.assert_array_equal(fast.positions(), general.positions(), err_msg=label)
    np.testing.assert_array_equal(fast.velocities(), general.velocities(), err_msg=label)


@pytest.mark.parametrize("name", ARMS)
def test_fast_problem_is_the_general_build(name: str) -> None:
    arm = robots.get(name)
    rng = np.random.default_rng(1500 + ARMS.index(name))
    taken = refused = declined = 0
    for case in range(1000):
        wps = _request(rng, arm)
        label = f"{name} case {case}: {wps!r}"
        fast, general = quick.problem(arm, wps), _general(arm, wps)
        refused += isinstance(general, PhaseplanError)
        if fast is None:
            declined += isinstance(general, Problem)
            continue
        taken += 1
        assert isinstance(general, Problem), f"{label}: general refused: {general}"
        _assert_same_problem(fast, general, label)
    print(name, {"fast": taken, "general only": declined, "refused": refused})
    assert taken >= 300 and refused >= 20, (taken, refused)  # both kinds are exercised


def _assert_same_result(fast: pipeline.PlanResult, general: pipeline.PlanResult,
                        label: str) -> None:
    assert fast.results.keys() == general.results.keys(), label
    for m, got in fast.results.items():
        want = general.results[m]
        a, b = got.plan, want.plan
        assert (a.status, a.reason, a.duration, a.segment_count) == (
            b.status, b.reason, b.duration, b.segment_count), label
        for key in ("starts", "durations", "q", "qd", "qdd", "waypoint_times"):
            np.testing.assert_array_equal(getattr(a, key), getattr(b, key),
                                          err_msg=f"{label} {key}")
        assert a.info == b.info, label
        va, vb = got.verification, want.verification
        assert (va is None) == (vb is None), label
        if va is not None and vb is not None:
            assert vars(va) == vars(vb), label


def _inputs(result: pipeline.PlanResult) -> tuple[Any, ...]:
    """compare's arguments for a result: its plans, problem and reports."""
    return ({m: r.plan for m, r in result.results.items()}, result.problem,
            {m: r.verification for m, r in result.results.items() if r.verification})


def _timeless(comparison: Any) -> tuple[Any, ...]:
    """The comparison's rows without the measured compute times."""
    return tuple(replace(r, compute_time=0.0) for r in comparison.rows)


@pytest.mark.parametrize("name", ARMS)
def test_fast_plan_is_the_general_plan(name: str) -> None:
    arm = robots.get(name)
    rng = np.random.default_rng(2500 + ARMS.index(name))
    taken = 0
    for case in range(600):
        wps = _request(rng, arm)
        label = f"{name} case {case}: {wps!r}"
        if quick.problem(arm, wps) is None:
            continue
        taken += 1
        fast = planners.plan(name, wps)
        general = pipeline.run(request.build(arm, wps), ("switching",), PlanOptions())
        _assert_same_result(fast, general, label)
        if case % 20 == 0:  # the deferred comparison is compare's, the general one's
            assert fast.comparison == compare(*_inputs(fast)), label
            assert _timeless(fast.comparison) == _timeless(general.comparison), label
    assert taken >= 200, taken


def _ruckig(arm: Any, wps: list[dict[str, list[float]]]) -> tuple[float, bool]:
    """Ruckig's duration and whether its trajectory stays inside the position limits."""
    ruckig = pytest.importorskip("ruckig")
    n = arm.dof
    otg, inp, traj = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
    inp.current_position, inp.current_velocity = wps[0]["q"], wps[0]["qd"]
    inp.target_position, inp.target_velocity = wps[1]["q"], wps[1]["qd"]
    inp.current_acceleration = inp.target_acceleration = [0.0] * n
    inp.max_velocity = arm.max_velocity.tolist()
    inp.max_acceleration = arm.max_acceleration.tolist()
    inp.max_jerk = [float("inf")] * n
    otg.calculate(inp, traj)
    inside = all(arm.min_position[j] <= e.min and e.max <= arm.max_position[j]
                 for j, e in enumerate(traj.position_extrema))
    return traj.duration, inside


@pytest.mark.parametrize("name", ARMS)
def test_two_point_durations_are_ruckigs(name: str) -> None:
    arm = robots.get(name)
    rng = np.random.default_rng(3500 + ARMS.index(name))
    span, vmax = arm.max_position - arm.min_position, arm.max_velocity
    lo, hi = arm.min_position + 0.05 * span, arm.max_position - 0.05 * span
    compared = 0
    for case in range(300):
        wps = [{"q": rng.uniform(lo, hi).tolist(),
                "qd": rng.uniform(-0.5 * vmax, 0.5 * vmax).tolist()} for _ in range(2)]
        label = f"{name} case {case}: {wps!r}"
        try:
            plan = planners.plan(name, wps).plans["switching"]
        except InfeasibleProblem:
            continue  # proved so (tests/test_boundary_feasibility.py checks the proofs)
        duration, inside = _ruckig(arm, wps)
        if not inside or plan.status != "ok" or "enforced" in plan.info.get("effort", {}):
            continue  # Ruckig ignores position limits and the effort
        compared += 1
        assert plan.duration == pytest.approx(duration, rel=1e-9, abs=0), label
    assert compared >= 100, compared


def test_declines_what_it_does_not_know() -> None:
    """Limits, options, tuples, hand poses and free positions go the general way."""
    arm = robots.get("puma560")
    q = [0.1] * arm.dof
    for wps in ([{"q": q}], ({"q": q}, {"q": q}), [{"q": q}, {"hand": {}}],
                [{"q": q}, {"q": [None, *q[1:]]}, {"q": q}], [{"q": q}, {"q": tuple(q)}],
                [{"q": q}, {"q": q, "qd": [1e9] * arm.dof}]):
        assert quick.problem(arm, wps) is None, wps
    fast = quick.problem(arm, [{"q": q}, {"q": q, "qd": None}])
    assert fast is not None and not fast.velocities().any()


def test_comparison_is_computed_once_when_first_read(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[int] = []
    real = pipeline.compare

    def counted(*args: Any) -> Any:
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(pipeline, "compare", counted)
    result = planners.plan("puma560", [{"q": [0.0] * 6}, {"q": [0.3] * 6, "qd": [0.1] * 6}])
    assert not calls  # a call that reads only the plan never compares
    first = result.comparison
    assert result.comparison is first and calls == [1]
    assert first == compare(*_inputs(result))
    copied = pickle.loads(pickle.dumps(result))  # pickled with its comparison
    assert copied.comparison == first and calls == [1]
