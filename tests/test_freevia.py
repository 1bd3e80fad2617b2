"""The free-via search (planners.switching.freevia*) against independent answers:
stopping at every via (phase.py closed forms), an exhaustive enumeration of
the same candidate grid (phase.py numpy), the independent verifier on seeded
random problems, and IPOPT."""

from __future__ import annotations

import itertools
import json
import os
import subprocess
import sys
from typing import Any

import numpy as np
import pytest

from benchmarks.soak import hardware_for
from dynamics import robots
from dynamics.robots import user
from planners import jit, optimal, request, switching
from planners import problem as pb
from planners.checks.verify import verify
from planners.limits import resolve_limits
from planners.switching import freevia
from planners.switching.freevia.descend import Search, run_levels
from planners.switching.freevia.grid import candidates
from tests.reference import phase

PUMA = robots.get("puma560")
TINY = {n: user.arm_from_dh_table(f"tiny{n}", [{"a": 0.3}] * n) for n in (1, 2)}


def _durations(q: np.ndarray, v: np.ndarray, lim: pb.Limits) -> np.ndarray:
    """Exact synchronized segment durations (..., K) of states (..., W, n), numpy."""
    args = (q[..., :-1, :], v[..., :-1, :], q[..., 1:, :], v[..., 1:, :], lim.min_velocity,
            lim.max_velocity, lim.min_acceleration, lim.max_acceleration)
    return phase.common_duration(phase.min_time(*args), *phase.infeasible_interval(*args))


def _stop_duration(prob: pb.Problem) -> float:
    """Stopping at every via: free velocities 0, free positions linear in the
    waypoint index between given ones, moved to where a given velocity brakes
    (x - xmin >= v²/(2 amax) and xmax - x >= v²/(2 |amin|))."""
    lim = prob.limits
    q = np.stack([w.q for w in prob.waypoints])
    v = np.stack([w.qd for w in prob.waypoints])
    free = np.isnan(q)
    idx = np.arange(len(q))
    for j in range(q.shape[1]):
        known = ~free[:, j]
        q[~known, j] = np.interp(idx[~known], idx[known], q[known, j])
    v = np.where(np.isnan(v), 0.0, v)
    lo = lim.min_position + v * v / (2 * lim.max_acceleration)
    hi = np.maximum(lo, lim.max_position + v * v / (2 * lim.min_acceleration))
    q = np.where(free, np.clip(q, lo, hi), q)
    return float(_durations(q, v, lim).sum())


def _limits(rng: np.random.Generator, arm: Any) -> dict[str, list[float]]:
    n = arm.dof
    return {"max_velocity": rng.uniform(0.5, 3.0, n).tolist(),
            "min_velocity": (-rng.uniform(0.5, 3.0, n)).tolist(),
            "max_acceleration": rng.uniform(1.0, 8.0, n).tolist(),
            "min_acceleration": (-rng.uniform(1.0, 8.0, n)).tolist()}


def _inside(rng: np.random.Generator, lim: pb.Limits, margin: float) -> np.ndarray:
    """Uniform positions (n,) in the position range less margin x its width each side."""
    width = lim.max_position - lim.min_position
    return rng.uniform(lim.min_position + margin * width, lim.max_position - margin * width)


