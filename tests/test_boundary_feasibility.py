"""Issue 15, item 1: no feasible request refused. Seeded random 2-point Puma 560
problems whose boundary velocities sit near the position and velocity limits,
against two outside answers:

- Ruckig (2nd order, no jerk limit; it ignores position limits): the switching
  duration is never shorter, and equal (1e-9 relative) when Ruckig's own
  trajectory stays inside the position limits;
- a brute-force feasibility argument written here from the kinematics alone:
  per joint, profiles over a grid of coast velocities, kept when their turning
  points (found by integrating the ramps to v = 0) are inside the position
  limits; the joints' kept durations give a common duration or none. A request
  answered infeasible must have none; a plan must be no longer than the
  brute-force one (which only ever over-estimates the optimum) and pass the
  independent verifier (``planners.checks``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import planners
from dynamics import robots
from dynamics.errors import InfeasibleProblem

ruckig = pytest.importorskip("ruckig")
ARM = robots.get("puma560")
N = ARM.dof
GRID = 1500


def _endpoint(rng: np.random.Generator, hard: np.ndarray
              ) -> tuple[list[float], list[float]]:
    """Joints in ``hard``: within 0.4 of a position limit, velocity often near a
    bound; the others inside with moderate velocities."""
    lo, hi, vmax = ARM.min_position, ARM.max_position, ARM.max_velocity
    q, qd = [], []
    for j in range(N):
        if j in hard:
            room = rng.uniform(0.0, 0.4)
            x = hi[j] - room if rng.random() < 0.5 else lo[j] + room
            v = rng.choice([rng.uniform(-1, 1), rng.choice([-1, 1]) * rng.uniform(0.8, 1.0),
                            0.0], p=[0.45, 0.45, 0.1]) * vmax[j]
        else:
            mid, half = 0.5 * (lo[j] + hi[j]), 0.4 * (hi[j] - lo[j])
            x, v = rng.uniform(mid - half, mid + half), rng.uniform(-0.5, 0.5) * vmax[j]
        q.append(float(x))
        qd.append(float(v))
    return q, qd


def _ruckig(start: tuple[list[float], list[float]], goal: tuple[list[float], list[float]]
            ) -> tuple[float, np.ndarray, np.ndarray]:
    """Ruckig's duration and its trajectory's sampled position range per joint."""
    otg, inp, traj = ruckig.Ruckig(N), ruckig.InputParameter(N), ruckig.Trajectory(N)
    inp.current_position, inp.current_velocity = start
    inp.target_position, inp.target_velocity = goal
    inp.max_velocity = list(ARM.max_velocity)
    inp.max_acceleration = list(ARM.max_acceleration)
    inp.max_jerk = [math.inf] * N
    assert otg.calculate(inp, traj) == ruckig.Result.Working
    xs = np.array([traj.at_time(t)[0] for t in np.linspace(0.0, traj.duration, 200)])
    return traj.duration, xs.min(axis=0), xs.max(axis=0)


def _joint_durations(x0: float, v0: float, x1: float, v1: float, j: int
                     ) -> list[tuple[float, float]]:
    """Brute force: the duration intervals (per sign of the coast velocity) of the
    joint's accelerate-coast-accelerate profiles that stay inside its limits."""
    vm, am = ARM.max_velocity[j], ARM.max_acceleration[j]
    pmin, pmax = ARM.min_position[j], ARM.max_position[j]
    out = []
    for vc in (np.linspace(-vm, -vm * 1e-6, GRID), np.linspace(vm * 1e-6, vm, GRID)):
        a1 = np.where(vc >= v0, am, -am)
        a3 = np.where(v1 >= vc, am, -am)
        t1, t3 = (vc - v0) / a1, (v1 - vc) / a3
        d1 = v0 * t1 + 0.5 * a1 * t1 * t1
        d3 = vc * t3 + 0.5 * a3 * t3 * t3
        t2 = (x1 - x0 - d1 - d3) / vc
        ok = t2 >= 0
        turn1 = -v0 / a1  # time of v = 0 in the first ramp, if inside it
        s1 = np.where((turn1 > 0) & (turn1 < t1), turn1, 0.0)
        p1 = x0 + v0 * s1 + 0.5 * a1 * s1 * s1
        turn3 = -vc / a3
        s3 = np.where((turn3 > 0) & (turn3 < t3), turn3, 0.0)
        p3 = x0 + d1 + vc * t2 + vc * s3 + 0.5 * a3 * s3 * s3
        ok &= (p1 <= pmax + 1e-12) & (p1 >= pmin - 1e-12) & (p3 <= pmax + 1e-12)
        ok &= p3 >= pmin - 1e-12
        if ok.any():
            T = (t1 + t2 + t3)[ok]
            top = math.inf if ok[np.argmin(np.abs(vc))] else T.max()
            out.append((float(T.min()), top))
    return out


