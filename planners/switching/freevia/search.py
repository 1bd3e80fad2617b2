"""The free-via search on candidate tables (compiled with numba).

For candidate states X, V (W, m, n) (``freevia.grid``; ``count[w, j]``
of them, 0 where joint j ignores via w because both its components are
free) joint j's edges run from each waypoint s it does not ignore to the
next one e = span[1, s + 1, j]; the tables M[:, s, j, a, b] (3, K, n, m, m)
hold the edge's minimum time and infeasible gap (t_min, gap_lo, gap_hi)
from candidate a of s to candidate b of e (``box.time_gap``: inside the
position limits).
The edge's duration is tau_s + ... + tau_{e-1}, feasible iff t_min <= it
and not gap_lo < it < gap_hi (with a 1e-14 relative slack: the durations
are sums). An ignored via costs nothing: any trajectory of that duration
passes some state there, and every feasible duration has a profile.

For fixed segment durations tau (K,) the joints decouple: R[w, j, a] says
whether candidate a of waypoint w is reachable from the start (forward) or
reaches the goal (backward) through feasible edges (at an ignored via: the
value at the waypoint before (forward) or after (backward)), and the least
tau_k with every other tau fixed is exact (:func:`least`).
``span[0, w, j]`` is the last waypoint <= w that joint j does not ignore,
``span[1, w, j]`` the first one >= w. ``freevia.descend`` runs Gauss–Seidel
sweeps over the tau_k and pair exchanges (raise one tau by a factor,
re-minimise its neighbour) on these, and reads one chain per joint back.

Units: s for durations; arrays as above, K = W - 1 segments.
"""

from __future__ import annotations

import numpy as np

from planners.jit import njit
from planners.switching.box import time_gap
from planners.switching.freevia.clock import now
from planners.switching.synchronize import common_duration


@njit
def edge_acc(acc: np.ndarray, s: int, e: int, j: int) -> tuple[float, float]:
    """(amin, amax) of joint j on an edge over the segments s..e-1: the tightest
    (acc (2, K, n): per-segment acceleration bounds)."""
    lo, hi = acc[0, s, j], acc[1, s, j]
    for k in range(s + 1, e):
        lo = max(lo, acc[0, k, j])
        hi = min(hi, acc[1, k, j])
    return lo, hi


@njit
def segment_times(q: np.ndarray, v: np.ndarray, lim: np.ndarray, acc: np.ndarray) -> np.ndarray:
    """Exact synchronized duration (K,) of every segment between the states
    q, v (W, n): the least T >= every t_min outside every gap
    (``synchronize.common_duration``); lim (4, n), acc (2, K, n) as in
    ``freevia.grid``."""
    W, n = q.shape
    out = np.empty(W - 1)
    t_min, lo, hi = np.empty(n), np.empty(n), np.empty(n)
    for k in range(W - 1):
        for j in range(n):
            t_min[j], lo[j], hi[j] = time_gap(q[k, j], v[k, j], q[k + 1, j], v[k + 1, j],
                                              lim[0, j], lim[1, j], lim[2, j], lim[3, j],
                                              acc[0, k, j], acc[1, k, j])
        out[k] = common_duration(t_min, lo, hi)
    return out


@njit
def tables(X: np.ndarray, V: np.ndarray, count: np.ndarray, span: np.ndarray,
           lim: np.ndarray, acc: np.ndarray, deadline: float = np.inf
           ) -> tuple[np.ndarray, np.ndarray, bool]:
    """(M, gapped, complete): M (3, K, n, m, m) t_min, gap_lo, gap_hi of every
    candidate edge (entries beyond ``count`` are not filled), gapped (K, n)
    whether joint j's edge from waypoint s has a gap for some pair; complete
    False when the clock passed ``deadline`` (perf_counter s) first."""
    W, m, n = X.shape
    M = np.empty((3, W - 1, n, m, m))
    gapped = np.zeros((W - 1, n), dtype=np.bool_)
    for k in range(W - 1):
        if k % 32 == 31 and now() > deadline:
            return M, gapped, False
        for j in range(n):
            e = span[1, k + 1, j]
            amin, amax = edge_acc(acc, k, e, j)
            for a in range(count[k, j]):
                for b in range(count[e, j]):
                    t, lo, hi = time_gap(X[k, a, j], V[k, a, j], X[e, b, j], V[e, b, j],
                                         lim[0, j], lim[1, j], lim[2, j], lim[3, j], amin,
                                         amax)
                    M[0, k, j, a, b], M[1, k, j, a, b], M[2, k, j, a, b] = t, lo, hi
                    gapped[k, j] |= hi > lo
    return M, gapped, True


@njit
def edge_duration(tau: np.ndarray, s: int, e: int) -> float:
    """tau_s + ... + tau_{e-1} (s)."""
    total = 0.0
    for i in range(s, e):
        total += tau[i]
    return total


