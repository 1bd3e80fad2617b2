"""Joint rates from hand rates: the paper's finite difference against Whitney.

For seeded random states (q well inside the limits, hand velocity and angle
rates of 0.1 m/s and 0.1 rad/s per component, normal), the finite-difference
rate Q̇ ≈ (IK(S + Ṡ dt) − Q)/dt is compared with Whitney's resolved rate
J⁻¹ Ṡ for dt = 1e-1 .. 1e-6 s: median and maximum of the relative error
|Q̇_fd − Q̇_w|∞ / |Q̇_w|∞. Times are medians per call (µs); the ratio is
against Whitney's time measured in the same run. Closed-form IK for the Puma
560 and Stanford arm, numeric (damped least squares, near Q) for the UR5.

Run: ``.venv/bin/python -m benchmarks.run rates`` (or ``make bench``).
"""

from __future__ import annotations

import statistics
from functools import partial

import numpy as np

from benchmarks.timing import median_us
from dynamics import ik, robots
from dynamics.errors import SingularConfiguration, UnreachablePose
from dynamics.model import Arm

DTS = (1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6)
STATES = {"puma560": 40, "stanford": 40, "ur5": 15}




def _states(arm: Arm, count: int, seed: int = 1973
            ) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """(q, hand velocity, angle rates, Whitney's q̇) for non-singular states."""
    rng = np.random.default_rng(seed)
    lo, hi = arm.min_position, arm.max_position
    out: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
    while len(out) < count:
        q = lo + (hi - lo) * rng.uniform(0.2, 0.8, arm.dof)
        v, rates = rng.normal(0, 0.1, 3), rng.normal(0, 0.1, 3)
        try:
            out.append((q, v, rates, ik.resolved_rate(arm, q, v, rates)))
        except SingularConfiguration:
            continue
    return out


def _rows(name: str) -> list[str]:
    arm = robots.get(name)
    states = _states(arm, STATES[name])
    q, v, r, _ = states[0]
    t_whitney = median_us(partial(ik.resolved_rate, arm, q, v, r), repeat=5)
    rows = []
    for dt in DTS:
        errs, ok = [], []
        for state in states:
            q, v, r, qd = state
            try:
                fd = ik.finite_difference_rate(arm, q, v, r, dt)
            except UnreachablePose:  # S + Ṡ dt left the workspace or the limits
                continue
            errs.append(float(np.abs(fd - qd).max() / np.abs(qd).max()))
            ok.append(state)
        q, v, r, _ = ok[0]
        t_fd = median_us(partial(ik.finite_difference_rate, arm, q, v, r, dt), repeat=5)
        rows.append(f"| {name} | {dt:.0e} | {statistics.median(errs):.2e} | {max(errs):.2e} | "
                    f"{len(errs)}/{len(states)} | {t_fd:.0f} | {t_whitney:.0f} | "
                    f"{t_fd / t_whitney:.1f} |")
    return rows


def main() -> str:
    head = ["## Joint rates: finite difference (paper) vs Whitney's resolved rate", "",
            "Relative error |q̇_fd − q̇_w|∞ / |q̇_w|∞ over seeded states; times are medians "
            "per call, ratio = FD time / Whitney time (same run).", "",
            "| arm | dt (s) | median rel. error | max rel. error | states | FD µs | "
            "Whitney µs | FD / Whitney |", "|---|---|---|---|---|---|---|---|"]
    rows = [row for name in STATES for row in _rows(name)]
    return "\n".join(head + rows)


if __name__ == "__main__":
    print(main())