def _random_problem(rng: np.random.Generator) -> tuple[pb.Problem, dict[str, Any]]:
    """Free velocities and positions, asymmetric limits, near-duplicate
    waypoints, given via velocities; returns the problem and its request."""
    arm = [PUMA, TINY[1], TINY[2], robots.get("panda")][int(rng.integers(4))]
    limits = _limits(rng, arm) if rng.random() < 0.7 else None
    lim = resolve_limits(arm if limits is None else hardware_for(arm, limits),
                         request.limits_from_mapping(limits).given())
    n, W = arm.dof, int(rng.integers(3, 7))
    wps: list[dict[str, Any]] = []
    for w in range(W):
        q = _inside(rng, lim, 0.05)
        if wps and rng.random() < 0.2:  # near-duplicate of the previous waypoint
            q = np.clip(np.array(wps[-1]["q_full"]) + rng.normal(0, 1e-7, n),
                        lim.min_position, lim.max_position)
        wp: dict[str, Any] = {"q_full": q.tolist()}
        if 0 < w < W - 1:
            free = rng.random(n) < rng.choice([0.0, 0.5, 1.0])
            wp["q"] = [None if f else x for f, x in zip(free, q.tolist(), strict=True)]
            if rng.random() < 0.3:  # some via velocities given, inside the window
                lo, hi = pb.velocity_window(q, lim)
                given = np.where(rng.random(n) < 0.5, rng.uniform(0.3 * lo, 0.3 * hi), np.nan)
                wp["qd"] = [None if np.isnan(x) else float(x) for x in given]
        else:
            wp["q"] = q.tolist()
        wps.append(wp)
    req_wps = [{k: val for k, val in wp.items() if k != "q_full"} for wp in wps]
    hardware = arm if limits is None else hardware_for(arm, limits)
    return request.build(hardware, req_wps, limits), {"arm": arm.name, "limits": limits,
                                                      "waypoints": req_wps}


def test_random_problems_verify_and_never_worse_than_stopping() -> None:
    """Seeded random free-via problems: every plan verifies at 1e-9 and is at
    most the stop-at-every-via duration (phase.py numpy closed forms)."""
    failures = []
    for k in range(600):
        prob, req = _random_problem(np.random.default_rng([4242, k]))
        plan = switching.plan(prob)
        rep = verify(plan, prob, tol=1e-9)
        stop = _stop_duration(prob)
        if not (plan.ok and rep.ok and plan.duration <= stop * (1 + 1e-12) + 1e-12):
            failures.append(f"[4242, {k}]: ok={plan.ok} {plan.reason} verify={rep.violations[:2]}"
                            f" duration={plan.duration} stop={stop}\n{json.dumps(req)}")
    assert not failures, "\n".join(failures[:3])


def test_choose_reports_exact_durations() -> None:
    """info['duration'] is the numpy duration of the chosen states, and
    info['stop_duration'] the numpy stop-at-every-via duration."""
    for k in range(40):
        prob, req = _random_problem(np.random.default_rng([4343, k]))
        q, v, info = freevia.choose(prob, freevia.kinematic_bounds(prob))
        if not info["free_velocities"] + info["free_positions"]:
            continue
        d = float(_durations(q, v, prob.limits).sum())
        assert info["duration"] == pytest.approx(d, rel=1e-12), req
        assert info["stop_duration"] == pytest.approx(_stop_duration(prob), rel=1e-12), req
        given = np.stack([w.q for w in prob.waypoints])
        assert np.all((q == given) | np.isnan(given)), req


def _bounds(lim: pb.Limits) -> np.ndarray:
    return np.stack((lim.min_position, lim.max_position, lim.min_velocity, lim.max_velocity))


def _exhaustive(X: np.ndarray, V: np.ndarray, count: np.ndarray, lim: pb.Limits) -> float:
    """The least total duration over every chain of the candidate grid (every
    joint, every via), each chain timed exactly with phase.py (numpy)."""
    W, _, n = X.shape
    slots = [(w, j) for w in range(W) for j in range(n)]
    choices = list(itertools.product(*(range(count[w, j]) for w, j in slots)))
    pick = np.array(choices).reshape(len(choices), W, n)
    wi, ji = np.arange(W)[None, :, None], np.arange(n)[None, None, :]
    return float(_durations(X[wi, pick, ji], V[wi, pick, ji], lim).sum(axis=-1).min())


