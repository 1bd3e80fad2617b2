"""The free-via search's pair move, compiled (numba): the best durations of
two adjacent segments k, k + 1 with every other tau fixed, over every
candidate of the via k + 1 between them.

With the reachability rf (n, m) at waypoint k (from the start) and rb at
waypoint k + 2 (to the goal) fixed, joint j can meet (tau_k, tau_k+1) through
its candidate b of via k + 1 iff some reachable a has a feasible edge a -> b of
duration tau_k and some c in rb an edge b -> c of duration tau_k+1. Without
infeasible gaps that is the orthant tau_k >= A_j(b) = min_a t_min(a, b),
tau_k+1 >= B_j(b) = min_c t_min(b, c): each joint's feasible set is a
staircase of m corners, and the least tau_k + tau_k+1 in the intersection has
tau_k at one of the n m values A_j(b), with tau_k+1 = max_j min_{b: A_j(b) <=
tau_k} B_j(b) (:func:`relaxed`, exact for edges without gaps). The move takes
that tau_k, re-minimises tau_k+1 and then tau_k exactly (``search.least``,
gaps included) and keeps the pair only if its sum is shorter: never worse,
feasible. It replaces the pair exchanges (``descend._exchange``: three trial
factors each way) by the optimum over all of them.

A joint that ignores waypoint k, k + 1 or k + 2 (free position and velocity)
couples the pair with its neighbours: the move is not made there.

The graph G = (M, gapped, count, span) is as in ``freevia.search``. Units: s.
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit
from planners.switching.freevia.clock import now
from planners.switching.freevia.search import backward, least, step_backward, step_forward

Graph = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


@njit
def plain(count: np.ndarray, span: np.ndarray, k: int) -> bool:
    """Whether every joint has its own candidates at waypoints k, k + 1, k + 2."""
    for j in range(count.shape[1]):
        if span[0, k, j] != k or count[k + 1, j] == 0 or span[1, k + 2, j] != k + 2:
            return False
    return True


@njit
def relaxed(M: np.ndarray, count: np.ndarray, k: int, rf: np.ndarray, rb: np.ndarray,
            A: np.ndarray, B: np.ndarray, cand: np.ndarray) -> float:
    """The tau_k (s) of the least tau_k + tau_k+1 with gaps ignored (inf: none);
    A, B (n, m) and cand (n m,) are work arrays."""
    n = count.shape[1]
    found = 0
    for j in range(n):
        for b in range(count[k + 1, j]):
            x = math.inf
            for a in range(count[k, j]):
                if rf[j, a] and M[0, k, j, a, b] < x:
                    x = M[0, k, j, a, b]
            y = math.inf
            for c in range(count[k + 2, j]):
                if rb[j, c] and M[0, k + 1, j, b, c] < y:
                    y = M[0, k + 1, j, b, c]
            A[j, b], B[j, b] = x, y
            if math.isfinite(x) and math.isfinite(y):
                cand[found] = x
                found += 1
    best, best_t = math.inf, math.inf
    for i in range(found):
        t, t2 = cand[i], 0.0
        for j in range(n):
            y = math.inf
            for b in range(count[k + 1, j]):
                if A[j, b] <= t and B[j, b] < y:
                    y = B[j, b]
            t2 = max(t2, y)
            if t + t2 >= best:
                break
        if t + t2 < best:
            best, best_t = t + t2, t
    return best_t


@njit
def pair_move(G: Graph, tau: np.ndarray, k: int, rf: np.ndarray, rb2: np.ndarray,
              work: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]) -> None:
    """Shorten tau_k + tau_k+1 (in place) given rf (n, m) at waypoint k and rb2
    at waypoint k + 2; ``work`` = (A, B, cand, buf, buf2) from :func:`workspace`."""
    M, gapped, count, span = G
    if not plain(count, span, k):
        return
    A, B, cand, buf, buf2 = work
    t = relaxed(M, count, k, rf, rb2, A, B, cand)
    if not math.isfinite(t):
        return
    old_k, old_k1 = tau[k], tau[k + 1]
    tau[k] = t
    step_forward(M, count, span, k, rf, tau, buf)
    tau[k + 1] = least(M, gapped, count, span, k + 1, buf, rb2, tau)
    if math.isfinite(tau[k + 1]):
        step_backward(M, count, span, k + 1, rb2, tau, buf2)
        tau[k] = least(M, gapped, count, span, k, rf, buf2, tau)
    if not tau[k] + tau[k + 1] < old_k + old_k1:
        tau[k], tau[k + 1] = old_k, old_k1


@njit
def workspace(n: int, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                       np.ndarray]:
    """Work arrays of :func:`pair_move` for n joints, m candidates."""
    return (np.empty((n, m)), np.empty((n, m)), np.empty(n * m),
            np.zeros((n, m), dtype=np.bool_), np.zeros((n, m), dtype=np.bool_))


@njit
def pair_pass(G: Graph, tau: np.ndarray, deadline: float = np.inf) -> None:
    """The pair move on every k = 0..K-2 in order (tau feasible in, feasible out):
    the forward reachability stepped along, the backward one from one pass at
    the start (nothing beyond k + 1 has changed yet when k is reached). Stops
    when the clock passes ``deadline`` (perf_counter s)."""
    M, _, count, span = G
    K = tau.shape[0]
    n, m = count.shape[1], M.shape[3]
    Rb = backward(M, count, span, tau)
    rf = np.zeros((n, m), dtype=np.bool_)
    rf[:, 0] = True
    nxt = np.zeros_like(rf)
    work = workspace(n, m)
    for k in range(K - 1):
        if k % 32 == 31 and now() > deadline:
            return
        pair_move(G, tau, k, rf, Rb[k + 2], work)
        step_forward(M, count, span, k, rf, tau, nxt)
        rf[:, :] = nxt
