"""The plant's classical RK4 step, its vector arithmetic compiled.

One step of ``h`` s for q̈ = accel(q, q̇) (n,) arrays: the textbook stages

    k1 = f(q, q̇), k2 = f(q + h/2 q̇, q̇ + h/2 a1), k3 = ..., k4 = ...
    q ← q + h/6 (q̇ + 2 v2 + 2 v3 + v4),  q̇ ← q̇ + h/6 (a1 + 2 a2 + 2 a3 + a4)

The stage sums are elementwise loops compiled with numba (~0.5 µs a call
against ~20 µs for the same dozen numpy operations on 6-vectors, which made
the arithmetic as costly as Pinocchio's ABA itself); each element is computed
with the same IEEE operations in the same order as the numpy expressions of
:func:`step_numpy`, the reference (a test compares the two bit for bit).
Compiled in memory on first use (:mod:`servo.jit`, ~1 s per process).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from servo import jit

Accel = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _stage_py(q: np.ndarray, qd: np.ndarray, v: np.ndarray, a: np.ndarray, c: float,
              out_q: np.ndarray, out_v: np.ndarray) -> None:
    """out_q = q + c·v, out_v = q̇ + c·a (elementwise)."""
    for i in range(q.shape[0]):
        out_q[i] = q[i] + c * v[i]
        out_v[i] = qd[i] + c * a[i]


def _finish_py(q: np.ndarray, qd: np.ndarray, v2: np.ndarray, v3: np.ndarray,
               v4: np.ndarray, a1: np.ndarray, a2: np.ndarray, a3: np.ndarray,
               a4: np.ndarray, c: float, out_q: np.ndarray, out_v: np.ndarray) -> None:
    for i in range(q.shape[0]):
        out_q[i] = q[i] + c * (qd[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i])
        out_v[i] = qd[i] + c * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])


def step(accel: Accel, q: np.ndarray, qd: np.ndarray, h: float
         ) -> tuple[np.ndarray, np.ndarray]:
    """One RK4 step of ``h`` s from (q, q̇) (n,) float64 arrays: the new (q, q̇)."""
    stage, finish = jit.compiled(_stage_py), jit.compiled(_finish_py)
    n = q.shape[0]
    buf = np.empty((8, n))
    q2, v2, q3, v3, q4, v4, q_out, v_out = buf
    a1 = accel(q, qd)
    stage(q, qd, qd, a1, 0.5 * h, q2, v2)
    a2 = accel(q2, v2)
    stage(q, qd, v2, a2, 0.5 * h, q3, v3)
    a3 = accel(q3, v3)
    stage(q, qd, v3, a3, h, q4, v4)
    a4 = accel(q4, v4)
    finish(q, qd, v2, v3, v4, a1, a2, a3, a4, h / 6.0, q_out, v_out)
    return q_out, v_out


def step_numpy(accel: Accel, q: np.ndarray, qd: np.ndarray, h: float
               ) -> tuple[np.ndarray, np.ndarray]:
    """The same step in numpy expressions (the reference)."""
    a1 = accel(q, qd)
    q2, v2 = q + 0.5 * h * qd, qd + 0.5 * h * a1
    a2 = accel(q2, v2)
    q3, v3 = q + 0.5 * h * v2, qd + 0.5 * h * a2
    a3 = accel(q3, v3)
    q4, v4 = q + h * v3, qd + h * a3
    a4 = accel(q4, v4)
    c = h / 6.0
    return (q + c * (qd + 2.0 * v2 + 2.0 * v3 + v4), qd + c * (a1 + 2.0 * a2 + 2.0 * a3 + a4))