def _tiny_problem(rng: np.random.Generator, free_positions: bool) -> pb.Problem:
    n = int(rng.integers(1, 3))
    arm = TINY[n]
    limits = _limits(rng, arm)
    lim = resolve_limits(arm if limits is None else hardware_for(arm, limits),
                         request.limits_from_mapping(limits).given())
    W = int(rng.integers(3, 4 if n == 2 else 5))
    wps: list[dict[str, Any]] = []
    for w in range(W):
        q = _inside(rng, lim, 0.1).tolist()
        wp: dict[str, Any] = {"q": q}
        if 0 < w < W - 1 and free_positions and rng.random() < 0.5:  # under a given velocity
            wp = {"q": [None] * n, "qd": rng.uniform(-0.3, 0.3, n).tolist()}
        wps.append(wp)
    return request.build(hardware_for(arm, limits), wps, limits)


#: Against the exhaustive optimum of the first level's grid, tiny problems
#: (seeded sets below): (least fraction equal to 1e-12 for one level with every
#: move, worst excess of that and of the default search).
GRID_TOL = {False: (0.95, 0.005), True: (0.8, 0.15)}


@pytest.mark.parametrize("free_positions", [False, True])
def test_one_level_against_exhaustive_grid(free_positions: bool) -> None:
    """Tiny problems (1-2 joints, 3-4 waypoints; free via velocities, or also
    free via positions under given velocities): one level of the search with
    every move (RAISE from the first level, the second start) returns a chain
    of its own candidate grid (so never below the grid's optimum), equal to
    the exhaustive optimum of that grid (phase.py numpy) on most problems and
    within GRID_TOL on all; so is the default search (3 levels, fewer moves).
    The descent is local. Measured: free velocities one level exact on
    60/60, default worst +0.003 %; free positions under given
    velocities one level exact on 54/60 (worst +13.4 %: a grid optimum far
    from the start in tau), default worst +6.3 %."""
    exact, rows, rows_default = 0, [], []
    for k in range(60):
        prob = _tiny_problem(np.random.default_rng([4444, k]), free_positions)
        lim = prob.limits
        q = np.stack([w.q for w in prob.waypoints])
        v = np.stack([w.qd for w in prob.waypoints])
        fq, fv = np.isnan(q), np.isnan(v)
        acc = freevia.kinematic_bounds(prob)
        q0 = freevia._initial_positions(q, v, fq, lim, acc)
        v0 = np.where(fv, 0.0, v)
        widths = np.array(freevia.WIDTHS)
        X, V, count = candidates(q0, v0, fq, fv, _bounds(lim), acc, widths[0],
                                 freevia.CANDIDATES)
        best = _exhaustive(X, V, count, lim)
        search = Search(1, freevia.CANDIDATES, widths, np.array(freevia.EXCHANGE),
                        freevia.SWEEPS, np.array(freevia.RAISE), 0, True,
                        np.array(freevia.LOWER))
        q1, v1, _, _, _, _, _ = run_levels(q0, v0, fq, fv, _bounds(lim), acc, search)
        got = float(_durations(q1, v1, lim).sum())
        full = freevia.choose(prob, acc)[2]["duration"]  # the default: levels, fewer moves
        rows_default.append(full / best - 1)
        wps = [{"q": w.q.tolist(), "qd": w.qd.tolist()} for w in prob.waypoints]
        rows.append((got / best - 1, k, wps))
        assert got >= best * (1 - 1e-12), (k, got, best, wps)
        exact += got <= best * (1 + 1e-12)
    share, tol = GRID_TOL[free_positions]
    worst = max(rows, key=lambda r: r[0])
    assert worst[0] <= tol, worst
    assert max(rows_default) <= tol, max(rows_default)
    assert exact >= share * len(rows), (exact, sorted(r[0] for r in rows)[-5:])