@njit
def ok(M: np.ndarray, s: int, j: int, a: int, b: int, D: float) -> bool:
    """Whether duration D is feasible on joint j's edge (s; a -> b)."""
    slack = 1e-14 * D
    return M[0, s, j, a, b] <= D + slack and not (
        M[1, s, j, a, b] + slack < D < M[2, s, j, a, b] - slack)


@njit
def step_forward(M: np.ndarray, count: np.ndarray, span: np.ndarray, k: int,
                 ra: np.ndarray, tau: np.ndarray, out: np.ndarray) -> None:
    """out (n, m): reachability at waypoint k + 1 from ra (n, m) at waypoint k
    (for each joint: at its last waypoint <= k it does not ignore)."""
    for j in range(count.shape[1]):
        if span[1, k + 1, j] != k + 1:  # k + 1 ignored: carry
            out[j, :] = ra[j, :]
            continue
        s = span[0, k, j]
        D = edge_duration(tau, s, k + 1)
        for b in range(count[k + 1, j]):
            hit = False
            for a in range(count[s, j]):
                if ra[j, a] and ok(M, s, j, a, b, D):
                    hit = True
                    break
            out[j, b] = hit


@njit
def step_backward(M: np.ndarray, count: np.ndarray, span: np.ndarray, k: int,
                  rb: np.ndarray, tau: np.ndarray, out: np.ndarray) -> None:
    """out (n, m): candidates of waypoint k that reach rb (n, m) of waypoint
    k + 1 (for each joint: of its first waypoint >= k + 1 it does not ignore)."""
    for j in range(count.shape[1]):
        if span[0, k, j] != k:  # k ignored: carry
            out[j, :] = rb[j, :]
            continue
        e = span[1, k + 1, j]
        D = edge_duration(tau, k, e)
        for a in range(count[k, j]):
            hit = False
            for b in range(count[e, j]):
                if rb[j, b] and ok(M, k, j, a, b, D):
                    hit = True
                    break
            out[j, a] = hit


@njit
def forward(M: np.ndarray, count: np.ndarray, span: np.ndarray,
            tau: np.ndarray) -> np.ndarray:
    """R (W, n, m): candidates reachable from the start with durations tau."""
    W, n = count.shape
    R = np.zeros((W, n, M.shape[3]), dtype=np.bool_)
    R[0, :, 0] = True
    for k in range(W - 1):
        step_forward(M, count, span, k, R[k], tau, R[k + 1])
    return R


@njit
def backward(M: np.ndarray, count: np.ndarray, span: np.ndarray,
             tau: np.ndarray) -> np.ndarray:
    """R (W, n, m): candidates from which the goal is reachable with durations tau."""
    W, n = count.shape
    R = np.zeros((W, n, M.shape[3]), dtype=np.bool_)
    R[W - 1, :, 0] = True
    for k in range(W - 2, -1, -1):
        step_backward(M, count, span, k, R[k + 1], tau, R[k])
    return R


@njit
def least(M: np.ndarray, gapped: np.ndarray, count: np.ndarray, span: np.ndarray, k: int,
          ra: np.ndarray, rb: np.ndarray, tau: np.ndarray) -> float:
    """The least duration of segment k, the others as in tau, feasible
    for every joint from some candidate in ra (n, m) to some candidate in rb
    (n, m) (at the ends of the joint's edge over k): the largest of the
    joints' minima, pushed past gaps until every joint has a feasible pair
    (inf if a joint has no pair). Where every joint's edge over segment k
    spans more segments (each joint ignores a via next to it) it can be 0:
    two vias at one instant."""
    n = count.shape[1]
    t = 0.0
    for j in range(n):
        s, e = span[0, k, j], span[1, k + 1, j]
        c = edge_duration(tau, s, e) - tau[k]  # the rest of the edge
        best = np.inf
        for a in range(count[s, j]):
            if ra[j, a]:
                for b in range(count[e, j]):
                    if rb[j, b] and M[0, s, j, a, b] - c < best:
                        best = M[0, s, j, a, b] - c
        t = max(t, best)
    while np.isfinite(t):  # each pass raises t to a table value: finitely many
        new = t
        for j in range(n):
            s, e = span[0, k, j], span[1, k + 1, j]
            if not gapped[s, j]:  # feasible for every duration above its minimum
                continue
            c = edge_duration(tau, s, e) - tau[k]
            best = np.inf
            for a in range(count[s, j]):
                if not ra[j, a]:
                    continue
                for b in range(count[e, j]):
                    if rb[j, b]:
                        t0, lo, hi = M[0, s, j, a, b] - c, M[1, s, j, a, b] - c, \
                            M[2, s, j, a, b] - c
                        nxt = t0 if t0 > t else (hi if lo < t < hi else t)
                        best = min(best, nxt)
            new = max(new, best)
        if new <= t:
            break
        t = new
    return t
