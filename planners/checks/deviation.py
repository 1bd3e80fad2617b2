"""Compiled kernels of the comparison (``planners.checks.compare``): hand points and the
largest distance of a point set from a polyline.

Both are exact re-statements of the numpy reference in ``compare`` (the same
formulas, evaluated point by point), compiled with ``planners.jit.njit``;
``compare`` uses them when numba is enabled (``jit.ENABLED``) and the numpy
path otherwise. tests/test_compare.py checks them against that path, against
an all-segments reference and against Pinocchio's hand positions.

- :func:`hand_points`: the hand point ``W_n · tool · (0, 0, 0, 1)`` for many
  configurations, as matrix-vector products from the tool inwards
  (``base · A_1(q_1) · … · A_n(q_n) · tool[:, 3]``; A_i = C0 + sin q Cs + cos q Cc
  for a revolute joint, C0 + q Cs for a prismatic one: ``dynamics.model.Joint``).
- :func:`max_polyline_distance`: ``max_p min_m dist(p, segment m)``, exact
  (``planners.checks.polyline``: early breaks and best-first scans over boxes).
"""

from __future__ import annotations

import math

import numpy as np

from dynamics.cache import arm_cache
from dynamics.model import Arm
from planners.checks.polyline import max_polyline_distance
from planners.jit import njit, on_warm_up
from planners.motion import Plan

__all__ = ["hand_points", "max_polyline_distance", "positions"]


@njit
def _hand_points(q: np.ndarray, c0: np.ndarray, cs: np.ndarray, cc: np.ndarray,
                 revolute: np.ndarray, base: np.ndarray, tip: np.ndarray) -> np.ndarray:
    """Hand points (P, 3) for configurations q (P, n); c0/cs/cc (n, 4, 4)."""
    n_pts, n = q.shape
    out = np.empty((n_pts, 3))
    v = np.empty(3)
    w = np.empty(3)
    for p in range(n_pts):
        v[0], v[1], v[2] = tip[0], tip[1], tip[2]
        for i in range(n - 1, -1, -1):
            x = q[p, i]
            if revolute[i]:
                s, c = math.sin(x), math.cos(x)
                for r in range(3):
                    acc = c0[i, r, 3] + s * cs[i, r, 3] + c * cc[i, r, 3]
                    for k in range(3):
                        acc += (c0[i, r, k] + s * cs[i, r, k] + c * cc[i, r, k]) * v[k]
                    w[r] = acc
            else:
                for r in range(3):
                    acc = c0[i, r, 3] + x * cs[i, r, 3]
                    for k in range(3):
                        acc += (c0[i, r, k] + x * cs[i, r, k]) * v[k]
                    w[r] = acc
            v[0], v[1], v[2] = w[0], w[1], w[2]
        for r in range(3):
            out[p, r] = base[r, 3] + base[r, 0] * v[0] + base[r, 1] * v[1] + base[r, 2] * v[2]
    return out


@njit
def _positions(t0: np.ndarray, dur: np.ndarray, q: np.ndarray, qd: np.ndarray,
               qdd: np.ndarray, times: np.ndarray) -> np.ndarray:
    """q (T, n) at times (T,) s of the segments starting at t0 (S,), lasting
    dur (S,), with states q, qd (S, n) and accelerations qdd (S, n):
    ``Trajectory.at_time``'s positions (the end state from the end on)."""
    n_seg, n = q.shape
    last = n_seg - 1
    end = t0[last] + dur[last]
    out = np.empty((times.shape[0], n))
    for i in range(times.shape[0]):
        t = times[i]
        lo, hi = 0, last  # the last k with t0[k] <= t (0 if none): searchsorted - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if t0[mid] <= t:
                lo = mid
            else:
                hi = mid - 1
        k = last if t >= end else lo
        tau = dur[last] if t >= end else max(t - t0[k], 0.0)
        for j in range(n):
            out[i, j] = q[k, j] + qd[k, j] * tau + 0.5 * qdd[k, j] * tau * tau
    return out


def positions(plan: Plan, times: np.ndarray) -> np.ndarray:
    """Positions (T, n) of an ok ``plan`` at ``times`` (T,) s >= 0:
    ``plan.trajectory().at_time(times)[0]``."""
    c = np.ascontiguousarray
    return _positions(c(plan.starts, dtype=float), c(plan.durations, dtype=float),
                      c(plan.q, dtype=float), c(plan.qd, dtype=float), c(plan.qdd, dtype=float),
                      c(times, dtype=float))


@arm_cache(64)
def _constants(arm: Arm) -> tuple[np.ndarray, ...]:
    """The joints' C0, Cs, Cc (n, 4, 4), revolute flags (n,), base (4, 4), hand point (4,)."""
    return (np.stack([j.C0 for j in arm.joints]), np.stack([j.Cs for j in arm.joints]),
            np.stack([j.Cc for j in arm.joints]), np.array([j.revolute for j in arm.joints]),
            np.ascontiguousarray(arm.base, dtype=float),
            np.ascontiguousarray(arm.tool[:, 3], dtype=float))


def hand_points(arm: Arm, q: np.ndarray) -> np.ndarray:
    """Hand points (P, 3) m of ``arm`` at configurations ``q`` (P, n): the
    translation of ``dynamics.kinematics.hand_frame(arm, q)``."""
    return _hand_points(np.ascontiguousarray(q, dtype=float), *_constants(arm))


@on_warm_up
def _warm() -> None:
    one = np.ones(1)
    _positions(one * 0.0, one, np.zeros((1, 1)), np.zeros((1, 1)), np.ones((1, 1)),
               np.array([0.0, 0.5, 1.0]))
    eye = np.eye(4)[None]
    _hand_points(np.zeros((2, 1)), eye, eye * 0.0, eye * 0.0, np.array([True]), np.eye(4),
                 np.array([0.0, 0.0, 0.0, 1.0]))
