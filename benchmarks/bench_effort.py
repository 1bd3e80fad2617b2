"""Effort-limited switching plans (issue 14): quality against IPOPT with torque
limits on the same requests, torque feasibility by Pinocchio, compute time against
Ruckig, the robots' default limits, and a saturating servo.

- quality: seeded 3-6 waypoint moves (free via velocities) for puma560, ur5,
  panda and stanford, without and with a 2 kg payload, ``torque_limits`` on and
  the acceleration limits widened tenfold (the effort binds on the large joints);
  switching duration ÷ ``optimal`` (IPOPT warm-started from it, which can only
  improve it) on the same request; every switching plan's largest |tau| /
  max_effort by Pinocchio's RNEA at 101 points per segment;
- speed: 6-DOF (Puma 560), 5 waypoints, free vias, torque limits: median compute
  time, beside Ruckig's ``calculate()`` (6-DOF, two points, 2nd order) in the same
  run; times are also given scaled to the machine where Ruckig takes 1.2 µs;
- defaults: the robots' default limits, kinematic plans against torque-limited ones
  (whose acceleration box defaults to ``recurrence.peak_acceleration``);
- servo: the plant with saturating actuators following plans made with
  ``effort_scaling`` 0.9 (computed torque, the exact controller), against the
  default (kinematic) Panda plan.

Run: ``python -m benchmarks.run effort`` (~20-40 min: IPOPT takes seconds to
minutes per torque-limited problem).
"""

from __future__ import annotations

import statistics
import time
from typing import Any

import numpy as np

from dynamics import oracle, robots
from dynamics.model import Arm
from planners import optimal, request, switching
from planners.motion import Plan
from planners.problem import Payload, Problem

ROBOTS = ("puma560", "ur5", "panda", "stanford")
PAYLOAD = Payload(2.0, (0.0, 0.0, 0.05), (0.002, 0.002, 0.002))
CASES = 3
IPOPT_LIMIT = 300.0
WIDEN = 10.0
RUCKIG_US = 1.2


def waypoints(arm: Arm, rng: np.random.Generator, count: int) -> list[dict[str, Any]]:
    """``count`` seeded joint waypoints within 60 % of the range around its middle."""
    lo, hi = arm.min_position, arm.max_position
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    return [{"q": (mid + rng.uniform(-0.6, 0.6, arm.dof) * half).tolist()}
            for _ in range(count)]


def pinocchio_ratio(arm: Arm, plan: Plan, effort: np.ndarray, per: int = 101) -> float:
    """max |tau| / effort by Pinocchio's RNEA at ``per`` points of every segment."""
    orc = oracle.for_arm(arm)
    worst = 0.0
    for s in plan.segments:
        for tau in np.linspace(0.0, s.duration, per):
            q, qd = s.state_at(tau)
            worst = max(worst, float(np.max(np.abs(orc.rnea(q, qd, s.qdd)) / effort)))
    return worst


def ruckig_us() -> float:
    """Median µs of Ruckig's ``calculate()``: 6-DOF, two points, 2nd order, from Python."""
    from ruckig import InputParameter, Ruckig, Trajectory

    n = 6
    otg, inp, traj = Ruckig(n), InputParameter(n), Trajectory(n)
    inp.current_position, inp.current_velocity = [0.0] * n, [0.1] * n
    inp.current_acceleration, inp.target_acceleration = [0.0] * n, [0.0] * n
    inp.target_position, inp.target_velocity = [0.5] * n, [-0.1] * n
    inp.max_velocity, inp.max_acceleration = [2.0] * n, [5.0] * n
    inp.max_jerk = [float("inf")] * n
    runs = []
    for _ in range(15):
        t0 = time.perf_counter()
        for _ in range(2000):
            otg.calculate(inp, traj)
        runs.append((time.perf_counter() - t0) / 2000 * 1e6)
    return statistics.median(runs)


