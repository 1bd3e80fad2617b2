"""Candidate states of the free-via search (compiled with numba).

Every via w gets, per joint j, up to m candidate states (X[w, :, j],
V[w, :, j]); ``count[w, j]`` says how many are used (1 at the start, the
goal and a via whose components are all given, 0 where both are free).
Candidate 0 is the current state, so the descent starts from a chain of the
grid (and ``freevia.descend`` keeps a level only if it is shorter).

- free velocity: the current one, rest, then an even grid over the part of
  the velocity window at that position (``problem.velocity_window``: within
  the bounds and brakable inside the position limits, widened where the
  waypoint before passes fast: :func:`reached`) that lies within +-width of
  the window around the current velocity;
- free position (velocity given): the current one, the neighbours'
  positions, then a grid over the position range (+-width around the
  current), each clipped to where the given velocity can still brake;
- both free: none (count 0): the joint ignores the via; its state there is
  the one its profile between its neighbouring waypoints passes at the
  via's time (:func:`passing`, :func:`states`).

Units: rad or m, rad/s or m/s, s. Arrays (W, m, n), W waypoints, n joints.
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit
from planners.switching.freevia.search import edge_acc, edge_duration
from planners.switching.profile import min_time_gap, profile

#: Acceleration scale of the profiles through ignored vias, where their duration allows.
SOFT = 1.0 - 1e-6


@njit
def window(x: float, lim: np.ndarray, acc: np.ndarray, w: int, j: int) -> tuple[float, float]:
    """(lo, hi) velocity allowed for joint j at position x at waypoint w:
    ``problem.velocity_window`` with the outgoing segment's accelerations for the
    forward braking and the incoming segment's for the backward one."""
    K = acc.shape[1]
    f, b = min(w, K - 1), max(w - 1, 0)
    up = max(lim[1, j] - x, 0.0)
    down = max(x - lim[0, j], 0.0)
    hi = min(min(lim[3, j], math.sqrt(-2.0 * acc[0, f, j] * up)),
             math.sqrt(2.0 * acc[1, b, j] * down))
    lo = max(max(lim[2, j], -math.sqrt(2.0 * acc[1, f, j] * down)),
             -math.sqrt(-2.0 * acc[0, b, j] * up))
    return lo, max(lo, hi)


@njit
def grid_value(i: int, count: int, center: float, lo: float, hi: float,
               width: float) -> float:
    """Point i of ``count`` evenly spaced over [lo, hi] narrowed to +-width*(hi - lo)
    around center (the centre itself when count == 1)."""
    half = width * (hi - lo)
    a = max(lo, center - half)
    b = min(hi, center + half)
    if count <= 1:
        return min(max(center, a), b)
    return a + (b - a) * (i / (count - 1))


@njit
def passing(x0: float, v0: float, x1: float, v1: float, t0: float, t1: float,
            vmin: float, vmax: float, amin: float, amax: float) -> tuple[float, float]:
    """The state (x, v) a joint passes at the fraction t0 / (t0 + t1) of its
    own profile from (x0, v0) to (x1, v1) of duration t0 + t1 (at least its
    minimum time, pushed past its gap). With accelerations SOFT times the
    limits when that duration allows: a piece of a full-acceleration ramp
    admits only its own duration (a gap right above it), so a via placed on
    one could not be met when another joint needs a hair longer."""
    span = t0 + t1
    for r in (SOFT, 1.0):
        t_min, lo, hi = min_time_gap(x0, v0, x1, v1, vmin, vmax, r * amin, r * amax)
        T = max(t_min, span)
        if lo < T < hi:
            T = hi
        if r == 1.0 or span >= T:
            break
    if not math.isfinite(T) or t0 <= 0.0:
        return x0, v0
    if t1 <= 0.0:  # exactly the end state (a via at the edge's end time)
        return x1, v1
    tau = T * (t0 / span) if span > 0 else 0.0
    a1, a3, vc, p1, p2, p3 = profile(T, x0, v0, x1, v1, vmin, vmax, r * amin, r * amax)
    s1 = min(tau, p1)
    s2 = min(max(tau - p1, 0.0), p2)
    s3 = min(max(tau - p1 - p2, 0.0), p3)
    x = x0 + v0 * s1 + 0.5 * a1 * s1 * s1 + vc * (s2 + s3) + 0.5 * a3 * s3 * s3
    v = v0 + a1 * s1 if tau <= p1 else vc + a3 * s3
    return x, v


