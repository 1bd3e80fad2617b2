"""Dynamics benchmark: the recurrence (numpy single / batched, compiled C single
/ batched, casadi Function) and Uicker/Kahn against Pinocchio's rnea (through
``dynamics.oracle``) on the same states; op counts; fixed-point error; payload
identification error against torque noise.

Run: ``.venv/bin/python -m benchmarks.run dynamics`` (or ``make bench``).
Timings are medians of repeated runs, in µs per state; ratios are against
pin.rnea measured in the same run.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from benchmarks.timing import median_us
from dynamics import fast, fixed, lagrange, opcount, oracle, payload, recurrence, robots
from dynamics.model import Arm

STATES = 1000




def _paired_ratio(fn: Callable[[], object], anchor: Callable[[], object], number: int,
                  repeat: int = 9) -> float:
    """Median over ``repeat`` interleaved runs of time(fn) / time(anchor) (the
    machine is shared: pairing cancels most of the load drift)."""
    ratios = []
    for _ in range(repeat):
        times = []
        for f in (fn, anchor):
            t0 = time.perf_counter()
            for _ in range(number):
                f()
            times.append(time.perf_counter() - t0)
        ratios.append(times[0] / times[1])
    return statistics.median(ratios)


def _states(arm: Arm, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    lo, hi = np.clip(arm.min_position, -np.pi, np.pi), np.clip(arm.max_position, -np.pi, np.pi)
    q = rng.uniform(lo, hi, (count, arm.dof))
    qd = rng.uniform(-1, 1, (count, arm.dof)) * arm.max_velocity
    qdd = rng.uniform(-1, 1, (count, arm.dof)) * arm.max_acceleration
    return q, qd, qdd


def timing_rows(arm: Arm) -> list[tuple[str, float]]:
    """(label, µs per state) for every method on ``arm``."""
    orc = oracle.for_arm(arm)
    comp = fast.compiled(arm)
    cas = recurrence.casadi_function(arm)
    q, qd, qdd = _states(arm, STATES)
    a, b, c = q[0], qd[0], qdd[0]

    def pin_loop() -> None:
        for k in range(STATES):
            orc.rnea(q[k], qd[k], qdd[k])

    per = float(STATES)
    return [
        ("pin.rnea single call (anchor)", median_us(lambda: orc.rnea(a, b, c), 2000)),
        ("pin.rnea looped over 1000 states, per state", median_us(pin_loop, 3) / per),
        (f"compiled recurrence ({comp.backend}) single call",
         median_us(lambda: comp.torques(a, b, c), 2000)),
        (f"compiled recurrence ({comp.backend}) batch of 1000, per state",
         median_us(lambda: comp.torques(q, qd, qdd), 20) / per),
        ("casadi Function call (SX VM), single", median_us(lambda: cas(a, b, c), 200)),
        ("numpy recurrence single call", median_us(lambda: recurrence.torques(arm, a, b, c),
                                                    50)),
        ("numpy recurrence batch of 1000, per state",
         median_us(lambda: recurrence.torques(arm, q, qd, qdd), 3) / per),
        ("numpy Uicker/Kahn single call", median_us(lambda: lagrange.torques(arm, a, b, c), 3)),
        ("numpy Uicker/Kahn batch of 1000, per state",
         median_us(lambda: lagrange.torques(arm, q, qd, qdd), 1, 3) / per),
        ("numpy D, E (Paul) batch of 1000, per state",
         median_us(lambda: recurrence.terms(arm, q, qd), 3) / per),
    ]


def goal_ratios(arm: Arm) -> tuple[float, float]:
    """Paired ratios: compiled single / pin.rnea single, and compiled batch of
    1000 / pin.rnea looped over the same 1000 states."""
    orc, comp = oracle.for_arm(arm), fast.compiled(arm)
    q, qd, qdd = _states(arm, STATES)
    a, b, c = q[0], qd[0], qdd[0]

    def pin_loop() -> None:
        for k in range(STATES):
            orc.rnea(q[k], qd[k], qdd[k])

    single = _paired_ratio(lambda: comp.torques(a, b, c), lambda: orc.rnea(a, b, c), 2000)
    batch = _paired_ratio(lambda: comp.torques(q, qd, qdd), pin_loop, 3)
    return single, batch


def timing_table(arm: Arm) -> str:
    rows = timing_rows(arm)
    r_single, r_batch = goal_ratios(arm)
    single, looped = rows[0][1], rows[1][1]
    lines = [f"### Timings, {arm.name} ({arm.dof} joints), µs per state", "",
             "| method | µs | / pin.rnea single | / pin.rnea per state (loop) |",
             "|---|---:|---:|---:|"]
    for label, us in rows:
        lines.append(f"| {label} | {us:.2f} | {us / single:.2f} | {us / looped:.2f} |")
    lines += ["", "Goals (paired, interleaved medians): compiled single ≤ 5x pin.rnea single: "
              f"{r_single:.2f}x ({'met' if r_single <= 5 else 'NOT met'}); compiled batched ≤ 2x "
              f"pin.rnea per state: {r_batch:.2f}x ({'met' if r_batch <= 2 else 'NOT met'})."]
    counts = opcount.counts(arm)
    rec, lag = counts["recurrence"], counts["lagrange"]
    t_ratio_single = rows[7][1] / rows[5][1]
    t_ratio_batch = rows[8][1] / rows[6][1]
    mult_ratio = lag["scalar_multiplications"] / rec["scalar_multiplications"]
    lines += ["", "Uicker/Kahn vs recurrence: time ratio (numpy) single "
              f"{t_ratio_single:.1f}x, batched {t_ratio_batch:.1f}x; op-count ratio: 4x4 "
              f"products {lag['matrix_products'] / rec['matrix_products']:.1f}x, scalar "
              f"multiplications {mult_ratio:.1f}x"
              " (numpy single-call time is dominated by per-call overhead, ~2 µs per array op)."]
    return "\n".join(lines)


def fixed_table(arm: Arm) -> str:
    lines = [f"### Fixed-point recurrence vs float64, {arm.name}, 2000 random states", "",
             "| fraction bits | max abs error (N·m) | rms (N·m) | max / effort limit |",
             "|---:|---:|---:|---:|"]
    for bits in (12, 16, 20, 24):
        s = fixed.error_stats(arm, bits, count=2000, seed=0)
        lines.append(f"| {bits} | {s['max_abs']:.3g} | {s['rms']:.3g} | "
                     f"{s['max_rel_effort']:.2g} |")
    return "\n".join(lines)


def payload_table(arm: Arm) -> str:
    true = payload.from_inertia(1.2, [0.01, -0.02, 0.08],
                                [[0.004, 0.0003, 0.0], [0.0003, 0.005, 0.0001],
                                 [0.0, 0.0001, 0.002]])
    sim = oracle.for_arm(arm.with_payload(true)).aba
    q0 = np.random.default_rng(1).uniform(-1.5, 1.5, (10, arm.dof))
    s = payload.excitation(arm, q0, sim)
    lines = [f"### Payload identification, {arm.name}: true payload 1.2 kg, com "
             f"{true.com.tolist()} m; 10 poses x 7 wrist excitations (±5 % effort on joints "
             "4-6 plus holding force), accelerations from pin.aba of the loaded arm, "
             "Gaussian noise on the applied forces", "",
             "| noise σ (N·m) | mass error (kg) | com error (m) | inertia error (kg·m²) |",
             "|---:|---:|---:|---:|"]
    for sigma in (0.0, 1e-4, 1e-3, 1e-2, 1e-1):
        tau = s.tau + np.random.default_rng(2).normal(0.0, sigma, s.tau.shape)
        body = payload.identify(arm, s.q, s.qd, s.qdd, tau)
        lines.append(f"| {sigma:g} | {abs(body.mass - true.mass):.2g} | "
                     f"{np.max(np.abs(body.com - true.com)):.2g} | "
                     f"{np.max(np.abs(body.inertia - true.inertia)):.2g} |")
    return "\n".join(lines)


def main() -> str:
    arm = robots.get("puma560")
    parts = ["## Dynamics (recurrence, Uicker/Kahn, compiled, fixed point, payload)", "",
             timing_table(arm), ""]
    if "ur5" in robots.names():
        parts += [timing_table(robots.get("ur5")), ""]
    parts += ["### Operation counts (run on the counting backend)", "",
              opcount.format_table(opcount.counts(arm)), "",
              opcount.format_table(opcount.counts(arm, locked=(3, 4, 5))), "",
              fixed_table(arm), "", payload_table(arm)]
    return "\n".join(parts)


if __name__ == "__main__":
    print(main())
