"""Baselines on the same requests: switching (the anchor) vs exact time-optimal
(IPOPT, warm-started from the switching plan) vs TOPP (toppra, linear and
spline paths), PUMA 560, a fixed seeded set of 2-point and 5-waypoint problems,
with and without torque limits.

Torque limits at the arm's nominal effort never bind with the nominal
acceleration limits, so the torque-limited set uses effort limits at half the
kinematic switching plan's peak node torques (at least 1.3x the gravity torque
along it and 5% of the nominal effort); every method then plans under them (the
switching plan is effort-limited too, and warm-starts IPOPT and gives TOPP its
vias). benchmarks/bench_effort.py measures the effort-limited plans on all arms.

Between the check points (IPOPT: ``optimal.TORQUE_FRACTIONS`` of each segment;
TOPP: gridpoints) the torque is also measured densely with Pinocchio (65 points per
segment). ``python -m benchmarks.bench_baselines --between`` runs only that
measurement for IPOPT on the torque-limited set.

Run: ``python -m benchmarks.run baselines`` (or ``make bench``).
"""

from __future__ import annotations

import statistics
import sys
import time
from dataclasses import replace
from typing import Any

import numpy as np

from dynamics import oracle, robots
from planners import methods, optimal, switching, topp
from planners.checks.torque import TORQUE_FRACTIONS, sampled_torques
from planners.checks.verify import verify
from planners.motion import Plan
from planners.problem import Limits, Problem, Waypoint

SEEDS = range(6)
SHAPES = (2, 5)
METHODS = ("optimal", "topp_linear", "topp_spline")


def _problem(arm: Any, lim: Limits, seed: int, points: int,
             free_positions: bool = False) -> Problem:
    """Seeded waypoints, rest at both ends, free via velocities; with
    free_positions about half the via positions free too (their own seed)."""
    rng = np.random.default_rng(1000 + seed)
    lo, hi = lim.min_position, lim.max_position
    qs = [lo + (hi - lo) * (0.15 + 0.7 * rng.random(arm.dof)) for _ in range(points)]
    free = np.full(arm.dof, np.nan)
    if free_positions:
        pick = np.random.default_rng(2000 + seed)
        qs[1:-1] = [np.where(pick.random(arm.dof) < 0.5, np.nan, q) for q in qs[1:-1]]
    vias = tuple(Waypoint(q, free.copy()) for q in qs[1:-1])
    zero = np.zeros(arm.dof)
    return Problem(arm, (Waypoint(qs[0], zero), *vias, Waypoint(qs[-1], zero)), lim)


def _node_torque_ratio(plan: Plan, prob: Problem) -> float:
    """max |τ| / effort over both ends of every segment (Pinocchio)."""
    orc, effort = oracle.for_arm(prob.arm), prob.limits.max_effort
    worst = 0.0
    for s in plan.segments:
        for tau in (0.0, s.duration):
            q, qd = s.state_at(tau)
            worst = max(worst, float(np.max(np.abs(orc.rnea(q, qd, s.qdd)) / effort)))
    return worst


def dense_torque_excess(plan: Plan, prob: Problem, per_segment: int = 64) -> float:
    """max |τ| / effort - 1 at ``per_segment`` + 1 evenly spaced points of every
    segment, ends included (Pinocchio); negative if the plan stays inside."""
    orc, effort = oracle.for_arm(prob.arm), prob.limits.max_effort
    worst = 0.0
    fracs = np.linspace(0.0, 1.0, per_segment + 1)
    for s in plan.segments:
        qs, qds = s.state_at(fracs * s.duration)
        for q, qd in zip(qs, qds, strict=True):
            worst = max(worst, float(np.max(np.abs(orc.rnea(q, qd, s.qdd)) / effort)))
    return worst - 1.0


def _tight(prob: Problem, sw: Plan) -> Problem:
    orc = oracle.for_arm(prob.arm)
    peak, grav = np.zeros(prob.dof), np.zeros(prob.dof)
    for s in sw.segments:
        for tau in (0.0, s.duration):
            q, qd = s.state_at(tau)
            peak = np.maximum(peak, np.abs(orc.rnea(q, qd, s.qdd)))
            grav = np.maximum(grav, np.abs(orc.gravity(q)))
    floor = 0.05 * prob.arm.max_effort
    lim = replace(prob.limits, max_effort=np.maximum(np.maximum(0.5 * peak, 1.3 * grav), floor))
    return replace(prob, limits=lim, torque_limits=True)


