"""The shortest torque-feasible duration of every waypoint segment, its via
states fixed.

A candidate duration T_k gives every joint its gentlest profile
(``gentle.profiles_at``); the plan's constant-acceleration pieces are sampled
and the torques evaluated (the ``dynamics`` object: the paper's recurrence,
compiled, one batched call); rho_k is the segment's largest |tau_j| / effort_j.
The joints' minimum times with their capacities give T_k's lower end; the
search is a safeguarded secant on rho_k against u = 1/T_k² — the dynamic torques
scale with 1/T², gravity not — vectorised over the segments (independent while
the vias are fixed), each evaluation sampling only the segments still searched.
The answer is the shortest T_k found feasible.

With ``curvature`` an evaluation also bounds the torque between samples: on a
sample spacing h the interpolation error is at most h²/8 max|tau''|, |tau''| h²
estimated by the largest second difference; the certified ratio is the sampled
one plus that bound.

Units: s, /s², N·m or N.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from planners.jit import njit
from planners.switching.effort import gentle
from planners.switching.freevia.search import segment_times
from planners.switching.segments import segment_arrays

#: Samples per plan piece while searching, and for the certificate.
SAMPLES = 2
DENSE = 17
#: The search aims this far below the effort (relative); the capacities' own
#: minimum times and the certificate may reach it to rounding (ROUNDING relative).
TARGET = 1.0 - 2e-4
ROUNDING = 1e-9
#: Relative precision of every segment's duration, and the search's step budget.
PRECISION = 1e-3
STEPS = 20


class Dynamics(Protocol):
    """The arm's inverse dynamics on batches of states (m, n): ``torques`` -> tau
    (m, n) N·m or N; ``terms`` -> Paul's (D (m, n, n), E (m, n))."""

    def torques(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray: ...

    def terms(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


@dataclass(frozen=True, eq=False)
class Evaluation:
    """A candidate plan: durations T (K,), profiles (6, K, n), its pieces (starts
    and durations (2, S), q, qd, qdd (3, S, n)), waypoint times (W,); its samples
    (states q, qd, qdd (m, n), waypoint segment (m,), torques (m, n)); rho (K,) the
    worst |tau| / effort per waypoint segment (inf where a joint cannot make T_k)."""

    T: np.ndarray
    prof: np.ndarray
    td: np.ndarray
    states: np.ndarray
    times: np.ndarray
    xs: np.ndarray
    vs: np.ndarray
    qdd: np.ndarray
    segment: np.ndarray
    tau: np.ndarray
    rho: np.ndarray


@njit
def _prepare(T: np.ndarray, q: np.ndarray, v: np.ndarray, lim: np.ndarray, cap: np.ndarray,
             active: np.ndarray, count: int) -> tuple[np.ndarray, ...]:
    """Profiles, pieces and the samples of the pieces on active segments."""
    _, prof, ok = gentle.profiles_at(T, q, v, lim, cap, active)
    td, states, times = segment_arrays(q, v, T, prof)
    S = td.shape[1]
    seg = np.empty(S, dtype=np.int64)
    k = 0
    for s in range(S):
        while k < T.shape[0] - 1 and td[0, s] + 0.5 * td[1, s] >= times[k + 1]:
            k += 1
        seg[s] = k
    keep = np.array([s for s in range(S) if active[seg[s]]], dtype=np.int64)
    idx, xs, vs = gentle.samples(td[0][keep], td[1][keep], states[0][keep], states[1][keep],
                                 states[2][keep], count)
    piece = keep[idx]
    return prof, ok, td, states, times, xs, vs, states[2][piece], seg[piece]


@njit
def _ratios(tau: np.ndarray, effort: np.ndarray, segment: np.ndarray, K: int, count: int,
            curvature: bool) -> np.ndarray:
    """The largest |tau| / effort per waypoint segment (K,), plus the bound between
    samples with ``curvature`` (samples come ``count`` per piece)."""
    m, n = tau.shape
    rho = np.zeros(K)
    for p in range(m // count):
        for j in range(n):
            top, bend = 0.0, 0.0
            for i in range(count):
                top = max(top, abs(tau[p * count + i, j]))
                if curvature and 0 < i < count - 1:
                    r = p * count + i
                    bend = max(bend, abs(tau[r + 1, j] - 2.0 * tau[r, j] + tau[r - 1, j]))
            k = segment[p * count]
            rho[k] = max(rho[k], (top + bend / 8.0) / effort[j])
    return rho


def evaluate(T: np.ndarray, q: np.ndarray, v: np.ndarray, lim: np.ndarray,
             cap: np.ndarray, dynamics: Dynamics, effort: np.ndarray,
             active: np.ndarray | None = None, count: int | None = None,
             curvature: bool = False) -> Evaluation:
    """The plan of durations T through the states q, v (W, n) and its torques on
    the ``active`` segments (all by default; the others' rho is 0), ``count``
    samples per piece (default ``SAMPLES``)."""
    act = np.ones(T.shape[0], dtype=np.bool_) if active is None else active
    count = SAMPLES if count is None else count
    prof, ok, td, states, times, xs, vs, qdd, seg = _prepare(
        np.ascontiguousarray(T, dtype=float), q, v, lim, cap, act, count)
    tau = (np.asarray(dynamics.torques(xs, vs, qdd)) if len(xs)
           else np.zeros((0, q.shape[1])))
    rho = _ratios(tau, effort, seg, T.shape[0], count, curvature)
    return Evaluation(T, prof, td, states, times, xs, vs, qdd, seg, tau,
                      np.where(ok, rho, np.inf))


@njit
def _step(t: np.ndarray, rho: np.ndarray, todo: np.ndarray, bt: np.ndarray, br: np.ndarray,
          gt: np.ndarray, gr: np.ndarray, grow: np.ndarray, target: float,
          precision: float) -> np.ndarray:
    """Record the evaluation (t, rho) in the brackets (in place; NaN: no end yet)
    and return the next trials; ``todo`` (in place) says which segments go on.
    Without a feasible end the infeasible one grows by ``grow`` (in place): first
    half as much as if the torques scaled with 1/T² (they do not: gravity does
    not, and the profiles change with T), at least 1 %, then by its square each
    time (a doubling step in log T: near gravity's own limit rho falls slowly);
    with both ends, the secant in u = 1/T² for rho = target, kept in the middle
    80 % of the bracket (else its middle)."""
    out = gt.copy()
    for k in range(t.shape[0]):
        if todo[k]:
            if rho[k] <= target:
                gt[k], gr[k] = t[k], rho[k]
            else:
                bt[k], br[k] = t[k], rho[k]
        todo[k] = gt[k] != gt[k] or (bt[k] == bt[k] and gt[k] > bt[k] * (1.0 + precision))
        if not todo[k]:
            continue
        r = br[k] if np.isfinite(br[k]) else 4.0
        if gt[k] != gt[k]:
            first = max(1.0 + 0.5 * (np.sqrt(r / target) - 1.0), 1.01)
            grow[k] = first if grow[k] == 0.0 else min(grow[k] * grow[k], 4.0)
            out[k] = bt[k] * grow[k]
            continue
        w = (target - gr[k]) / (r - gr[k]) if r > gr[k] else 0.5
        w = w if 0.1 < w < 0.9 else 0.5
        ub, ug = 1.0 / (bt[k] * bt[k]), 1.0 / (gt[k] * gt[k])
        out[k] = 1.0 / np.sqrt(ug + w * (ub - ug))
    return out


def shortest(q: np.ndarray, v: np.ndarray, lim: np.ndarray, cap: np.ndarray,
             dynamics: Dynamics, effort: np.ndarray,
             guess: np.ndarray | None = None) -> Evaluation | None:
    """The shortest torque-feasible durations (to PRECISION) with every joint's
    gentlest profile; None when some segment has none within STEPS steps.
    ``guess`` (K,): durations to try second where the capacities' own are too
    short (the previous round's)."""
    t = segment_times(q, v, lim, cap) * (1.0 + 1e-12)  # the capacities' minimum times
    K = t.shape[0]
    bt, br, gt, gr = (np.full(K, np.nan) for _ in range(4))
    grow = np.zeros(K)
    todo = np.ones(K, dtype=np.bool_)
    ev = evaluate(t, q, v, lim, cap, dynamics, effort, todo)
    at_capacity = ev.rho <= 1.0 + ROUNDING  # the capacities themselves fit: no search
    gt[at_capacity], gr[at_capacity] = t[at_capacity], ev.rho[at_capacity]
    todo &= ~at_capacity
    low = t
    t = _step(t, ev.rho, todo, bt, br, gt, gr, grow, TARGET, PRECISION)
    if guess is not None:  # a better second trial than the growth rule, where it is longer
        t = np.where(todo & (guess > low * (1.0 + PRECISION)), guess, t)
    for _ in range(STEPS):
        if not todo.any():
            break
        ev = evaluate(t, q, v, lim, cap, dynamics, effort, todo)
        t = _step(t, ev.rho, todo, bt, br, gt, gr, grow, TARGET, PRECISION)
    if np.isnan(gt).any():
        return None
    return evaluate(gt, q, v, lim, cap, dynamics, effort)