@njit
def reached(q: np.ndarray, v: np.ndarray, free_q: np.ndarray, free_v: np.ndarray,
            lim: np.ndarray, acc: np.ndarray) -> np.ndarray:
    """(2, W, n): the velocity window (lo, hi) of every waypoint whose velocity
    alone is free, with its backward braking bound (``window``: the joint came
    from rest inside the limits) widened by forward propagation along the
    joint's waypoints: arriving at x_w in the direction of travel from x_{w-1}
    (d = x_w - x_{w-1}), a joint that passed x_{w-1} with speed s (either sign:
    against the travel it turns first, inside the limits by that waypoint's
    forward braking bound) reaches sqrt(s² + 2 a |d|), a the segment's
    acceleration that way (times SOFT: the full ramp itself admits one duration
    only, which rounding can miss); s ranges over the previous waypoint's window
    (its velocity where given; 0 where its position is free). The forward
    braking bound (stop before the limit ahead) stays. Other waypoints:
    ``window``."""
    W, n = q.shape
    K = acc.shape[1]
    out = np.empty((2, W, n))
    for j in range(n):
        s2 = 0.0  # the largest speed² at the previous waypoint
        for w in range(W):
            lo, hi = window(q[w, j], lim, acc, w, j)
            if 0 < w < W - 1 and free_v[w, j] and not free_q[w, j]:
                f, k, d = min(w, K - 1), w - 1, q[w, j] - q[w - 1, j]
                if d >= 0.0:  # up to the forward braking bound below pmax
                    top = min(lim[3, j], math.sqrt(-2.0 * acc[0, f, j] *
                                                   max(lim[1, j] - q[w, j], 0.0)))
                    hi = max(hi, min(math.sqrt(s2 + 2.0 * SOFT * acc[1, k, j] * d), top))
                if d <= 0.0:
                    bottom = max(lim[2, j], -math.sqrt(2.0 * acc[1, f, j] *
                                                       max(q[w, j] - lim[0, j], 0.0)))
                    lo = min(lo, max(-math.sqrt(s2 - 2.0 * SOFT * acc[0, k, j] * -d), bottom))
            out[0, w, j], out[1, w, j] = lo, max(lo, hi)
            if not free_v[w, j]:
                s2 = v[w, j] * v[w, j]
            elif free_q[w, j]:
                s2 = 0.0
            else:
                s2 = max(lo * lo, hi * hi)
    return out


@njit
def _velocity_only(X: np.ndarray, V: np.ndarray, w: int, j: int, m: int, width: float,
                   lo: float, hi: float) -> None:
    x = X[w, 0, j]
    vk = min(max(V[w, 0, j], lo), hi)
    V[w, 1, j] = min(max(0.0, lo), hi)
    for i in range(2, m):
        V[w, i, j] = grid_value(i - 2, m - 2, vk, lo, hi, width)
        X[w, i, j] = x
    X[w, 1, j] = x


@njit
def _position_only(q: np.ndarray, X: np.ndarray, V: np.ndarray, w: int, j: int, m: int,
                   width: float, lim: np.ndarray, acc: np.ndarray) -> None:
    vk = V[w, 0, j]
    # where velocity vk can brake inside the position limits (the outgoing segment's)
    lo = lim[0, j] + vk * vk / (2.0 * acc[1, w, j])
    hi = max(lo, lim[1, j] + vk * vk / (2.0 * acc[0, w, j]))
    xk = X[w, 0, j]
    X[w, 1, j] = min(max(q[w - 1, j], lo), hi)
    X[w, 2, j] = min(max(q[w + 1, j], lo), hi)
    for i in range(3, m):
        X[w, i, j] = grid_value(i - 3, m - 3, xk, lo, hi, width)
    for i in range(1, m):
        V[w, i, j] = vk


@njit
def candidates(q: np.ndarray, v: np.ndarray, free_q: np.ndarray, free_v: np.ndarray,
               lim: np.ndarray, acc: np.ndarray, width: float,
               m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(X, V, count): candidate positions and velocities (W, m, n) around the
    current waypoint states q, v (W, n); lim (4, n) = position and velocity
    bounds (min, max), acc (2, K, n) the acceleration bounds of every segment."""
    W, n = q.shape
    X = np.empty((W, m, n))
    V = np.empty((W, m, n))
    count = np.ones((W, n), dtype=np.int64)
    for w in range(W):
        for j in range(n):
            X[w, :, j] = q[w, j]
            V[w, :, j] = v[w, j]
    win = reached(q, v, free_q, free_v, lim, acc)
    for w in range(1, W - 1):
        for j in range(n):
            if free_q[w, j] and free_v[w, j]:
                count[w, j] = 0  # the joint ignores the via
                continue
            if free_v[w, j]:
                _velocity_only(X, V, w, j, m, width, win[0, w, j], win[1, w, j])
            elif free_q[w, j]:
                _position_only(q, X, V, w, j, m, width, lim, acc)
            else:
                continue
            count[w, j] = m
    return X, V, count


@njit
def states(count: np.ndarray, span: np.ndarray, tau: np.ndarray, X: np.ndarray,
           V: np.ndarray, pick: np.ndarray, lim: np.ndarray,
           acc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Waypoint states (W, n) of the chain of candidates pick (W, n) with
    segment durations tau (K,); at a via a joint ignores (count 0, span as
    in ``freevia.search``), the state its edge's profile passes there
    (:func:`passing`)."""
    W, n = count.shape
    q, v = np.empty((W, n)), np.empty((W, n))
    for w in range(W):
        for j in range(n):
            q[w, j], v[w, j] = X[w, pick[w, j], j], V[w, pick[w, j], j]
    for w in range(1, W - 1):
        for j in range(n):
            if count[w, j] == 0:
                s, e = span[0, w, j], span[1, w, j]
                amin, amax = edge_acc(acc, s, e, j)
                x, vv = passing(q[s, j], v[s, j], q[e, j], v[e, j], edge_duration(tau, s, w),
                                edge_duration(tau, w, e), lim[2, j], lim[3, j], amin, amax)
                q[w, j] = min(max(x, lim[0, j]), lim[1, j])
                lo, hi = window(q[w, j], lim, acc, w, j)
                v[w, j] = min(max(vv, lo), hi)
    return q, v


@njit
def spans(count: np.ndarray) -> np.ndarray:
    """span (2, W, n): the last waypoint <= w and the first >= w with candidates."""
    W, n = count.shape
    span = np.empty((2, W, n), dtype=np.int64)
    for j in range(n):
        last = 0
        for w in range(W):
            last = w if count[w, j] > 0 else last
            span[0, w, j] = last
        first = W - 1
        for w in range(W - 1, -1, -1):
            first = w if count[w, j] > 0 else first
            span[1, w, j] = first
    return span