@pytest.mark.parametrize("seed", range(6))
def test_fully_free_vias_cost_nothing(seed: int) -> None:
    """Vias whose every component is free: the plan takes exactly the 2-point
    synchronized time from start to goal (phase.py closed forms), whatever
    the number of such vias."""
    rng = np.random.default_rng([4545, seed])
    lim = pb.Limits.from_arm(PUMA)
    a, b = (rng.uniform(lim.min_position, lim.max_position) for _ in range(2))
    vias = int(rng.integers(1, 4))
    prob = request.build(PUMA, [{"q": a.tolist()}, *[{"q": [None] * 6}] * vias, {"q": b.tolist()}])
    plan = switching.plan(prob)
    assert verify(plan, prob, tol=1e-9).ok
    direct = float(_durations(np.stack((a, b)), np.zeros((2, 6)), lim)[0])
    assert plan.duration == pytest.approx(direct, rel=1e-6), (seed, plan.duration, direct)


def _ipopt_case(seed: int, free_positions: bool) -> pb.Problem:
    rng = np.random.default_rng(seed)
    lim = pb.Limits.from_arm(PUMA)
    wps: list[dict[str, Any]] = []
    for w in range(5):
        q = rng.uniform(lim.min_position, lim.max_position).tolist()
        if free_positions and 0 < w < 4:
            q = [None if f else x for f, x in zip(rng.random(6) < 0.5, q, strict=True)]
        wps.append({"q": q})
    return request.build(PUMA, wps)


def _ipopt_gap(seed: int, free_positions: bool) -> float:
    """Our duration / IPOPT's - 1; IPOPT warm-started from our plan (so at most ours)."""
    prob = _ipopt_case(seed, free_positions)
    ours = switching.plan(prob)
    best = optimal.plan(prob, warm_start=ours, time_limit=60.0)
    assert best.ok, best.reason
    assert verify(best, prob, tol=1e-6).ok
    return ours.duration / best.duration - 1


@pytest.mark.parametrize("seed", [31, 32])
def test_free_velocities_within_one_percent_of_ipopt(seed: int) -> None:
    """Five waypoints, free via velocities: IPOPT finds at most 1 % less."""
    assert _ipopt_gap(seed, False) <= 0.01


def test_free_positions_against_ipopt() -> None:
    """Five waypoints, free via velocities and about half the via positions
    free: IPOPT finds at most 1 % less on every seed (measured: max 0.3 %;
    on seed 33 IPOPT and the search put two vias at one instant, the
    switching plan's segment lifted to 1e-5 s; warm-starting IPOPT from it
    works)."""
    gaps = [_ipopt_gap(seed, True) for seed in range(33, 39)]
    assert max(gaps) <= 0.01, gaps


def test_warm_up_is_registered_and_runs() -> None:
    assert freevia.warm_up in jit._WARM
    assert jit.warm_up() == jit.BACKEND


_TINY_PLAN = """
import json
from dynamics import robots
from planners import jit, request
from planners.switching import freevia
p = request.build(robots.get("puma560"), [{"q": [0.0] * 6}, {"q": [0.3, None, 0.1, 0.0, 0.2, None]},
             {"q": [0.5, 0.2, -0.3, 0.1, 0.0, 0.4], "qd": [0.1, 0, 0, 0, 0, 0]}])
q, v, info = freevia.choose(p, freevia.kinematic_bounds(p))
print(json.dumps({"backend": jit.BACKEND, "q": q.tolist(), "v": v.tolist()}))
"""


def test_interpreted_search_is_the_compiled_one() -> None:
    """PHASEPLAN_NO_JIT=1 runs the same search interpreted: the same states,
    bit for bit (IEEE arithmetic in the written order, no fastmath)."""
    runs = []
    for flag in ("1", "0"):
        env = dict(os.environ, PHASEPLAN_NO_JIT=flag)
        out = subprocess.run([sys.executable, "-c", _TINY_PLAN], env=env, check=True,
                             capture_output=True, text=True, timeout=300).stdout
        runs.append(json.loads(out.strip().splitlines()[-1]))
    assert runs[0]["backend"].startswith("python") and runs[1]["backend"].startswith("numba")
    assert runs[0]["q"] == runs[1]["q"] and runs[0]["v"] == runs[1]["v"]
