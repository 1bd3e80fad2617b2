"""A synchronised plan's constant-acceleration segments and its distance from
the polyline, compiled (numba).

Input: waypoint states q, v (W, n), segment durations T (K,) = (W-1,) s and
profiles (6, K, n) as ``synchronize.synchronize_arrays`` returns them. Within
waypoint segment k every joint switches at t1 and t1 + t2; the plan's
segments start at the union of these switching times (ties and slivers
shorter than ``MERGE_TOL`` x T merged into the segment before; a first one
into the segment after, so each waypoint segment starts at its own time), each with
the exact state of the profile at its start (the waypoint's own state at
k's start) and the acceleration in force at its middle.

Arrays out: segment starts and durations (2, S) s, positions, velocities,
accelerations (3, S, n), waypoint times (W,) s.
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit
from planners.switching.synchronize import A1, A3, T1, T2, VC, synchronize_box

#: Switching times closer than this (relative to the segment duration) merge.
MERGE_TOL = 1e-15


@njit
def joint_state(prof: np.ndarray, k: int, j: int, x0: float, v0: float,
           tau: float) -> tuple[float, float]:
    """(x, v) of joint j's profile on waypoint segment k at local time tau s,
    by exact integration of its three constant-acceleration phases."""
    t1, t2 = prof[T1, k, j], prof[T2, k, j]
    a1, a3, vc = prof[A1, k, j], prof[A3, k, j], prof[VC, k, j]
    s1 = min(tau, t1)
    s3 = max(tau - t1 - t2, 0.0)
    x = (x0 + v0 * s1 + 0.5 * a1 * s1 * s1 + vc * min(max(tau - t1, 0.0), t2)
         + vc * s3 + 0.5 * a3 * s3 * s3)
    v = v0 + a1 * s1 if tau <= t1 else vc + a3 * s3
    return x, v


@njit
def _switches(prof: np.ndarray, k: int, T: float) -> np.ndarray:
    """Sorted distinct switching times of segment k in [0, T] (np.unique of
    0, t1, t1 + t2, T clipped)."""
    n = prof.shape[2]
    s = np.empty(2 * n + 2)
    s[0], s[-1] = 0.0, T
    for j in range(n):
        s[1 + j] = prof[T1, k, j]
        s[1 + n + j] = prof[T1, k, j] + prof[T2, k, j]
    for i in range(s.shape[0]):
        s[i] = min(max(s[i], 0.0), T)
    s = np.sort(s)
    m = 1
    for i in range(1, s.shape[0]):
        if s[i] != s[m - 1]:
            s[m] = s[i]
            m += 1
    return s[:m]


@njit
def segment_arrays(q: np.ndarray, v: np.ndarray, T: np.ndarray, prof: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(starts and durations (2, S) s, q, qd, qdd (3, S, n), waypoint times
    (W,) s) of the plan's constant-acceleration segments."""
    K, n = T.shape[0], q.shape[1]
    cap = K * (2 * n + 1)
    td = np.empty((2, cap))
    states = np.empty((3, cap, n))
    t_out, d_out = td[0], td[1]
    x_out, v_out, a_out = states[0], states[1], states[2]
    times = np.empty(K + 1)
    times[0] = 0.0
    t, S = 0.0, 0
    for k in range(K):
        Tk = T[k]
        sw = _switches(prof, k, Tk)
        tol = MERGE_TOL * max(Tk, 1e-300)
        starts = np.empty(sw.shape[0])
        m = 0
        for i in range(sw.shape[0] - 1):
            # rounding-level slivers merge into the segment before, except at the
            # start, which stays at 0 with the waypoint's state (the sliver joins the
            # segment after)
            if i == 0:
                keep = sw[-1] - sw[0] > tol
            else:
                keep = sw[i + 1] - sw[i] > tol and (m == 0 or sw[i] - starts[m - 1] > tol)
            if keep:
                starts[m] = sw[i]
                m += 1
        for i in range(m):
            a = starts[i]
            b = starts[i + 1] if i + 1 < m else Tk
            mid = 0.5 * (a + b)
            t_out[S], d_out[S] = t + a, b - a
            for j in range(n):
                if i == 0:
                    x_out[S, j], v_out[S, j] = q[k, j], v[k, j]
                else:
                    x_out[S, j], v_out[S, j] = joint_state(prof, k, j, q[k, j], v[k, j], a)
                t1, t2 = prof[T1, k, j], prof[T2, k, j]
                a_out[S, j] = (prof[A1, k, j] if mid < t1 else
                               (0.0 if mid < t1 + t2 else prof[A3, k, j]))
            S += 1
        t += Tk
        times[k + 1] = t
    return td[:, :S], states[:, :S], times


@njit
def path_deviation_arrays(q: np.ndarray, v: np.ndarray, T: np.ndarray, prof: np.ndarray,
                          samples: int) -> tuple[float, float]:
    """(max, relative): the largest joint-space distance (rad or m) of the
    motion from the polyline through q (W, n), sampled ``samples`` times per
    waypoint segment (ends included), and that distance over the length of
    the waypoint segment where it occurs (0 for a zero-length segment)."""
    n = q.shape[1]
    worst, rel = 0.0, 0.0
    pt = np.empty(n)
    for k in range(T.shape[0]):
        length2 = 0.0
        for j in range(n):
            length2 += (q[k + 1, j] - q[k, j]) ** 2
        step = T[k] / (samples - 1) if samples > 1 else 0.0
        dist2 = 0.0
        for i in range(samples):
            tau = T[k] if i == samples - 1 else i * step
            proj = 0.0
            for j in range(n):
                pt[j] = joint_state(prof, k, j, q[k, j], v[k, j], tau)[0] - q[k, j]
                proj += pt[j] * (q[k + 1, j] - q[k, j])
            s = min(max(proj / length2, 0.0), 1.0) if length2 > 0 else 0.0
            e2 = 0.0
            for j in range(n):
                e2 += (pt[j] - s * (q[k + 1, j] - q[k, j])) ** 2
            dist2 = max(dist2, e2)
        dist = math.sqrt(dist2)
        if dist > worst:
            worst, rel = dist, dist / math.sqrt(length2) if length2 > 0 else 0.0
    return worst, rel


@njit
def plan_arrays(q: np.ndarray, v: np.ndarray, pmin: np.ndarray, pmax: np.ndarray,
                vmin: np.ndarray, vmax: np.ndarray, amin: np.ndarray, amax: np.ndarray,
                samples: int
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, float]:
    """Everything of ``switching.plan`` after the via choice in one call, through
    waypoint states q, v (W, n) with position and velocity limits (n,) and acceleration limits
    per waypoint segment (K, n): (durations (K,), segment starts and
    durations (2, S), segment q, qd, qdd (3, S, n), waypoint times (W,), path
    deviation max and relative). Few arrays: each one returned costs a box."""
    T, prof = synchronize_box(q[:-1], v[:-1], q[1:], v[1:], pmin, pmax, vmin, vmax, amin,
                              amax)
    td, states, times = segment_arrays(q, v, T, prof)
    worst, rel = path_deviation_arrays(q, v, T, prof, samples)
    return T, td, states, times, worst, rel
