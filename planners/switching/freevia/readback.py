"""The free-via search's read-back, compiled (numba): one chain of candidates
per joint meeting the segment durations tau, its states and exact durations
(``freevia.descend`` keeps them if shorter), and a second start from every
joint's own fastest chain.

The graph G = (M, gapped, count, span) is as in ``freevia.search``.
Units: s; arrays (W, n) for states, (K,) for durations.
"""

from __future__ import annotations

import numpy as np

from planners.jit import njit
from planners.switching.freevia.grid import states
from planners.switching.freevia.search import edge_duration, forward, ok, segment_times

Graph = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]

#: Segments the descent shortens to 0 (two vias at one instant: every joint
#: passes one state there) are given this duration (s) in the states read
#: back: consumers of the plan (the IPOPT warm start) need positive intervals,
#: and 1e-5 s is far above rounding (the states differ by ~v x 1e-5).
LIFT = 1e-5


@njit
def shortest_start(G: Graph, tau_ref: np.ndarray) -> np.ndarray:
    """Durations (K,) from every joint's own fastest chain of the grid (a
    shortest path with edge weights t_min; an edge over several segments is
    split in proportion to tau_ref): per segment the largest over the joints.
    Feasible unless a gap intervenes (check with ``forward``)."""
    M, _, count, span = G
    W, n = count.shape
    m = M.shape[3]
    out = np.zeros(W - 1)
    dist = np.empty((W, m))
    parent = np.zeros((W, m), dtype=np.int64)
    for j in range(n):
        dist[:, :] = np.inf
        dist[0, 0] = 0.0
        for s in range(W - 1):
            if count[s, j] == 0:
                continue
            e = span[1, s + 1, j]
            for a in range(count[s, j]):
                if np.isfinite(dist[s, a]):
                    for b in range(count[e, j]):
                        d = dist[s, a] + M[0, s, j, a, b]
                        if d < dist[e, b]:
                            dist[e, b], parent[e, b] = d, a
        e, b = W - 1, 0
        while e > 0:
            s = span[0, e - 1, j]
            a = parent[e, b]
            t = M[0, s, j, a, b]
            ref = edge_duration(tau_ref, s, e)
            for i in range(s, e):
                out[i] = max(out[i], t * (tau_ref[i] / ref if ref > 0 else 1.0 / (e - s)))
            e, b = s, a
    return out


@njit
def feasible(G: Graph, tau: np.ndarray) -> bool:
    """Whether every joint has a chain meeting the durations tau (K,), all finite."""
    R = forward(G[0], G[2], G[3], tau)
    return bool(np.all(R[-1, :, 0])) and bool(np.all(np.isfinite(tau)))


@njit
def read_back(G: Graph, tau: np.ndarray, q: np.ndarray, V: np.ndarray) -> np.ndarray:
    """One chain per joint meeting tau, candidate indices (W, n): backward from
    the goal, at each via the joint does not ignore the admissible candidate
    (reachable from the start, feasible to the next pick) whose velocity is
    nearest the straight line through the neighbours' positions q (W, n);
    the lowest index on ties."""
    M, _, count, span = G
    W, n = count.shape
    Rf = forward(M, count, span, tau)
    pick = np.zeros((W, n), dtype=np.int64)
    for k in range(W - 2, 0, -1):
        time = max(tau[k - 1] + tau[k], 1e-300)
        for j in range(n):
            e = span[1, k + 1, j]
            D = edge_duration(tau, k, e)
            target = (q[k + 1, j] - q[k - 1, j]) / time
            best = np.inf
            for a in range(count[k, j]):
                if Rf[k, j, a] and ok(M, k, j, a, pick[e, j], D):
                    score = abs(V[k, a, j] - target)
                    if score < best:
                        best, pick[k, j] = score, a
    return pick


@njit
def lifted_states(G: Graph, tau: np.ndarray, X: np.ndarray, V: np.ndarray, pick: np.ndarray,
                   lim: np.ndarray, acc: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, v, seg): the states of the chain pick with durations tau, segments
    shorter than LIFT lifted to it, and their exact durations. Where a lifted
    segment's states lie on a full-acceleration ramp of some joint, rounding
    can leave its move a hair short of the ramp (feasible only after a
    reversal: the duration jumps); then 10 and 100 x LIFT are tried, the
    shortest result kept."""
    count, span = G[2], G[3]
    lift = LIFT
    q, v = states(count, span, np.maximum(tau, lift), X, V, pick, lim, acc)
    seg = segment_times(q, v, lim, acc)
    if tau.min() >= LIFT:
        return q, v, seg
    for _ in range(2):
        if seg.sum() <= np.maximum(tau, lift).sum() * (1.0 + 1e-9):
            break
        lift *= 10.0
        q2, v2 = states(count, span, np.maximum(tau, lift), X, V, pick, lim, acc)
        seg2 = segment_times(q2, v2, lim, acc)
        if seg2.sum() < seg.sum():
            q, v, seg = q2, v2, seg2
    return q, v, seg
