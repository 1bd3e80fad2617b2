"""The exported servo kernel (``dynamics.kernel``): ns per call of each format
against Pinocchio's rnea, and its error against rnea.

Per format (float64, float32, fixed; Puma 560 and Panda): the kernel compiled
by the system C compiler (-O2) with a small C loop that calls it on 1000
states, repeatedly (``C loop``: the pure cost of one call); the same through
ctypes from Python, one state per call; pin.rnea from Python, one state per
call (the anchor, same run); the casadi-generated recurrence of
``dynamics.fast`` looping in C over the same 1000 states. Each ratio is the
median over rounds that time the kernel and pin.rnea back to back. Times are
the thread's CPU time (CLOCK_THREAD_CPUTIME_ID, ``time.thread_time_ns``), not
wall time: on the shared 2-core machine a 30 ms loop is often descheduled,
which made wall-clock C loops read slower than single calls. Errors:
relative max_i |Δτ_i| / max_i |τ_i| over the states (within the arm's
limits). Medians.

Run: ``.venv/bin/python -m benchmarks.run kernel``.
"""

from __future__ import annotations

import ctypes
import statistics
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from benchmarks import ruckig_anchor
from dynamics import fast, kernel, oracle, robots
from dynamics.model import Arm

STATES = 1000
REPS = 200
_LOOP = """
#define _POSIX_C_SOURCE 199309L
#include <time.h>
int phaseplan_torques(const double *q, const double *qd, const double *qdd, double *tau);
double pp_loop_ns(long reps, long count, long n, const double *q, const double *qd,
                  const double *qdd, double *tau) {
  struct timespec a, b;
  int rc = 0;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
  for (long r = 0; r < reps; ++r)
    for (long k = 0; k < count; ++k)
      rc |= phaseplan_torques(q + k * n, qd + k * n, qdd + k * n, tau + k * n);
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
  if (rc) return -1.0;
  return ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / ((double)reps * count);
}
"""
P = ctypes.POINTER(ctypes.c_double)


def _states(arm: Arm) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(5)
    q = rng.uniform(arm.min_position, arm.max_position, (STATES, arm.dof))
    qd = rng.uniform(-1, 1, (STATES, arm.dof)) * arm.max_velocity
    qdd = rng.uniform(-1, 1, (STATES, arm.dof)) * arm.max_acceleration
    return q, qd, qdd


def _build(arm: Arm, fmt: str, directory: Path) -> ctypes.CDLL:
    directory.mkdir(parents=True, exist_ok=True)
    src = directory / f"k_{fmt}.c"
    src.write_text(kernel.source(arm, fmt))
    loop = directory / "loop.c"
    loop.write_text(_LOOP)
    lib = directory / f"k_{fmt}.so"
    cc = fast.compiler() or "cc"
    subprocess.run([cc, "-O2", "-std=c99", "-shared", "-fPIC", "-o", str(lib), str(src),
                    str(loop), "-lm"], check=True, capture_output=True, timeout=600)
    return ctypes.CDLL(str(lib))


ROUNDS = 9


def _per_call_ns(fn: Callable[[], object], number: int = 500) -> float:
    t0 = time.thread_time_ns()
    for _ in range(number):
        fn()
    return (time.thread_time_ns() - t0) / number


