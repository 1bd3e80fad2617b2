"""The verifier's compiled kernels (``planners.checks.verify``, ``checks.torque``).

The same formulas as the numpy statement in ``verify`` (and its frozen copy, the
test oracle ``tests/reference/verify.py``), evaluated element by element in the
same order (numba, no fastmath: the same IEEE results): the exact integration of
piecewise-constant-acceleration segments, the relative excess over the position
(segment ends and the interior turning point), velocity and acceleration limits,
the continuity between segments, the waypoints met, and for the torque check the
states at fractions of every segment and the peak |tau| with the h²/8 bound.

Like the numpy statement, these read only the plan's arrays and the problem's
limits and waypoints: no planner code. A kernel returns the three relative
errors; anything it cannot pass (a non-finite number, a negative duration,
waypoint times out of order) reads ``inf``, and ``verify`` then runs the numpy
statement for the report with its messages.

Shapes: S segments, n joints, W waypoints, F fractions per segment; SI units.
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit, njit_inline, on_warm_up


@njit_inline
def _excess(x: float, lo: float, hi: float, slo: float, shi: float) -> float:
    """Relative amount by which x leaves [lo, hi] (0 inside)."""
    return max(max(x - hi, 0.0) / shi, max(lo - x, 0.0) / slo)


@njit
def limit_excess(dur: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                 pmin: np.ndarray, pmax: np.ndarray, vmin: np.ndarray, vmax: np.ndarray,
                 amin: np.ndarray, amax: np.ndarray) -> float:
    """The worst relative excess (S segments, limits (n,)) of position at both ends
    and the interior turning point, velocity at both ends, acceleration; inf for a
    negative duration or a non-finite number."""
    S, n = q.shape
    worst = 0.0
    for k in range(S):
        h = dur[k]
        if not h >= 0.0 or not math.isfinite(h):
            worst = math.inf
        for j in range(n):
            ps = max(1.0, pmax[j] - pmin[j])
            x, v, a = q[k, j], qd[k, j], qdd[k, j]
            if not (math.isfinite(x) and math.isfinite(v) and math.isfinite(a)):
                worst = math.inf
            x1 = x + v * h + 0.5 * a * h * h
            v1 = v + a * h
            tau = -v / a if a != 0.0 else -1.0
            xt = x + v * tau + 0.5 * a * tau * tau if (tau > 0.0 and tau < h) else x
            e = max(_excess(x, pmin[j], pmax[j], ps, ps), _excess(x1, pmin[j], pmax[j], ps, ps),
                    _excess(xt, pmin[j], pmax[j], ps, ps),
                    _excess(v, vmin[j], vmax[j], -vmin[j], vmax[j]),
                    _excess(v1, vmin[j], vmax[j], -vmin[j], vmax[j]),
                    _excess(a, amin[j], amax[j], -amin[j], amax[j]))
            worst = max(worst, e)
    return worst


@njit
def continuity(t: np.ndarray, dur: np.ndarray, q: np.ndarray, qd: np.ndarray,
               qdd: np.ndarray, pos_scale: np.ndarray, vel_scale: np.ndarray) -> float:
    """The worst relative jump of time (by max(1, duration)), position and
    velocity (by their scales (n,)) between consecutive segments."""
    S, n = q.shape
    time_scale = max(1.0, t[S - 1] + dur[S - 1])
    worst = abs(t[0]) / time_scale
    for k in range(S):
        if not math.isfinite(t[k]):
            return math.inf
    gap, dq, dv = 0.0, 0.0, 0.0
    for k in range(S - 1):
        h = dur[k]
        gap = max(gap, abs(t[k + 1] - (t[k] + h)))
        for j in range(n):
            x1 = q[k, j] + qd[k, j] * h + 0.5 * qdd[k, j] * h * h
            v1 = qd[k, j] + qdd[k, j] * h
            dq = max(dq, abs(q[k + 1, j] - x1) / pos_scale[j])
            dv = max(dv, abs(qd[k + 1, j] - v1) / vel_scale[j])
    if S > 1:
        worst = max(worst, gap / time_scale, dq, dv)
    return worst


@njit_inline
def _segment_at(t: np.ndarray, when: float) -> int:
    """``searchsorted(t, when, side="right") - 1`` clipped to [0, S - 1]."""
    lo, hi = 0, t.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if t[mid] <= when:
            lo = mid + 1
        else:
            hi = mid
    return min(max(lo - 1, 0), t.shape[0] - 1)


@njit
def waypoint_error(t: np.ndarray, dur: np.ndarray, q: np.ndarray, qd: np.ndarray,
                   qdd: np.ndarray, times: np.ndarray, want_q: np.ndarray,
                   want_qd: np.ndarray, pos_scale: np.ndarray, vel_scale: np.ndarray,
                   tol: float) -> float:
    """The worst relative miss of a given waypoint component (want_q, want_qd (W, n),
    NaN = free) at the waypoint times (W,); inf when the times do not run from 0
    to the plan's end in order."""
    S, n = q.shape
    W = times.shape[0]
    end = t[S - 1] + dur[S - 1]
    for i in range(W):
        if not math.isfinite(times[i]):
            return math.inf
    if abs(times[0]) > tol or abs(times[W - 1] - end) > tol * max(1.0, end):
        return math.inf
    for i in range(W - 1):
        if times[i + 1] - times[i] < 0.0:
            return math.inf
    worst = 0.0
    for i in range(W):
        k = _segment_at(t, times[i])
        tau = min(max(times[i] - t[k], 0.0), dur[k])
        for j in range(n):
            x = q[k, j] + qd[k, j] * tau + 0.5 * qdd[k, j] * tau * tau
            v = qd[k, j] + qdd[k, j] * tau
            if want_q[i, j] == want_q[i, j]:
                worst = max(worst, abs(x - want_q[i, j]) / pos_scale[j])
            if want_qd[i, j] == want_qd[i, j]:
                worst = max(worst, abs(v - want_qd[i, j]) / vel_scale[j])
    return worst


