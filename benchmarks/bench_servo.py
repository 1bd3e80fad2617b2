"""The servo measurements: every controller on the Puma 560.

Plans: the product's own switching plans (``planners.problem.build`` then
``planners.switching.plan``, D/E per segment from
``planners.pipeline`` (options.dynamics), as the service returns them with
``options.dynamics``), built by ``servo.switching_plans.random_plan``: seeds
0..2, five waypoints rest to rest, the arm stopping at waypoint 1 (where the
payload is picked up) and waypoint 3 (the last move keeps the hand still, for
joint locking), via 2's velocity free; velocity and acceleration scaling the
largest of 1, 0.8, ... whose sampled torques are within the effort limits.
Plant: Pinocchio ABA, RK4 at 2 kHz under a 1 kHz servo, torques held (ZOH).
Conditions: the exact model; the true arm 10 % heavier than the controller
believes (every link's mass and inertia ×1.1); an unknown 2 kg payload picked
up at waypoint 1; and a push (400/400/200 N·m on joints 1–3 for 50 ms at
t = 0.5 s, actuators saturated).

Each table cell is the median over the plans. The anchor is the exact
controller measured in the same run (the recurrence compiled to C, the default;
``exact-interpreted`` is the numpy recurrence). ``typical`` in these tables
follows its own plan's typical trajectory (distance ~0); the section "Typical
trajectories" has it on other, nearby plans. Then: the real-time figure for 10 s
of motion, and the payload experiment (identification and J update).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from benchmarks import bench_servo_typical, ruckig_anchor
from dynamics import robots
from dynamics.model import Arm, Body
from planners.motion import Plan
from servo import methods, report, simulate
from servo import payload as servo_payload
from servo import switching_plans as sw
from servo.controllers import Controller
from servo.plant import PlantOptions, Push
from servo.reference import Reference, sample

SEEDS = (0, 1, 2)
REPEATS = 5  # timed runs per real-time row (the machine is shared: medians)
REST_AT = (1, 3)  # stop at the pick point and before the hand-still move
STILL_HAND = (3,)  # the last move keeps the wrist joints still
BLOCK = Body(2.0, np.array([0.0, 0.02, 0.1]), np.eye(3) * 2.0 * 0.1**2 / 6, name="block")
PUSH = Push(0.5, 0.05, np.array([400.0, 400.0, 200.0, 0.0, 0.0, 0.0]))


def heavier(arm: Arm, factor: float) -> Arm:
    """The arm with every link's mass and inertia scaled by ``factor``."""
    bodies = tuple(Body(b.mass * factor, b.com, b.inertia * factor, b.name, b.strict)
                   for b in arm.bodies)
    return Arm(arm.name, arm.joints, bodies, arm.gravity, arm.base, arm.tool, arm.source,
               arm.spherical_wrist)


def _conditions(arm: Arm, plan_start: float) -> dict[str, tuple[Arm, PlantOptions]]:
    return {"exact model": (arm, PlantOptions()),
            "10% mass error": (heavier(arm, 1.1), PlantOptions()),
            "unknown 2 kg payload": (arm, PlantOptions(payload=BLOCK, payload_time=plan_start)),
            "push": (arm, PlantOptions(pushes=[PUSH], saturate=True))}


def _row(name: str, rows: list[dict[str, Any]]) -> dict[str, Any]:
    med: dict[str, Any] = {k: float(np.median([r[k] for r in rows])) for k in
           ("max_error_overall", "saturation_time", "evaluations_per_second", "mean_step_us",
            "real_time_factor", "controller_real_time_factor")}
    med["rms"] = float(np.median([max(r["rms_error"]) for r in rows]))
    med["final"] = float(np.median([max(r["final_error"]) for r in rows]))
    med["peak_torque"] = float(np.median([max(r["peak_torque"]) for r in rows]))
    med["controller"] = name
    return med


def bench_plan(arm: Arm, seed: int) -> Plan:
    """The seeded 5-waypoint switching plan of every servo figure."""
    return sw.random_plan(arm, seed=seed, rest_at=REST_AT, still_hand=STILL_HAND)


def plan_table(plans: list[Plan]) -> str:
    """What the controllers follow: one row per seeded plan."""
    lines = ["| seed | duration (s) | segments | shortest segment (s) | waypoint times (s) "
             "| scaling | peak |τ| / effort per joint |", "|---|---|---|---|---|---|---|"]
    for seed, p in zip(SEEDS, plans, strict=True):
        ratio = ", ".join(f"{r:.2f}" for r in p.info["torque"]["ratio"])
        times = ", ".join(f"{t:.3f}" for t in p.waypoint_times)
        lines.append(f"| {seed} | {p.duration:.3f} | {len(p.segments)} "
                     f"| {min(x.duration for x in p.segments):.2g} | {times} "
                     f"| {p.info['scaling']} | {ratio} |")
    return "\n".join(lines)