def _problem(arm: Arm, wps: list[dict[str, Any]], payload: bool, **options: Any) -> Problem:
    """Torque limits on, acceleration limits ``WIDEN`` times the nominal ones (IPOPT
    struggles with the default box under torque limits, hundreds of times wider)."""
    limits = {"max_acceleration": (WIDEN * arm.max_acceleration).tolist()}
    return request.build(arm, wps, limits, torque_limits=True,
                         payload=PAYLOAD if payload else None, **options)


def quality() -> tuple[list[str], dict[str, Any]]:
    """One row per problem; the ratio statistics."""
    rows, ratios, worst_torque, failed = [], [], 0.0, []
    for name in ROBOTS:
        arm = robots.get(name)
        for payload in (False, True):
            rng = np.random.default_rng([14, len(name), payload])
            for case in range(CASES):
                wps = waypoints(arm, rng, 3 + case)
                prob = _problem(arm, wps, payload)
                sw = switching.plan(prob)
                t0 = time.perf_counter()
                op = optimal.plan(prob, warm_start=sw, time_limit=IPOPT_LIMIT)
                ipopt_s = time.perf_counter() - t0
                torque = pinocchio_ratio(prob.arm, sw, prob.limits.max_effort)
                worst_torque = max(worst_torque, torque)
                ratio = sw.duration / op.duration if op.ok else float("nan")
                if op.ok:
                    ratios.append(ratio)
                else:
                    failed.append(f"{name}{'+2kg' if payload else ''} case {case}: {op.status}")
                rows.append(f"| {name}{' + 2 kg' if payload else ''} | {len(wps)} | "
                            f"{sw.duration:.4f} | {op.duration if op.ok else float('nan'):.4f} | "
                            f"{ratio:.4f} | {torque:.6f} | {sw.compute_time * 1e3:.1f} | "
                            f"{ipopt_s:.1f} |")
    stats = {"median": statistics.median(ratios) if ratios else float("nan"),
             "worst": max(ratios) if ratios else float("nan"),
             "p90": float(np.percentile(ratios, 90)) if ratios else float("nan"),
             "count": len(ratios), "torque": worst_torque, "failed": failed}
    return rows, stats


def speed(anchor_us: float) -> dict[str, float]:
    """Median compute time (ms) of torque-limited 5-waypoint Puma 560 plans, free vias."""
    arm = robots.get("puma560")
    rng = np.random.default_rng(2026)
    probs = [_problem(arm, waypoints(arm, rng, 5), False) for _ in range(8)]
    for p in probs:
        switching.plan(p)  # compiled kernels and libraries loaded
    runs = []
    for _ in range(5):
        for p in probs:
            t0 = time.perf_counter()
            switching.plan(p)
            runs.append(time.perf_counter() - t0)
    ms = statistics.median(runs) * 1e3
    return {"ms": ms, "scaled_ms": ms * RUCKIG_US / anchor_us,
            "ruckig_ratio": ms * 1e3 / anchor_us}


def defaults() -> list[str]:
    """Per robot: kinematic plans (default limits) vs torque-limited ones."""
    rows = []
    for name in ROBOTS:
        arm = robots.get(name)
        rng = np.random.default_rng([15, len(name)])
        kin_peak, tl_peak, shorter = [], [], []
        for _ in range(6):
            wps = waypoints(arm, rng, 4)
            kin = switching.plan(request.build(arm, wps))
            tl = switching.plan(request.build(arm, wps, torque_limits=True))
            kin_peak.append(pinocchio_ratio(arm, kin, arm.max_effort, 21))
            tl_peak.append(pinocchio_ratio(arm, tl, arm.max_effort))
            shorter.append(tl.duration / kin.duration)
        rows.append(f"| {name} | {max(kin_peak):.3f} | {sum(p > 1 for p in kin_peak)}/6 | "
                    f"{max(tl_peak):.6f} | {statistics.median(shorter):.3f} "
                    f"({min(shorter):.3f}-{max(shorter):.3f}) |")
    return rows