@njit
def errors(t: np.ndarray, dur: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
           times: np.ndarray, want_q: np.ndarray, want_qd: np.ndarray, pmin: np.ndarray,
           pmax: np.ndarray, vmin: np.ndarray, vmax: np.ndarray, amin: np.ndarray,
           amax: np.ndarray, tol: float) -> tuple[float, float, float]:
    """(limit_excess, continuity, waypoint_error) in one call, with the position
    scale max(1, range) and the velocity scale max(|vmin|, vmax) (n,)."""
    pos_scale = np.maximum(1.0, pmax - pmin)
    vel_scale = np.maximum(-vmin, vmax)
    return (limit_excess(dur, q, qd, qdd, pmin, pmax, vmin, vmax, amin, amax),
            continuity(t, dur, q, qd, qdd, pos_scale, vel_scale),
            waypoint_error(t, dur, q, qd, qdd, times, want_q, want_qd, pos_scale, vel_scale,
                           tol))


@njit
def sample_states(dur: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                  fractions: np.ndarray) -> tuple[np.ndarray, int]:
    """A block (4, S * F, n) of q, qd, qdd (segment-major) at ``fractions`` (F,) of
    every segment's duration, each with that segment's q̈ (``torque.states_at``),
    and room for tau in [3]; with the block's address (for one C call)."""
    S, n = q.shape
    F = fractions.shape[0]
    out = np.empty((4, S * F, n))
    for k in range(S):
        for f in range(F):
            tau = dur[k] * fractions[f]
            r = k * F + f
            for j in range(n):
                out[0, r, j] = q[k, j] + qd[k, j] * tau + 0.5 * qdd[k, j] * tau * tau
                out[1, r, j] = qd[k, j] + qdd[k, j] * tau
                out[2, r, j] = qdd[k, j]
    return out, out.ctypes.data


@njit
def peak_ratio(tau: np.ndarray, samples: int, effort: np.ndarray) -> np.ndarray:
    """Per joint (n,): max over segments of (max |tau| over its ``samples`` rows
    + max |second difference| / 8) / effort; tau (S * samples, n)."""
    n = tau.shape[1]
    S = tau.shape[0] // samples
    out = np.zeros(n)
    for j in range(n):
        best = -math.inf
        for k in range(S):
            r = k * samples
            top, bend = 0.0, 0.0
            for f in range(samples):
                top = max(top, abs(tau[r + f, j]))
            for f in range(samples - 2):
                bend = max(bend, abs(tau[r + f + 2, j] - 2.0 * tau[r + f + 1, j] + tau[r + f, j]))
            best = max(best, top + (bend / 8.0 if samples >= 3 else 0.0))
        out[j] = best / effort[j]
    return out


@on_warm_up
def _warm() -> None:
    one, row = np.ones(1), np.zeros((1, 1))
    limit_excess(one, row, row, row, -one, one, -one, one, -one, one)
    continuity(one * 0.0, one, row, row, row, one, one)
    waypoint_error(one * 0.0, one, row, row, row, np.array([0.0, 1.0]), np.zeros((2, 1)),
                   np.zeros((2, 1)), one, one, 1e-9)
    errors(one * 0.0, one, row, row, row, np.array([0.0, 1.0]), np.zeros((2, 1)),
           np.zeros((2, 1)), -one, one, -one, one, -one, one, 1e-9)
    block, _ = sample_states(one, row, row, row, np.linspace(0.0, 1.0, 5))
    peak_ratio(block[0], 5, one)
