"""Issue 15: the switching planner at scale (``python -m benchmarks.run scale``).

- the scaling curve: Puma 560 random walks of 2 to 10 000 waypoints (free via
  velocities, rest at both ends): compute ms, ms per waypoint, the ratio to IPOPT
  (warm-started from the switching plan) where it runs in minutes, the peak
  resident memory growth per waypoint;
- a deadline: 200 waypoints with allowed_planning_time 0.1 s;
- the free-via ratio distribution: seeded 4-10-waypoint problems on puma560, ur5,
  panda and stanford (free via velocities; and about half the via positions free
  too), duration / best known (multi-start IPOPT via ``optimal``, or switching's
  own when shorter);
- 2-point plans: ``planners.plan`` and ``switching.plan`` beside Ruckig's
  ``calculate()`` on the same 6-DOF input with nonzero boundary velocities.

Absolute times are also given scaled to the issue's machine (Ruckig 1.2 µs):
``benchmarks.ruckig_anchor``.
"""

from __future__ import annotations

import math
import resource
import statistics
import time
from typing import Any

import numpy as np

import planners
from benchmarks import ruckig_anchor
from benchmarks.timing import median_us
from dynamics import robots
from planners import optimal, request, switching

SIZES = (2, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10_000)
IPOPT_SIZES = (10, 20, 100)
ARMS = ("puma560", "ur5", "panda", "stanford")
SEEDS = range(6)


def walk(arm: Any, n: int, seed: int = 0) -> list[dict[str, Any]]:
    """n waypoints of a seeded random walk inside 80 % of the arm's range."""
    rng = np.random.default_rng(seed)
    lo, hi = 0.8 * arm.min_position, 0.8 * arm.max_position
    q = np.clip(0.5 * (lo + hi) + np.cumsum(rng.uniform(-0.3, 0.3, (n, arm.dof)), axis=0),
                lo, hi)
    return [{"q": x.tolist()} for x in q]


def _timed(fn: Any, repeat: int) -> tuple[float, Any]:
    out, runs = None, []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs), out


def _rss_kib() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def scaling(scale: float) -> list[str]:
    arm = robots.get("puma560")
    rows = ["| waypoints | compute ms | ms per waypoint | scaled ms | IPOPT ratio "
            "(switching / IPOPT) | peak RSS growth, bytes per waypoint |",
            "|---|---|---|---|---|---|"]
    for n in SIZES:
        prob = request.build(arm, walk(arm, n))
        before = _rss_kib()
        dt, plan = _timed(lambda p=prob: switching.plan(p), 5 if n <= 200 else 1)
        grown = (_rss_kib() - before) * 1024 / n
        ratio = "—"
        if n in IPOPT_SIZES:
            opt = optimal.plan(prob, warm_start=plan, time_limit=600.0)
            ratio = f"{plan.duration / opt.duration:.5f}" if opt.ok else f"IPOPT {opt.status}"
        rows.append(f"| {n} | {dt * 1e3:.2f} | {dt * 1e3 / n:.3f} | {dt * 1e3 * scale:.2f} | "
                    f"{ratio} | {grown:.0f} |")
    return rows


def deadline() -> str:
    arm = robots.get("puma560")
    waypoints = walk(arm, 200, seed=1)
    t0 = time.perf_counter()
    result = planners.plan(arm, waypoints, allowed_planning_time=0.1)
    total = time.perf_counter() - t0
    plan = result.plans["switching"]
    search = plan.info["search"]
    return (f"200 waypoints, allowed_planning_time 0.1 s: switching compute "
            f"{plan.compute_time:.3f} s, the whole call (build, plan, verify, compare) "
            f"{total:.3f} s, status {plan.status}, verified "
            f"{result.results['switching'].verification.ok}, search cut short: "
            f"{search['late']}, duration {plan.duration:.3f} s (stopping at every via "
            f"{search['stop_duration']:.3f} s).")


def free_via_problem(arm: Any, seed: int, free_positions: bool) -> Any:
    """Seeded 4-10 waypoints in 15-85 % of the range, free via velocities; with
    free_positions about half the via positions free too."""
    rng = np.random.default_rng(3000 + seed)
    lo, hi = arm.min_position, arm.max_position
    n = int(rng.integers(4, 11))
    q = lo + (hi - lo) * (0.15 + 0.7 * rng.random((n, arm.dof)))
    wps: list[dict[str, Any]] = [{"q": x.tolist()} for x in q]
    if free_positions:
        for w in wps[1:-1]:
            w["q"] = [None if rng.random() < 0.5 else x for x in w["q"]]
    return request.build(arm, wps)


def ratios() -> tuple[list[str], list[dict[str, Any]]]:
    rows, cases = [], []
    for free_positions in (False, True):
        r = []
        for name in ARMS:
            arm = robots.get(name)
            for seed in SEEDS:
                prob = free_via_problem(arm, seed, free_positions)
                sw = switching.plan(prob)
                opt = optimal.plan(prob, warm_start=sw, time_limit=120.0, extra_starts=2)
                best = min(sw.duration, opt.duration) if opt.ok else sw.duration
                r.append(sw.duration / best)
                cases.append({"robot": name, "seed": seed, "free_positions": free_positions,
                              "switching": sw.duration,
                              "ipopt": opt.duration if opt.ok else None})
        kind = "free via velocities and positions" if free_positions else "free via velocities"
        rows.append(f"| {kind} | {len(r)} | {statistics.median(r):.5f} | "
                    f"{float(np.percentile(r, 90)):.5f} | {max(r):.5f} |")
    return rows, cases