def controller_tables(arm: Arm, plans: list[Plan]
                      ) -> tuple[str, dict[str, dict[str, dict[str, Any]]]]:
    refs: list[Reference] = [sample(plan, hold=0.3) for plan in plans]
    names = [n for n in methods.names() if methods.available(n)]
    out: list[str] = []
    results: dict[str, dict[str, dict[str, Any]]] = {}
    for cond in _conditions(arm, 0.0):
        per: dict[str, list[dict[str, Any]]] = {n: [] for n in names}
        for ref in refs:
            true_arm, opts = _conditions(arm, ref.plan.waypoint_times[1])[cond]
            for n in names:
                log = simulate.simulate(arm, methods.make(n, arm, ref), opts, true_arm)
                per[n].append(report.summarize(log))
        results[cond] = {n: _row(n, rows) for n, rows in per.items()}
        exact = results[cond]["exact"]
        lines = [f"### {cond}", "",
                 "| controller | max err (rad) | × exact | rms | final | peak cmd τ (N·m) "
                 "| sat (s) | evals/s | µs/step | RTF | ctl RTF |", "|" + "---|" * 11]
        for n in names:
            r = results[cond][n]
            ratio = r["max_error_overall"] / max(exact["max_error_overall"], 1e-300)
            lines.append(
                f"| {n} | {r['max_error_overall']:.3g} | {ratio:.3g} | {r['rms']:.3g} "
                f"| {r['final']:.3g} | {r['peak_torque']:.3g} | {r['saturation_time']:.3g} "
                f"| {r['evaluations_per_second']:.4g} | {r['mean_step_us']:.3g} "
                f"| {r['real_time_factor']:.3g} | {r['controller_real_time_factor']:.3g} |")
        out += [*lines, ""]
    return "\n".join(out), results