def _common(sets: list[list[tuple[float, float]]]) -> float:
    """The least duration in every joint's union of intervals (inf: none)."""
    starts = sorted(a for s in sets for a, _ in s)
    for T in starts:
        if all(any(a <= T * (1 + 1e-12) and b * (1 + 1e-12) >= T for a, b in s) for s in sets):
            return T
    return math.inf


def _brute(start: tuple[list[float], list[float]], goal: tuple[list[float], list[float]]
           ) -> float:
    sets = []
    for j in range(N):
        x0, v0, x1, v1 = start[0][j], start[1][j], goal[0][j], goal[1][j]
        if x0 == x1 and v0 == v1 == 0.0:
            sets.append([(0.0, math.inf)])
            continue
        sets.append(_joint_durations(x0, v0, x1, v1, j))
    return _common(sets)


@pytest.mark.parametrize("chunk", range(4))
def test_two_point_near_limits_against_ruckig_and_brute_force(chunk: int) -> None:
    rng = np.random.default_rng(1500 + chunk)
    counts = {"planned": 0, "infeasible": 0, "ruckig_inside": 0}
    for case in range(500):
        hard = rng.choice(N, size=rng.integers(1, 3), replace=False)
        start, goal = _endpoint(rng, hard), _endpoint(rng, hard)
        request = [{"q": start[0], "qd": start[1]}, {"q": goal[0], "qd": goal[1]}]
        label = f"chunk {chunk} case {case}: {request}"
        t_ruckig, low, high = _ruckig(start, goal)
        t_brute = _brute(start, goal)
        try:
            result = planners.plan("puma560", request)
        except InfeasibleProblem as exc:
            counts["infeasible"] += 1
            assert t_brute == math.inf, f"{label}: refused ({exc}) but {t_brute} s exists"
            continue
        counts["planned"] += 1
        p = result.plans["switching"]
        assert p.status == "ok" and result.results["switching"].verification.ok, label
        assert p.duration >= t_ruckig * (1 - 1e-9), f"{label}: {p.duration} < Ruckig"
        assert p.duration <= t_brute * (1 + 1e-9), f"{label}: {p.duration} > {t_brute}"
        margin = 1e-3
        if (np.all(low > ARM.min_position + margin)
                and np.all(high < ARM.max_position - margin)):
            counts["ruckig_inside"] += 1
            assert p.duration == pytest.approx(t_ruckig, rel=1e-9, abs=0), label
    assert min(counts.values()) >= 30, counts  # every kind of answer is exercised


def test_issue_reproducer_plans_in_ruckig_time() -> None:
    request = [{"q": [0, 0, 0, 0, 1.7, 0], "qd": [0, 0, 0, 0, -2.0, 0]},
               {"q": [0, 0, 0, 0, 1.6, 0], "qd": [0, 0, 0, 0, -2.0, 0]}]
    p = planners.plan("puma560", request).plans["switching"]
    assert p.status == "ok"
    assert p.duration == pytest.approx(0.04721359549995787, rel=1e-12)


def test_infeasible_states_its_proof() -> None:
    """Joint 4 at 1.7 rad moving up at 2 rad/s: braking takes 4 / (2 x 10) = 0.2 rad,
    max_position is 0.04533 rad away, and the goal lies below: no motion exists."""
    request = [{"q": [0, 0, 0, 0, 1.7, 0], "qd": [0, 0, 0, 0, 2.0, 0]},
               {"q": [0, 0, 0, 0, 1.6, 0], "qd": [0, 0, 0, 0, 2.0, 0]}]
    with pytest.raises(InfeasibleProblem) as err:
        planners.plan("puma560", request)
    assert err.value.pointer == "/waypoints/0/qd/4" and err.value.values["joint"] == 4
    assert "takes 0.2 " in str(err.value) and "0.04533 away" in str(err.value)
