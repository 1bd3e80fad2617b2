"""Choosing free via velocities and free via positions to minimise the total
time of the switching planner.

The total time is a sum of segment times T_k, and via k only changes the two
segments beside it. The search is a block coordinate descent over vias in
red–black order (odd vias together, then even ones: their neighbours are
fixed, so all of them are updated in one vectorised step):

1. start from the stop-at-every-via solution (free velocities 0; free
   positions interpolated between the joint's given positions and moved
   where a given velocity can still be braked), so the result is never worse
   than stopping;
2. per via, m candidates per joint (a grid over the allowed velocity window,
   around the current value, shrinking each sweep; a 2-D grid when the
   position is free too); A_ij, B_ij = joint j's minimum times into and out
   of the via with candidate i (closed form, ``phase.min_time``);
3. the via subproblem min_v [max_j A_j(v_j) + max_j B_j(v_j)] is solved
   exactly on the grid: for every threshold tau among the A values, each
   joint takes its candidate with least B among those with A <= tau; the
   best tau + max_j B wins;
4. the move is kept only if the exact synchronized times (which also respect
   the joints' infeasible-duration gaps) of the two segments decrease.

Cost: ``sweeps`` x 2 vectorised steps; each is two ``min_time`` calls on
(vias, m, n) arrays, an (vias, m n, m, n) threshold table and one exact
evaluation of every segment.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from planners import phase
from planners.problem import Limits, Problem, velocity_window

SWEEPS = 5
CANDIDATES = 16
SHRINK = 0.35
REL_STOP = 1e-7


def choose(problem: Problem, sweeps: int = SWEEPS,
           m: int = CANDIDATES) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """Waypoint positions and velocities (W, n), free components chosen, and
    facts about the search (sweeps, steps, stop-at-every-via duration)."""
    lim = problem.limits
    q = np.stack([w.q for w in problem.waypoints])
    v = np.stack([w.qd for w in problem.waypoints])
    free_q, free_v = np.isnan(q), np.isnan(v)
    q = _initial_positions(q, v, free_q, lim)
    v = np.where(free_v, 0.0, v)
    info: dict[str, Any] = {"sweeps": 0, "steps": 0, "free_velocities": int(free_v.sum()),
                            "free_positions": int(free_q.sum())}
    free_any = np.flatnonzero(np.any(free_v | free_q, axis=1))
    if free_any.size == 0:
        return q, v, info
    seg = _segment_times(q, v, lim)
    info["stop_duration"] = float(seg.sum())
    for s in range(sweeps):
        before = float(seg.sum())
        for parity in (1, 0):
            vias = free_any[free_any % 2 == parity]
            if vias.size:
                q, v, seg = _step(q, v, seg, vias, free_q, free_v, lim, SHRINK ** s, m)
                info["steps"] += 1
        info["sweeps"] = s + 1
        if before - float(seg.sum()) <= REL_STOP * before:
            break
    info["duration"] = float(seg.sum())
    return q, v, info


def _initial_positions(q: np.ndarray, v: np.ndarray, free_q: np.ndarray,
                       lim: Limits) -> np.ndarray:
    """Free positions: linear in the waypoint index between given ones, then
    moved into the range where the given velocity (if any) can be braked."""
    if not free_q.any():
        return q
    q = q.copy()
    idx = np.arange(q.shape[0])
    for j in np.flatnonzero(free_q.any(axis=0)):
        known = ~free_q[:, j]
        q[~known, j] = np.interp(idx[~known], idx[known], q[known, j])
    vv = np.where(np.isnan(v), 0.0, v)
    lo = lim.min_position + vv * vv / (2.0 * lim.max_acceleration)
    hi = lim.max_position + vv * vv / (2.0 * lim.min_acceleration)
    return np.where(free_q, np.clip(q, lo, np.maximum(lo, hi)), q)


def _segment_times(q: np.ndarray, v: np.ndarray, lim: Limits) -> np.ndarray:
    """Exact synchronized duration of every segment (K,)."""
    p = phase.pieces(q[:-1], v[:-1], q[1:], v[1:], lim.min_velocity, lim.max_velocity,
                     lim.min_acceleration, lim.max_acceleration)
    t_min, lo, hi = phase.feasible_durations(p)
    T = np.max(t_min, axis=-1)
    for _ in range(q.shape[1] + 1):
        blocked = (lo < T[:, None]) & (T[:, None] < hi)
        if not blocked.any():
            break
        T = np.maximum(T, np.max(np.where(blocked, hi, -np.inf), axis=-1))
    return T


def _grid(center: np.ndarray, lo: np.ndarray, hi: np.ndarray, width: float,
          count: int) -> np.ndarray:
    """count values (..., count): center first, then a grid over the window
    [lo, hi] narrowed to +-width*(hi - lo) around center."""
    half = width * (hi - lo)
    a = np.maximum(lo, center - half)
    b = np.minimum(hi, center + half)
    t = np.linspace(0.0, 1.0, count - 1)
    return np.concatenate((center[..., None], a[..., None] + (b - a)[..., None] * t), axis=-1)


def _candidates(q: np.ndarray, v: np.ndarray, vias: np.ndarray, free_q: np.ndarray,
                free_v: np.ndarray, lim: Limits, width: float,
                m: int) -> tuple[np.ndarray, np.ndarray]:
    """Candidate positions and velocities (P, m, n) for the vias."""
    qk, vk, fq, fv = q[vias], v[vias], free_q[vias], free_v[vias]
    side = round(float(np.sqrt(m)))
    xg = _grid(qk, lim.min_position, lim.max_position, width, m)
    x_both = np.repeat(_grid(qk, lim.min_position, lim.max_position, width, side), side, -1)
    both = fq & fv
    X = np.where(both[..., None], x_both, np.where(fq[..., None], xg, qk[..., None]))
    X = np.moveaxis(X, -1, -2)  # (P, m, n)
    vlo, vhi = velocity_window(X, lim)
    vg = _grid(vk, lim.min_velocity, lim.max_velocity, width, m)
    v_both = np.tile(_grid(vk, lim.min_velocity, lim.max_velocity, width, side), side)
    V = np.where(both[..., None], v_both, np.where(fv[..., None], vg, vk[..., None]))
    V = np.moveaxis(V, -1, -2)
    V = np.where(fv[:, None, :], np.clip(V, vlo, np.maximum(vlo, vhi)), V)
    # a free position under a given velocity stays where that velocity can brake
    xlo = lim.min_position + V * V / (2.0 * lim.max_acceleration)
    xhi = lim.max_position + V * V / (2.0 * lim.min_acceleration)
    X = np.where(fq[:, None, :] & ~fv[:, None, :], np.clip(X, xlo, np.maximum(xlo, xhi)), X)
    return X, V


def _step(q: np.ndarray, v: np.ndarray, seg: np.ndarray, vias: np.ndarray,
          free_q: np.ndarray, free_v: np.ndarray, lim: Limits, width: float,
          m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One vectorised update of the given (mutually non-adjacent) vias."""
    X, V = _candidates(q, v, vias, free_q, free_v, lim, width, m)
    args = (lim.min_velocity, lim.max_velocity, lim.min_acceleration, lim.max_acceleration)
    A = phase.min_time(q[vias - 1][:, None], v[vias - 1][:, None], X, V, *args)
    B = phase.min_time(X, V, q[vias + 1][:, None], v[vias + 1][:, None], *args)
    P, _, n = A.shape
    tau = A.reshape(P, -1)  # thresholds (P, m n)
    ok = A[:, None, :, :] <= tau[:, :, None, None]  # (P, mn, m, n)
    best_b = np.min(np.where(ok, B[:, None], np.inf), axis=2)  # (P, mn, n)
    total = tau + np.max(best_b, axis=-1)
    t_star = tau[np.arange(P), np.argmin(total, axis=1)]  # (P,)
    pick = np.argmin(np.where(t_star[:, None, None] >= A, B, np.inf), axis=1)  # (P, n)
    rows = np.arange(P)[:, None]
    cols = np.arange(n)[None, :]
    q_new, v_new = q.copy(), v.copy()
    q_new[vias] = X[rows, pick, cols]
    v_new[vias] = V[rows, pick, cols]
    seg_new = _segment_times(q_new, v_new, lim)
    better = seg_new[vias - 1] + seg_new[vias] < seg[vias - 1] + seg[vias]
    keep = vias[better]
    q_out, v_out, seg_out = q.copy(), v.copy(), seg.copy()
    q_out[keep], v_out[keep] = q_new[keep], v_new[keep]
    seg_out[keep - 1], seg_out[keep] = seg_new[keep - 1], seg_new[keep]
    return q_out, v_out, seg_out