def _run(prob: Problem, sw: Plan) -> dict[str, Plan]:
    return {"switching": sw,
            "optimal": optimal.plan(prob, warm_start=sw, time_limit=60.0,
                                    extra_starts=0 if prob.torque_limits else 1),
            "topp_linear": topp.plan(prob, reference=sw, path="linear"),
            "topp_spline": topp.plan(prob, reference=sw, path="spline")}


def _category(arm: Any, lim: Limits, points: int, torque: bool,
              free_positions: bool = False) -> dict[str, Any]:
    rows = []
    for seed in SEEDS:
        prob = _problem(arm, lim, seed, points, free_positions)
        sw = switching.plan(prob)
        if torque:  # effort limits that bind; switching honours them too
            prob = _tight(prob, sw)
            sw = switching.plan(prob)
        plans = _run(prob, sw)
        row: dict[str, Any] = {"plans": plans,
                               "verified": {k: _verified(k, p, prob) for k, p in plans.items()},
                               "violation": {k: verify(p, prob).max_violation
                                             for k, p in plans.items()}}
        if torque:
            row["sw_torque"] = _node_torque_ratio(sw, prob)
            row["op_torque"] = _node_torque_ratio(plans["optimal"], prob)
            row["mid_torque"] = {k: _quarter_excess(p, prob) for k, p in plans.items() if p.ok}
            row["dense_torque"] = {k: dense_torque_excess(p, prob)
                                   for k, p in plans.items() if p.ok}
        rows.append(row)
    return {"points": points, "torque": torque, "free_positions": free_positions, "rows": rows}


def _verified(name: str, plan: Plan, prob: Problem) -> bool:
    """The verifier's verdict under the method's own tolerances (what makes it "ok")."""
    caps = methods.get(name.split("_")[0]).capabilities
    return verify(plan, prob, caps.tolerance, caps.torque_tolerance).ok


def _quarter_excess(plan: Plan, prob: Problem) -> float:
    """Largest relative excess of |tau| over the effort at the quarter points of every
    segment (0 within)."""
    tau = sampled_torques(prob.arm, plan, TORQUE_FRACTIONS)
    return float(max(0.0, np.max(np.abs(tau) / prob.effort) - 1.0))


def _med(values: list[float]) -> float:
    return statistics.median(values) if values else float("nan")


def _summary(cat: dict[str, Any]) -> list[str]:
    rows = cat["rows"]
    sw_d = [r["plans"]["switching"].duration for r in rows]
    sw_t = [r["plans"]["switching"].compute_time for r in rows]
    cells = [_label(cat), str(len(rows))]
    for m in METHODS:
        ok = [i for i, r in enumerate(rows) if r["plans"][m].ok]
        dr = [rows[i]["plans"][m].duration / sw_d[i] for i in ok]
        tr = [rows[i]["plans"][m].compute_time / sw_t[i] for i in ok]
        cells.append(f"{_med(dr):.4f} ({len(ok)} ok)")
        cells.append(f"{_med(tr):.0f}x")
    cells.append(f"{_med(sw_t) * 1e3:.2f}")
    op = [r["plans"]["optimal"] for r in rows]
    better = [sw_d[i] / p.duration - 1 for i, p in enumerate(op) if p.ok]
    n_better = sum(b > 1e-6 for b in better)
    cells.append(f"{n_better}/{len(rows)} (max {100 * max(better, default=0):.2f}%)")
    return cells


def _label(cat: dict[str, Any]) -> str:
    return (f"{cat['points']}-point" + (", torque" if cat["torque"] else "")
            + (", free positions" if cat.get("free_positions") else ""))