def _row(arm: Arm, fmt: str, lib: ctypes.CDLL, states: tuple[np.ndarray, ...]
         ) -> dict[str, float]:
    """ns per call (C loop, ctypes) and the ratios to pin.rnea, each ratio the
    median over ROUNDS rounds that time the kernel and pin.rnea back to back (the
    machine is shared: pairing cancels most of the load drift)."""
    q, qd, qdd = (np.ascontiguousarray(x) for x in states)
    tau = np.zeros_like(q)
    loop = lib.pp_loop_ns
    loop.restype = ctypes.c_double
    loop.argtypes = [ctypes.c_long] * 3 + [P] * 4
    ptrs = [x.ctypes.data_as(P) for x in (q, qd, qdd, tau)]
    fn = lib.phaseplan_torques
    fn.argtypes = [P] * 4
    one = [np.ascontiguousarray(x[0]) for x in (q, qd, qdd, tau)]
    args = [x.ctypes.data_as(P) for x in one]
    orc = oracle.for_arm(arm)
    a, b, c = q[0], qd[0], qdd[0]
    runs: dict[str, list[float]] = {"c": [], "py": [], "pin": [], "c/pin": [], "py/pin": []}
    loop(REPS // 10, STATES, arm.dof, *ptrs)  # warm up
    for _ in range(ROUNDS):
        runs["c"].append(loop(REPS // 10, STATES, arm.dof, *ptrs))
        runs["py"].append(_per_call_ns(lambda: fn(*args)))
        runs["pin"].append(_per_call_ns(lambda: orc.rnea(a, b, c)))
        runs["c/pin"].append(runs["c"][-1] / runs["pin"][-1])
        runs["py/pin"].append(runs["py"][-1] / runs["pin"][-1])
    loop(1, STATES, arm.dof, *ptrs)
    ref = np.array([orc.rnea(q[k], qd[k], qdd[k]) for k in range(STATES)])
    rel = np.abs(tau - ref).max(axis=1) / np.abs(ref).max(axis=1)
    out = {k: statistics.median(v) for k, v in runs.items()}
    return {**out, "max_rel": float(rel.max()), "median_rel": float(np.median(rel))}


def arm_rows(arm: Arm, directory: Path, scale: float) -> tuple[list[str], float]:
    states = _states(arm)
    comp = fast.compiled(arm)
    orc = oracle.for_arm(arm)
    a, b, c = (x[0] for x in states)
    batch, pins = [], []
    for _ in range(ROUNDS):  # the casadi C batch, paired with pin.rnea too
        batch.append(_per_call_ns(lambda: comp.torques(*states), number=3) / STATES)
        pins.append(_per_call_ns(lambda: orc.rnea(a, b, c)))
    lines = []
    for fmt in kernel.FORMATS:
        r = _row(arm, fmt, _build(arm, fmt, directory), states)
        pins.append(r["pin"])
        lines.append(f"| {arm.name} | {fmt} | {r['c']:.0f} ({r['c'] * scale:.0f}) "
                     f"| {r['c/pin']:.3f} | {r['py']:.0f} ({r['py'] * scale:.0f}) "
                     f"| {r['py/pin']:.2f} | {r['max_rel']:.2g} | {r['median_rel']:.2g} |")
    ratio = statistics.median(x / y for x, y in zip(batch, pins, strict=False))
    pin_ns = statistics.median(pins)
    lines.append(f"| {arm.name} | casadi C (dynamics.fast), batch of {STATES} "
                 f"| {statistics.median(batch):.0f} ({statistics.median(batch) * scale:.0f}) "
                 f"| {ratio:.3f} | - | - | - | - |")
    lines.append(f"| {arm.name} | **pin.rnea** from Python (anchor) | - | - "
                 f"| {pin_ns:.0f} ({pin_ns * scale:.0f}) | 1 | 0 | 0 |")
    return lines, pin_ns


def main() -> str:
    anchor = ruckig_anchor.calculate_us()
    scale = ruckig_anchor.scale(anchor)
    head = ["| arm | kernel | C loop ns/call (scaled) | ÷ pin.rnea | ctypes ns/call (scaled) "
            "| ÷ pin.rnea "
            "| max rel. error | median rel. error |", "|" + "---|" * 8]
    with tempfile.TemporaryDirectory() as tmp:
        for name in ("puma560", "panda"):
            lines, _ = arm_rows(robots.get(name), Path(tmp) / name, scale)  # a library per path
            head += lines
    return "\n".join(["## Exported servo kernel", "", __doc__ or "", ruckig_anchor.line(anchor),
                      "", *head, "", "Times in ns here (in brackets: scaled to the issue's "
                      "machine). Every ratio is against pin.rnea measured in the same run.", ""])


if __name__ == "__main__":
    print(main())
