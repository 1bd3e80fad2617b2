"""The free-via search's pair move (``freevia.pair``) against an exhaustive
answer on the same candidate tables: for segments k, k + 1 with every other
duration fixed, every choice of one candidate of via k + 1 per joint, and for
it the least duration of each segment that every joint meets from some
reachable candidate (numpy, over every t_min and gap end of the tables). The
move must be feasible, never worse than its start, never better than the
exhaustive optimum, and equal to it where no edge involved has a gap (the real
tables, and the same tables with every gap removed); and the planner with it
(beyond 32 waypoints) verifies and is within 0.5 % of IPOPT."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from benchmarks.bench_scale import walk
from dynamics import robots
from planners import optimal, request, switching
from planners.checks.verify import verify
from planners.switching import freevia
from planners.switching.freevia import pair
from planners.switching.freevia.descend import descend
from planners.switching.freevia.grid import candidates, spans
from planners.switching.freevia.search import backward, forward, segment_times, tables

PUMA = robots.get("puma560")


def _walk(n: int, seed: int) -> list[dict[str, list[float]]]:
    rng = np.random.default_rng(seed)
    lo, hi = 0.8 * PUMA.min_position, 0.8 * PUMA.max_position
    q = np.clip(np.cumsum(rng.uniform(-0.4, 0.4, (n, PUMA.dof)), axis=0), lo, hi)
    return [{"q": x.tolist()} for x in q]


def _feasible(t: np.ndarray, lo: np.ndarray, hi: np.ndarray, D: float) -> np.ndarray:
    """Which edges (arrays of t_min, gap_lo, gap_hi) admit duration D (1e-14 slack,
    the tables' meaning: ``freevia.search``)."""
    s = 1e-14 * D
    return (t <= D + s) & ~((lo + s < D) & (hi - s > D))


def _least_per_choice(edges: np.ndarray, mask: np.ndarray, choices: np.ndarray) -> np.ndarray:
    """For each row of choices (C, n) (a candidate b of the via per joint) the least
    duration D that every joint j meets with an edge (3, n, m, m) [j, a, b] (or
    [j, b, a] transposed in by the caller) from some a with mask[j, a]: the least
    of every t_min and gap end that is feasible (inf: none)."""
    n = mask.shape[0]
    t, lo, hi = edges
    sel = mask[:, :, None]
    points = np.unique(np.concatenate((t[np.broadcast_to(sel, t.shape)],
                                       hi[np.broadcast_to(sel, hi.shape)])))
    points = points[np.isfinite(points)]
    ok = np.zeros((n, t.shape[2], points.size), dtype=bool)  # [j, b, point]
    for i, D in enumerate(points):
        ok[:, :, i] = (_feasible(t, lo, hi, D) & sel).any(axis=1)
    every = ok[np.arange(n), choices].all(axis=1)  # (C, points)
    first = np.where(every.any(axis=1), every.argmax(axis=1), -1)
    return np.where(first >= 0, points[np.maximum(first, 0)], np.inf)


def _exhaustive(M: np.ndarray, k: int, rf: np.ndarray, rb: np.ndarray, m: int) -> float:
    """min tau_k + tau_k+1 over every candidate of via k + 1 per joint (m^n)."""
    n = rf.shape[0]
    choices = np.array(list(itertools.product(range(m), repeat=n)))
    first = _least_per_choice(M[:, k, :, :m, :m], rf[:, :m], choices)
    second = _least_per_choice(np.swapaxes(M[:, k + 1, :, :m, :m], 2, 3), rb[:, :m], choices)
    return float((first + second).min())


def _gapped(M: np.ndarray, k: int, rf: np.ndarray, rb: np.ndarray, m: int) -> bool:
    """Whether an edge of segment k from rf or of k + 1 into rb has a gap."""
    first = (M[2, k, :, :m, :m] > M[1, k, :, :m, :m]) & rf[:, :m, None]
    second = (M[2, k + 1, :, :m, :m] > M[1, k + 1, :, :m, :m]) & rb[:, None, :m]
    return bool(first.any() or second.any())


def _graph(seed: int, m: int) -> tuple[tuple[np.ndarray, ...], np.ndarray]:
    """The candidate tables of a seeded 5-waypoint walk (free via velocities, m
    candidates over a quarter of the window), and a feasible start: stopping at
    every via, on odd seeds improved by one sweep of exchanges."""
    prob = request.build(PUMA, _walk(5, seed))
    lim = prob.limits
    acc = freevia.kinematic_bounds(prob)
    bounds = np.stack((lim.min_position, lim.max_position, lim.min_velocity, lim.max_velocity))
    q = np.stack([w.q for w in prob.waypoints])
    v = np.zeros_like(q)
    free = np.zeros(q.shape, dtype=bool)
    free[1:-1] = True
    X, V, count = candidates(q, v, np.zeros_like(free), free, bounds, acc, 0.25, m)
    span = spans(count)
    M, gapped, _ = tables(X, V, count, span, bounds, acc)
    tau = segment_times(q, v, bounds, acc)
    if seed % 2:
        descend((M, gapped, count, span), tau, np.array(freevia.EXCHANGE), 1, np.zeros(0),
                np.zeros(0))
    return (M, gapped, count, span), tau


@pytest.mark.parametrize("gaps", [True, False])
@pytest.mark.parametrize("seed", range(6))
def test_pair_move_against_exhaustive(seed: int, gaps: bool) -> None:
    """gaps False: the same tables with every gap removed (every duration above
    t_min feasible), where the move is exact."""
    m = 4
    G, tau0 = _graph(seed, m)
    M, gapped, count, span = G
    if not gaps:
        M = M.copy()
        M[1], M[2] = np.inf, -np.inf
        G = (M, np.zeros_like(gapped), count, span)
    work = pair.workspace(count.shape[1], m)
    gained = 0
    for k in range(len(tau0) - 1):
        tau = tau0.copy()
        Rf, Rb = forward(M, count, span, tau), backward(M, count, span, tau)
        rf, rb = Rf[k].copy(), Rb[k + 2].copy()
        pair.pair_move(G, tau, k, rf, rb, work)
        best = _exhaustive(M, k, rf, rb, m)
        got = tau[k] + tau[k + 1]
        case = f"seed {seed} k {k} start {tau0.tolist()} got {tau.tolist()} best {best!r}"
        assert forward(M, count, span, tau)[-1, :, 0].all(), case  # feasible
        assert got <= tau0[k] + tau0[k + 1] * (1 + 1e-15), case
        assert got >= best * (1 - 1e-12), case
        if not _gapped(M, k, rf, rb, m):
            assert got <= best * (1 + 1e-12), case
        gained += got < tau0[k] + tau0[k + 1]
    assert gained or seed % 2, "the move never shortened a stopping pair"


def test_long_walk_within_half_a_percent_of_ipopt() -> None:
    """40 waypoints of bench_scale's walk: the search beyond 32 waypoints (pair
    moves, graded raise) verifies, beats stopping at every via and is within
    0.5 % of IPOPT warm-started from it (1.0025 when written)."""
    prob = request.build(PUMA, walk(PUMA, 40))
    plan = switching.plan(prob)
    assert plan.ok and verify(plan, prob).ok
    assert plan.duration < plan.info["search"]["stop_duration"]
    opt = optimal.plan(prob, warm_start=plan, time_limit=300.0)
    assert opt.ok, opt.reason
    assert plan.duration <= 1.005 * opt.duration, (plan.duration, opt.duration)