def _exceeding(arm: Arm) -> list[dict[str, Any]]:
    """The first of seeded 4-waypoint moves (the whole range) whose default plan
    demands more than the arm's effort (Pinocchio, 21 points per segment)."""
    rng = np.random.default_rng(17)
    lo, hi = arm.min_position, arm.max_position
    for _ in range(50):
        wps = [{"q": (lo + (hi - lo) * rng.uniform(0.05, 0.95, arm.dof)).tolist()}
               for _ in range(4)]
        if pinocchio_ratio(arm, switching.plan(request.build(arm, wps)), arm.max_effort,
                           21) > 1.0:
            return wps
    raise RuntimeError(f"no seeded default {arm.name} plan exceeds its effort")


def servo_rows() -> list[str]:
    """Saturating plant, exact computed torque, along default and scaled plans."""
    from servo import methods
    from servo.plant import PlantOptions
    from servo.reference import sample
    from servo.simulate import simulate

    rows = []
    for name in ("panda", "puma560"):
        arm = robots.get(name)
        wps = _exceeding(arm) if name == "panda" else waypoints(arm,
                                                                np.random.default_rng(16), 4)
        cases = (("default limits, kinematic (the method alone: the pipeline replans "
                  "it within the effort)", request.build(arm, wps)),
                 ("torque limits, effort_scaling 0.9",
                  request.build(arm, wps, torque_limits=True, effort_scaling=0.9)))
        for label, prob in cases:
            plan = switching.plan(prob)
            log = simulate(arm, methods.make("exact", arm, sample(plan)),
                           PlantOptions(saturate=True))
            dt = float(log.times[1] - log.times[0])
            sat_s = float(log.saturated.any(axis=1).sum()) * dt
            err = float(np.max(np.abs(log.error)))
            peak = pinocchio_ratio(arm, plan, arm.max_effort, 21)
            rows.append(f"| {name} | {label} | {plan.duration:.3f} | {peak:.3f} | {sat_s:.3f} | "
                        f"{err:.2e} |")
    return rows


def main() -> str:
    anchor = ruckig_us()
    fast = speed(anchor)
    rows, stats = quality()
    out = ["## Effort-limited switching plans (issue 14)", "",
           f"Ruckig `calculate()` in this run: {anchor:.2f} µs (reference machine: "
           f"{RUCKIG_US} µs).", "",
           f"**Speed**: torque-limited 6-DOF 5-waypoint plans (Puma 560, free vias): median "
           f"**{fast['ms']:.2f} ms** ({fast['scaled_ms']:.2f} ms scaled to the reference "
           f"machine; {fast['ruckig_ratio']:.0f}x Ruckig's 2-point call).", "",
           f"**Quality** ({stats['count']} problems with an IPOPT answer): switching ÷ IPOPT "
           f"median **{stats['median']:.4f}**, p90 {stats['p90']:.4f}, worst "
           f"**{stats['worst']:.4f}**; largest |tau| / max_effort of any switching plan "
           f"(Pinocchio, 101 points per segment): {stats['torque']:.7f}."
           + (f" IPOPT gave no plan: {'; '.join(stats['failed'])}." if stats["failed"] else ""),
           "", "| robot | waypoints | switching s | IPOPT s | ratio | max tau/effort | "
           "switching ms | IPOPT s (wall) |", "|---|---|---|---|---|---|---|---|", *rows, "",
           "**Default limits** (6 seeded 4-waypoint moves per robot; peak |tau| / max_effort "
           "by Pinocchio):", "",
           "| robot | kinematic plan: worst peak | over effort | torque-limited: worst peak | "
           "torque-limited ÷ kinematic duration (median, range) |", "|---|---|---|---|---|",
           *defaults(), "",
           "**Servo** (exact computed torque at 1 kHz on the Pinocchio plant with saturating "
           "actuators; the Panda's move: the first seeded one whose default plan exceeds "
           "the effort):", "", "| robot | plan | duration s | plan's peak tau/effort | "
           "saturated s | max tracking error rad |", "|---|---|---|---|---|---|",
           *servo_rows()]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    print(main())