class PlantOnly(Controller):
    """The timing anchor: zero torque, no work (the arm falls; the plant's cost
    does not depend on its state)."""

    name = "plant alone"

    def torque(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return np.zeros_like(q)


def _controller(name: str, arm: Arm, ref: Reference) -> Controller:
    return PlantOnly(arm, ref) if name == PlantOnly.name else methods.make(name, arm, ref)


def real_time(arm: Arm, anchor: float | None) -> str:
    """10 s at 1 kHz (a 9-waypoint switching plan back and forth at scaling
    0.35, then held): wall time of the whole loop per controller and plant
    rate. The rows are run interleaved, REPEATS rounds, medians, so a load
    change on the shared machine hits every row alike; the anchor is the plant
    alone (:class:`PlantOnly`) in the same rounds, and Ruckig for the machine
    (``anchor`` µs per calculate(); the RTF on the issue's machine is the RTF
    here divided by its scale factor). The thread's CPU time is given beside the
    wall time (on the shared machine the wall time includes other processes'
    turns). ``exact`` is the default path (compiled recurrence); ``typical``
    follows its own plan's stored typical trajectory."""
    points = [np.array(p) for p in ([0.0, 0.8, -1.6, 0.0, 0.6, 0.0],
                                    [0.6, 0.4, -1.0, 0.8, -0.4, 1.0])]
    route = [points[i % 2] for i in range(9)]
    plan = sw.plan(arm, route, scaling=0.35)  # a switching plan, free via velocities
    ref = sample(plan, hold=max(0.0, 10.0 - plan.duration))
    rows = [(n, sub) for n in ("exact", "exact-interpreted", "typical", "paul",
                               "predictor-corrector", PlantOnly.name)
            for sub in ((2,) if n == "exact-interpreted" else (2, 10))]  # numpy: slow
    walls: dict[tuple[str, int], list[float]] = {r: [] for r in rows}
    cpus: dict[tuple[str, int], list[float]] = {r: [] for r in rows}
    steps: dict[tuple[str, int], list[float]] = {r: [] for r in rows}
    motion = 0.0
    for _ in range(REPEATS):
        for name, sub in rows:
            t0, c0 = time.perf_counter(), time.thread_time()
            log = simulate.simulate(arm, _controller(name, arm, ref), PlantOptions(substeps=sub))
            walls[name, sub].append(time.perf_counter() - t0)
            cpus[name, sub].append(time.thread_time() - c0)
            steps[name, sub].append(report.summarize(log)["mean_step_us"])
            motion = log.motion_seconds
    scale = ruckig_anchor.scale(anchor)
    lines = [ruckig_anchor.line(anchor), "",
             "| controller | plant | motion (s) | wall (s) | RTF | RTF scaled to the issue's "
             "machine | CPU (s) | RTF by CPU time, scaled | wall ÷ plant alone "
             "| µs/step (controller) |", "|" + "---|" * 10]
    for name, sub in rows:
        wall, cpu = float(np.median(walls[name, sub])), float(np.median(cpus[name, sub]))
        alone = float(np.median(walls[PlantOnly.name, sub]))
        lines.append(f"| {name} | RK4 {sub} kHz | {motion:.3g} | {wall:.3g} "
                     f"| {motion / wall:.3g} | {motion / (wall * scale):.3g} | {cpu:.3g} "
                     f"| {motion / cpu:.3g}, {motion / (cpu * scale):.3g} "
                     f"| {wall / alone:.3g} | {np.median(steps[name, sub]):.3g} |")
    return "\n".join(lines)


def pc_sweep(arm: Arm) -> str:
    """Predictor-corrector's threshold and cooldown under the push and under
    the 10 % mass error (seed 1)."""
    ref = sample(bench_plan(arm, 1), hold=0.3)
    cases = {"push": (arm, PlantOptions(pushes=[PUSH], saturate=True)),
             "10% mass error": (heavier(arm, 1.1), PlantOptions())}
    lines = ["| condition | threshold (rad) | cooldown (ticks) | max err | final | evals/s |",
             "|---|---|---|---|---|---|"]
    for cond, (true_arm, opts) in cases.items():
        exact = report.summarize(simulate.simulate(arm, methods.make("exact", arm, ref), opts,
                                                   true_arm))
        lines.append(f"| {cond} | exact controller | - | {exact['max_error_overall']:.3g} "
                     f"| {max(exact['final_error']):.3g} | 1000 |")
        for threshold in (2e-3, 1e-2):
            for cooldown in (1, 5, 20):
                ctl = methods.make("predictor-corrector", arm, ref, threshold=threshold,
                                   cooldown=cooldown)
                r = report.summarize(simulate.simulate(arm, ctl, opts, true_arm))
                lines.append(f"| {cond} | {threshold:g} | {cooldown} "
                             f"| {r['max_error_overall']:.3g} | {max(r['final_error']):.3g} "
                             f"| {r['evaluations_per_second']:.4g} |")
    return "\n".join(lines)


def payload_section(arm: Arm) -> str:
    plan = sw.random_plan(arm, seed=2, rest_at=(1,))  # stops at the pick point
    ref = sample(plan, hold=0.2)
    t_pick = plan.waypoint_times[1]
    light = Body(0.0027, np.array([0.0, 0.0, 0.05]), np.eye(3) * 1e-6, name="ball")
    out = servo_payload.experiment(arm, ref, BLOCK, t_pick=t_pick, t_update=t_pick + 0.05,
                                   longest_dimension=0.1, light=light)
    ident = out["identified"]
    lines = [f"2 kg block, centre of mass {out['com']} m in the last frame, picked up at "
             f"t = {t_pick:.3f} s; J updated 50 ms later. Identification (wrist and elbow "
             f"kicked, {ident['samples']} samples, acceleration noise {ident['noise']} rad/s²): "
             f"mass {ident['mass']:.4f} kg (error {ident['mass_error']:.3g}), centre of mass "
             f"error {ident['com_error'] * 1e3:.3g} mm.", "",
             "| route | rms before pick | rms while unknown | rms after update "
             "| max after update | final |", "|---|---|---|---|---|---|"]
    for route, w in [*out["routes"].items(), ("ignore 2.7 g ball", out["light"]["ignored"])]:
        lines.append(f"| {route} | {w['rms_before_pick']:.3g} | {w['rms_unknown']:.3g} "
                     f"| {w['rms_after_update']:.3g} | {w['max_after_update']:.3g} "
                     f"| {w['final']:.3g} |")
    lines.append("")
    lines.append(f"The ball is negligible by the 1 %-of-effort rule: {out['light']['negligible']} "
                 f"(largest torque change {out['light']['torque_change']:.2g} of the limit).")
    return "\n".join(lines)


def main() -> str:
    anchor = ruckig_anchor.calculate_us()
    arm = robots.get("puma560")
    plans = [bench_plan(arm, seed) for seed in SEEDS]
    tables, results = controller_tables(arm, plans)
    perfect = results["exact model"]
    push = results["push"]
    paul, exact = perfect["paul-interval"], perfect["exact"]
    goals = [
        f"- exact computed torque, perfect model: max error {exact['max_error_overall']:.3g} rad "
        f"(goal ≤ 1e-5).",
        f"- Paul every 10 ms: {paul['max_error_overall'] / exact['max_error_overall']:.3g}× "
        f"the exact error with 0 evaluations in the loop (exact: "
        f"{exact['evaluations_per_second']:.4g}/s); per segment: "
        f"{perfect['paul']['max_error_overall'] / exact['max_error_overall']:.3g}×.",
        f"- push: peak error exact {push['exact']['max_error_overall']:.3g}, Paul "
        f"{push['paul']['max_error_overall']:.3g}, open loop "
        f"{push['open-loop']['max_error_overall']:.3g}, predictor–corrector "
        f"{push['predictor-corrector']['max_error_overall']:.3g} rad at "
        f"{push['predictor-corrector']['evaluations_per_second']:.4g} evaluations/s; final "
        f"error PC {push['predictor-corrector']['final']:.3g}, Paul {push['paul']['final']:.3g}.",
    ]
    return "\n".join(["## Servo: controllers on the Puma 560", "", __doc__ or "", *goals, "",
                      "### The plans", "", plan_table(plans), "", tables,
                      "### Predictor–corrector: threshold and cooldown", "",
                      pc_sweep(arm), "", "### Typical trajectories", "",
                      bench_servo_typical.section(arm), "",
                      "### 10 s of motion at 1 kHz", "", real_time(arm, anchor), "",
                      "### Payload", "", payload_section(arm), ""])


if __name__ == "__main__":
    print(main())
