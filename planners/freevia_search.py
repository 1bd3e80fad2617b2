"""The free-via search on candidate tables (compiled with numba).

For candidate states X, V (W, m, n) (``freevia_grid``) the tables
M[:, k, j, a, b] (3, K, n, m, m) hold joint j's minimum time and infeasible
gap (t_min, gap_lo, gap_hi) from candidate a of waypoint k to candidate b of
waypoint k + 1 (``phase_scalar.min_time_gap1``). Duration tau is feasible
on that edge iff t_min <= tau and not gap_lo < tau < gap_hi. For fixed
segment durations tau (K,) the joints decouple: R[k, j, a] says whether
candidate a of waypoint k is reachable from the start (forward) or reaches
the goal (backward) through feasible edges, and the least tau_k with every
other tau fixed is exact (:func:`least`). :func:`descend` runs Gauss–Seidel
sweeps over the tau_k and pair exchanges (raise one tau by a factor,
re-minimise its neighbour); :func:`read_back` takes one chain per joint.

Units: s for durations; arrays as above, K = W - 1 segments.
"""

from __future__ import annotations

import numpy as np

from planners.jit import njit
from planners.phase_scalar import min_time_gap1


@njit
def segment_times(q: np.ndarray, v: np.ndarray, lim: np.ndarray) -> np.ndarray:
    """Exact synchronized duration (K,) of every segment between the states
    q, v (W, n): the least T >= every t_min outside every gap
    (``phase.common_duration``); lim (6, n) as in ``freevia_grid``."""
    W, n = q.shape
    out = np.empty(W - 1)
    lo = np.empty(n)
    hi = np.empty(n)
    for k in range(W - 1):
        T = -np.inf
        for j in range(n):
            t, lo[j], hi[j] = min_time_gap1(q[k, j], v[k, j], q[k + 1, j], v[k + 1, j],
                                            lim[2, j], lim[3, j], lim[4, j], lim[5, j])
            T = max(T, t)
        for _ in range(n + 1):
            nxt = T
            for j in range(n):
                if lo[j] < T < hi[j]:
                    nxt = max(nxt, hi[j])
            if nxt == T:
                break
            T = nxt
        out[k] = T
    return out


@njit
def tables(X: np.ndarray, V: np.ndarray, count: np.ndarray,
           lim: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(M, gapped): M (3, K, n, m, m) t_min, gap_lo, gap_hi of every candidate
    edge (entries beyond ``count`` are not filled), gapped (K, n) whether
    segment k has an edge with a gap for joint j."""
    W, m, n = X.shape
    M = np.empty((3, W - 1, n, m, m))
    gapped = np.zeros((W - 1, n), dtype=np.bool_)
    for k in range(W - 1):
        for j in range(n):
            for a in range(count[k, j]):
                for b in range(count[k + 1, j]):
                    t, lo, hi = min_time_gap1(X[k, a, j], V[k, a, j], X[k + 1, b, j],
                                              V[k + 1, b, j], lim[2, j], lim[3, j],
                                              lim[4, j], lim[5, j])
                    M[0, k, j, a, b], M[1, k, j, a, b], M[2, k, j, a, b] = t, lo, hi
                    gapped[k, j] |= hi > lo
    return M, gapped


@njit
def _ok(M: np.ndarray, k: int, j: int, a: int, b: int, tau: float) -> bool:
    return M[0, k, j, a, b] <= tau and not (M[1, k, j, a, b] < tau < M[2, k, j, a, b])


@njit
def step_forward(M: np.ndarray, count: np.ndarray, k: int, ra: np.ndarray,
                 tau: float, out: np.ndarray) -> None:
    """out (n, m): candidates of waypoint k + 1 reachable from ra (n, m) in tau."""
    for j in range(count.shape[1]):
        for b in range(count[k + 1, j]):
            hit = False
            for a in range(count[k, j]):
                if ra[j, a] and _ok(M, k, j, a, b, tau):
                    hit = True
                    break
            out[j, b] = hit


@njit
def step_backward(M: np.ndarray, count: np.ndarray, k: int, rb: np.ndarray,
                  tau: float, out: np.ndarray) -> None:
    """out (n, m): candidates of waypoint k that reach rb (n, m) of k + 1 in tau."""
    for j in range(count.shape[1]):
        for a in range(count[k, j]):
            hit = False
            for b in range(count[k + 1, j]):
                if rb[j, b] and _ok(M, k, j, a, b, tau):
                    hit = True
                    break
            out[j, a] = hit


@njit
def forward(M: np.ndarray, count: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """R (W, n, m): candidates reachable from the start with durations tau."""
    W, n = count.shape
    R = np.zeros((W, n, M.shape[3]), dtype=np.bool_)
    R[0, :, 0] = True
    for k in range(W - 1):
        step_forward(M, count, k, R[k], tau[k], R[k + 1])
    return R


@njit
def backward(M: np.ndarray, count: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """R (W, n, m): candidates from which the goal is reachable with durations tau."""
    W, n = count.shape
    R = np.zeros((W, n, M.shape[3]), dtype=np.bool_)
    R[W - 1, :, 0] = True
    for k in range(W - 2, -1, -1):
        step_backward(M, count, k, R[k + 1], tau[k], R[k])
    return R


@njit
def least(M: np.ndarray, gapped: np.ndarray, count: np.ndarray, k: int, ra: np.ndarray,
          rb: np.ndarray) -> float:
    """The least duration of segment k feasible for every joint from some
    candidate in ra (n, m) to some candidate in rb (n, m): the largest of the
    joints' minima, pushed past gaps until every joint has a feasible pair
    (inf if a joint has no pair); gapped (K, n): whether joint j has a gap
    on some edge of segment k."""
    n = count.shape[1]
    tau = -np.inf
    for j in range(n):
        best = np.inf
        for a in range(count[k, j]):
            if ra[j, a]:
                for b in range(count[k + 1, j]):
                    if rb[j, b] and M[0, k, j, a, b] < best:
                        best = M[0, k, j, a, b]
        tau = max(tau, best)
    while np.isfinite(tau):  # each pass raises tau to a table value: finitely many
        new = tau
        for j in range(n):
            if not gapped[k, j]:  # feasible for every tau above its minimum
                continue
            best = np.inf
            for a in range(count[k, j]):
                if not ra[j, a]:
                    continue
                for b in range(count[k + 1, j]):
                    if rb[j, b]:
                        t0, lo, hi = M[0, k, j, a, b], M[1, k, j, a, b], M[2, k, j, a, b]
                        nxt = t0 if t0 > tau else (hi if lo < tau < hi else tau)
                        best = min(best, nxt)
            new = max(new, best)
        if new <= tau:
            break
        tau = new
    return tau