def _details(cats: list[dict[str, Any]]) -> list[str]:
    out = []
    for cat in cats:
        rows = cat["rows"]
        op = [r["plans"]["optimal"] for r in rows]
        builds = [p.info.get("build_time", 0.0) for p in op if p.info.get("build_time")]
        solves = [p.info.get("solve_time", 0.0) for p in op]
        iters = [p.info.get("iterations", 0) for p in op]
        viol = {m: max(r["violation"][m] for r in rows) for m in ("switching", *METHODS)}
        ver = {m: sum(r["verified"][m] for r in rows) for m in ("switching", *METHODS)}
        line = (f"- {_label(cat)}: IPOPT build "
                f"{_med(builds) * 1e3:.0f} ms (fresh shapes), solve {_med(solves) * 1e3:.0f} ms "
                f"median (all starts), {_med(iters):.0f} iterations; verifier ok "
                + ", ".join(f"{m} {ver[m]}/{len(rows)}" for m in ver)
                + "; worst violation " + ", ".join(f"{m} {viol[m]:.1e}" for m in viol))
        if cat["torque"]:
            sw_tq = _med([r["sw_torque"] for r in rows])
            line += (f"; switching node torque/limit median {sw_tq:.2f}, IPOPT worst "
                     f"{max(r['op_torque'] for r in rows):.6f} (Pinocchio, at nodes)")
            worst = {m: max((r["mid_torque"].get(m, 0.0) for r in rows), default=0.0)
                     for m in METHODS}
            line += ("; worst torque excess at segment quarter points (recurrence) " +
                     ", ".join(f"{m} {100 * v:.2f}%" for m, v in worst.items()))
            dense = {m: max((r["dense_torque"].get(m, -1.0) for r in rows), default=-1.0)
                     for m in METHODS}
            line += ("; worst max(|τ|/effort) - 1 at 65 points per segment (Pinocchio) " +
                     ", ".join(f"{m} {100 * v:+.2f}%" for m, v in dense.items()))
        out.append(line)
    return out


def main() -> str:
    arm = robots.get("puma560")
    lim = Limits.from_arm(arm)
    t0 = time.perf_counter()
    cats = [_category(arm, lim, points, torque) for torque in (False, True) for points in SHAPES]
    cats.insert(2, _category(arm, lim, 5, False, free_positions=True))
    head = ["problems", "n"]
    for m in METHODS:
        head += [f"{m} duration / switching", f"{m} compute / switching"]
    head += ["switching compute ms", "IPOPT better than switching"]
    lines = ["## Baselines: switching vs exact time-optimal (IPOPT) vs TOPP (toppra)", "",
             "PUMA 560, seeded random waypoints (15-85% of each joint range), rest at start "
             "and goal, free via velocities (free positions: about half the via positions "
             "free as well). Medians over the set; ratios against the "
             "switching plan measured in the same run. IPOPT is warm-started from the "
             "switching plan plus one extra start (three-phase profile; torque-limited: the "
             "switching plan slowed until its node torques fit, no extra start); TOPP uses 100 "
             "gridpoints per waypoint interval with free vias fixed to the switching plan's "
             "values. With torque limits every method plans under them (the switching "
             "plan is effort-limited).", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(_summary(c)) + " |" for c in cats]
    lines += ["", *_details(cats), "",
              f"_Total {time.perf_counter() - t0:.1f} s; `python -m benchmarks.run baselines`._"]
    return "\n".join(lines)


def between_checks(seeds: range = SEEDS) -> str:
    """IPOPT only, torque-limited set: how far the torque exceeds its limit between
    the check points (dense Pinocchio), with duration against the switching plan."""
    arm = robots.get("puma560")
    lim = Limits.from_arm(arm)
    lines = [f"## IPOPT torque between check points (fractions {optimal.TORQUE_FRACTIONS}, "
             f"hull {optimal.TORQUE_HULL})", "",
             "| problem | duration / switching | excess at quarter points | excess at 65 "
             "points/segment | build s | solve s | iterations |", "|---|---|---|---|---|---|---|"]
    worst = -1.0
    for points in SHAPES:
        for seed in seeds:
            prob = _problem(arm, lim, seed, points)
            sw = switching.plan(prob)
            prob = _tight(prob, sw)
            op = optimal.plan(prob, warm_start=sw, time_limit=120.0)
            if not op.ok:
                lines.append(f"| {points}-point seed {seed} | {op.status}: {op.reason} | | | | | |")
                continue
            dense = dense_torque_excess(op, prob)
            worst = max(worst, dense)
            lines.append(f"| {points}-point seed {seed} | {op.duration / sw.duration:.5f} | "
                         f"{100 * _quarter_excess(op, prob):.2f}% | {100 * dense:+.2f}% | "
                         f"{op.info['build_time']:.2f} | {op.info['solve_time']:.2f} | "
                         f"{op.info['iterations']} |")
    lines += ["", f"Worst excess between check points: {100 * worst:+.2f}%."]
    return "\n".join(lines)


if __name__ == "__main__":
    print(between_checks() if "--between" in sys.argv else main())