def two_point(anchor: float | None) -> list[str]:
    """The 2-point rows: ``planners.plan`` and its parts, Ruckig measured in the same
    rounds (interleaved: the shared machine's load drifts)."""
    from dynamics import fast
    from planners import quick
    from planners.checks import fast as kernels
    from planners.checks import torque
    from planners.checks.verify import verify

    arm = robots.get("puma560")
    wps = [{"q": [0.1, 0.2, -0.3, 0.4, 0.5, 0.6], "qd": [0.5, -0.3, 0.2, 0.1, -0.4, 0.3]},
           {"q": [1.0, 0.5, -1.0, 0.9, -0.2, 1.5], "qd": [-0.2, 0.4, 0.3, -0.5, 0.2, -0.1]}]
    prob = request.build(arm, wps)
    result = planners.plan(arm, wps)
    plan = result.plans["switching"]
    assert plan.ok and result.results["switching"].verification is not None
    block, address = kernels.sample_states(plan.durations, plan.q, plan.qd, plan.qdd,
                                           np.linspace(0.0, 1.0, torque.SPARSE))
    compiled = fast.compiled(arm)
    otg, inp, traj = _ruckig_input(arm, wps)
    calls = {
        "planners.plan (validate, plan, verify; comparison deferred)":
            (lambda: planners.plan("puma560", wps), 50),
        "planners.plan, then .comparison read": (
            lambda: planners.plan("puma560", wps).comparison, 10),
        "· quick.problem (the validation)": (lambda: quick.problem(arm, wps), 200),
        "· switching.plan": (lambda: switching.plan(prob), 200),
        "· verify (compiled, torques included)": (
            lambda: verify(plan, prob, hard_effort=True), 200),
        f"·· C torques at the verifier's {block.shape[1]} states (one call)": (
            lambda: compiled.torques_at(block.shape[1], address), 200),
        "request.build (the general validation)": (lambda: request.build(arm, wps), 50),
        "Ruckig calculate()": (lambda: otg.calculate(inp, traj), 2000)}
    us = _interleaved(calls)
    t_ruckig = us["Ruckig calculate()"]
    rel = abs(plan.duration - traj.duration) / traj.duration
    rows = [f"| {name} | {t:.1f} | {t / t_ruckig:.0f}× |" for name, t in us.items()
            if name != "Ruckig calculate()"]
    return [*rows, f"| Ruckig calculate() | {t_ruckig:.2f} | 1× |",
            f"\nDurations: switching {plan.duration!r} s, Ruckig {traj.duration!r} s "
            f"(relative difference {rel:.1e}). Anchor (fixed input): "
            f"{anchor if anchor else float('nan'):.3g} µs."]


def _interleaved(calls: dict[str, tuple[Any, int]], rounds: int = 9) -> dict[str, float]:
    """Median µs per call of each function (with its calls per round), the
    functions taking turns round by round."""
    runs: dict[str, list[float]] = {name: [] for name in calls}
    for _ in range(rounds):
        for name, (fn, number) in calls.items():
            runs[name].append(median_us(fn, number, repeat=1))  # one warm call, one run
    return {name: statistics.median(r) for name, r in runs.items()}


def _anchor() -> float | None:
    """The least of three anchor measurements a few seconds apart (the shared
    machine's load bursts make a single median read up to 5x slow)."""
    runs = []
    for _ in range(3):
        runs.append(ruckig_anchor.calculate_us())
        time.sleep(2.0)
    measured = [r for r in runs if r is not None]
    return min(measured) if measured else None


def _ruckig_input(arm: Any, wps: list[dict[str, Any]]) -> tuple[Any, Any, Any]:
    """Ruckig (2nd order) set up for the 2-point request: (otg, input, trajectory),
    the trajectory calculated."""
    from ruckig import InputParameter, Ruckig, Trajectory

    n = arm.dof
    otg, inp, traj = Ruckig(n), InputParameter(n), Trajectory(n)
    inp.current_position, inp.current_velocity = wps[0]["q"], wps[0]["qd"]
    inp.target_position, inp.target_velocity = wps[1]["q"], wps[1]["qd"]
    inp.max_velocity = list(arm.max_velocity)
    inp.max_acceleration = list(arm.max_acceleration)
    inp.max_jerk = [math.inf] * n
    otg.calculate(inp, traj)
    return otg, inp, traj


def main() -> str:
    from planners import pipeline

    pipeline.warm_up()  # as the service does at start: no figure pays for loading kernels
    anchor = _anchor()
    scale = ruckig_anchor.scale(anchor)
    out = ["## scale (issue 15)", "", ruckig_anchor.line(anchor), "",
           "Scaling curve: Puma 560 random walks, free via velocities, `switching.plan` "
           "(median of 5 up to 200 waypoints, else one run):", "", *scaling(scale), "",
           deadline(), "", "2-point 6-DOF plan with nonzero boundary velocities (µs, medians, "
           "Ruckig measured in the same run):", "", "| call | µs | ÷ Ruckig |",
           "|---|---|---|", *two_point(anchor), ""]
    rows, _ = ratios()
    out += ["Free-via optimality: duration ÷ best known (multi-start IPOPT, 3 starts, "
            "warm-started from the switching plan), 4-10 waypoints, 4 arms x 6 seeds:", "",
            "| problems | n | median | p90 | max |", "|---|---|---|---|---|", *rows]
    return "\n".join(out)
