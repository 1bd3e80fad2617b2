"""Choosing free via velocities and free via positions to minimise the total
time of the switching planner.

Every via gets, per joint, up to m candidate states (``freevia.grid``: the
current one, rest, the neighbours' positions, grids over the allowed
velocity window and position range); a joint whose position and velocity
are both free at a via ignores it (its edge runs to its next waypoint; its
state there is the one its own profile passes at the via's time). Every
edge gets tables of the joint's minimum time and infeasible gap from
candidate a to candidate b (``freevia.search.tables``).
In the epigraph form

    min sum_k tau_k   s.t. for every joint a chain of candidates such that
                           tau_k is feasible from a_{k-1} to a_k for all k

the joints decouple for fixed tau: reachability is a boolean forward /
backward pass over the chain, and the least tau_k with the others fixed is
exact (``freevia.search.least``). The search (``freevia.descend``):

1. start from the stop-at-every-via solution (free velocities 0, free
   positions interpolated between given ones), so the result is never worse
   than stopping;
2. Gauss–Seidel sweeps (at most ``SWEEPS``) over the tau_k, each exact
   over all candidate combinations, then pair exchanges both ways (raise tau_k by the
   ``EXCHANGE`` factors and re-minimise tau_{k+1}, and the reverse), then
   let a segment every joint's edge spans beyond collapse to 0 (two vias at
   one instant, as IPOPT does; its time to both neighbours, the others
   re-minimised), raise one tau_k by the ``RAISE`` factors and re-minimise
   all the others, and with free positions scale all but one tau_k by the
   ``LOWER`` factors and re-minimise that one first (RAISE from the level
   ``RAISE_FROM`` on, LOWER on the last level; on the first level both also
   from every joint's own fastest chain, ``SECOND_START``);
3. read one chain per joint back (nearest the straight-line velocity), take
   the exact synchronized durations (a collapsed segment lifted to
   ``freevia.readback.LIFT`` s), keep the result only if it is better,
   re-centre a finer grid (half-widths ``WIDTHS`` of the window, cycling),
   repeat ``levels`` times.

Everything after step 1 is compiled with numba (``planners.jit``). Cost per
level for 6 joints, 5 waypoints, m = 11: ~40 us of tables (K n m² closed
forms), ~100-150 us of descent. Quality against IPOPT:
``benchmarks/bench_baselines.py`` and ``tests/test_freevia.py``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from planners import jit
from planners.problem import MAX_WAYPOINTS, Limits, Problem
from planners.switching.freevia import descend

LEVELS = 3
CANDIDATES = 11
#: Grid half-widths per level, as fractions of the allowed window.
WIDTHS = (1.0, 0.25, 0.0625)
#: The kinematic plan's schedule (``switching.plan``; the effort rounds keep LEVELS
#: and WIDTHS): finer last levels, and a second cycle from the wide grid, which
#: escapes where the first settled (8 hard seeded 4-10-waypoint problems of
#: bench_scale against multi-start IPOPT: worst 1.0093 -> 1.0050, the others
#: 1.0001-1.0038; ~2-4x the cost of 3 levels). A cycle after one that gained less
#: than CYCLE_GAIN (relative) is not run.
PLAN_WIDTHS = (1.0, 0.3, 0.1, 0.03, 0.01, 0.003)
CYCLE_GAIN = 1e-7
#: The kinematic schedule by problem size: (most waypoints, levels, candidates per via
#: and joint). The cost is linear in the waypoints, the levels and candidates²
#: (Puma 560 walks, load 4: 100 waypoints 6 levels of 9: 117 ms, 12 levels: 231 ms).
#: 9 candidates beat 11 on the 48 problems of bench_scale (worst 1.00499 -> 1.00346
#: against IPOPT). Beyond 32 waypoints the moves are the cheaper ones of
#: MOVES_SCHEDULE, and the count is even: with an odd one the middle grid point is
#: the current state again (candidate 0); 8 candidates gave shorter plans than 9 on
#: 100-waypoint walks (5 seeds, -0.2 % mean) in 0.75x the time, and at 1000
#: waypoints 5 levels of 8 are 0.6 % shorter than 4 of 7 of the full moves at ~0.75x
#: their time. Up to 32 waypoints 6 levels (one cycle of PLAN_WIDTHS) rather than 12:
#: on the 48 problems of bench_scale's free-via set (4-10 waypoints, 4 arms) median
#: 7.55 -> 3.91 ms, durations +0.003 % in the median, +0.054 % at worst, never
#: shorter (4 levels: 2.82 ms, +0.11 % at worst; 3 of 8: 1.94 ms, +0.33 %).
PLAN_SCHEDULE = ((32, 6, 9), (MAX_WAYPOINTS, 5, 8))


def plan_schedule(waypoints: int) -> tuple[int, int]:
    """(levels, candidates) of the kinematic schedule for this many waypoints."""
    row = next((r for r in PLAN_SCHEDULE if waypoints <= r[0]), PLAN_SCHEDULE[-1])
    return row[1], row[2]


SWEEPS = 4
#: The search's moves by problem size (every caller of :func:`choose`): (most
#: waypoints, Gauss–Seidel sweeps per descent, whether the sweeps make the pair
#: exchanges (factors EXCHANGE), the RAISE window in segments either side, graded
#: RAISE trials: 0 = every RAISE factor on every raising level, g = the g factors the
#: level's grid width calls for, ``descend.graded_factors``). Every sweep also makes
#: the exact pair move (``freevia.pair``). On Puma 560 walks of 100 waypoints the
#: third and fourth sweeps never gained, 77 % of the raise trials kept nothing and
#: the kept ones changed tau within 2 segments of k; the pair move does what the
#: exchanges and most raises did, at the optimum over all trial factors: one sweep
#: without exchanges, window 2 and one graded factor take ~0.3x the time of the full
#: moves (with 8 candidates, below), durations 0.1-0.5 % shorter (5 seeds). Up to 32
#: waypoints the full moves stay, the pair move added (it finds a fast via next to
#: a limit that a single duration change cannot reach: tests/test_search_fast_vias).
MOVES_SCHEDULE = ((32, SWEEPS, True, 4, 0), (MAX_WAYPOINTS, 1, False, 2, 1))


def moves_schedule(waypoints: int) -> tuple[int, bool, int, int]:
    """(sweeps, pair exchanges, raise window, graded raise trials) for this many
    waypoints."""
    row = next((r for r in MOVES_SCHEDULE if waypoints <= r[0]), MOVES_SCHEDULE[-1])
    return row[1], row[2], row[3], row[4]


#: Factors for raising one tau_k and re-minimising all the others (the last move).
RAISE = (1.02, 1.05, 1.1, 1.25, 1.5)
#: The first level (0-based) that makes the RAISE move.
RAISE_FROM = 1
#: RAISE only on this many last levels of each cycle of widths (it is the costliest
#: move: ~60 % of a level).
RAISE_LAST = 1 << 30
#: Also descend from every joint's own fastest chain (``shortest_start``) on the
#: first level, keep the better; None: only when a via position is free (where
#: it matters: tiny problems, worst +25 % -> +6 % against the grid optimum;
#: bench_baselines free-position seed 5, +3.3 % -> +0.07 % against IPOPT;
#: ~+0.25 ms for 6 joints, 5 waypoints).
SECOND_START: bool | None = None
#: Factors for scaling every tau but one, re-minimising that one first, then all
#: (``local.lower_one``; on the last level of each cycle of widths and the second
#: start).
LOWER = (1.02, 1.05, 1.1, 1.25, 1.5)
#: Make the LOWER move: None: only when a via position is free (bench_baselines
#: free-position seed 3: +10.2 % -> +0.5 % against IPOPT; 12 free-position
#: problems 0.69 -> 1.1 ms; on every level from RAISE_FROM: 1.26 ms, no better
#: on 200 random ones).
LOWER_MOVE: bool | None = None
#: Trial factors for tau_k in the pair exchange.
EXCHANGE = (1.02, 1.05, 1.1)


def kinematic_bounds(problem: Problem) -> np.ndarray:
    """The acceleration bounds (2, K, n) of every segment from the problem's limits."""
    K = len(problem.waypoints) - 1
    lim = problem.limits
    return np.ascontiguousarray(np.stack((np.tile(lim.min_acceleration, (K, 1)),
                                          np.tile(lim.max_acceleration, (K, 1)))))


def choose(problem: Problem, acc: np.ndarray, levels: int = LEVELS,
           m: int = CANDIDATES, deadline: float = math.inf,
           widths: tuple[float, ...] = WIDTHS) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """Waypoint positions and velocities (W, n), free components chosen under the
    acceleration bounds ``acc`` (2, K, n) of every segment (min, max), and facts
    about the search: levels, sweeps, free_velocities, free_positions, and with free
    components stop_duration (s, stopping at every via with the start positions),
    duration (s, the result), levels_run and late (the search stopped at ``deadline``, a
    ``time.perf_counter()`` time, with the best states found by then)."""
    lim = problem.limits
    q = np.stack([w.q for w in problem.waypoints])
    v = np.stack([w.qd for w in problem.waypoints])
    free_q, free_v = np.isnan(q), np.isnan(v)
    q = _initial_positions(q, v, free_q, lim, acc)
    v = np.where(free_v, 0.0, v)
    info: dict[str, Any] = {"levels": 0, "sweeps": 0, "free_velocities": int(free_v.sum()),
                            "free_positions": int(free_q.sum())}
    if not np.any(free_v | free_q):
        return q, v, info
    m = max(int(m), 3)  # current, rest / neighbours, one grid point at least
    second = bool(np.any(free_q)) if SECOND_START is None else SECOND_START
    lower = bool(np.any(free_q)) if LOWER_MOVE is None else LOWER_MOVE
    bounds = np.stack((lim.min_position, lim.max_position, lim.min_velocity,
                       lim.max_velocity))
    sweeps, exchanges, window, graded = moves_schedule(q.shape[0])
    search = descend.Search(levels, m, np.array(widths),
                            np.array(EXCHANGE if exchanges else (), dtype=float), sweeps,
                            np.array(RAISE), RAISE_FROM, second,
                            np.array(LOWER if lower else (), dtype=float), float(deadline),
                            CYCLE_GAIN, RAISE_LAST, window, graded, True)
    q, v, seg, sweeps, stop, late, run = descend.run_levels(
        q, v, free_q, free_v, bounds, np.ascontiguousarray(acc, dtype=float), search)
    info.update(levels=levels, levels_run=int(run), sweeps=int(sweeps),
                stop_duration=float(stop), duration=float(seg.sum()), late=bool(late))
    return q, v, info


def _initial_positions(q: np.ndarray, v: np.ndarray, free_q: np.ndarray, lim: Limits,
                       acc: np.ndarray) -> np.ndarray:
    """Free positions: linear in the waypoint index between given ones, then
    moved into the range where the given velocity (if any) can be braked (with
    the outgoing segment's accelerations)."""
    if not free_q.any():
        return q
    q = q.copy()
    idx = np.arange(q.shape[0])
    for j in np.flatnonzero(free_q.any(axis=0)):
        known = ~free_q[:, j]
        q[~known, j] = np.interp(idx[~known], idx[known], q[known, j])
    vv = np.where(np.isnan(v), 0.0, v)
    out = np.minimum(np.arange(q.shape[0]), acc.shape[1] - 1)  # each waypoint's outgoing
    lo = lim.min_position + vv * vv / (2.0 * acc[1, out])
    hi = lim.max_position + vv * vv / (2.0 * acc[0, out])
    return np.where(free_q, np.clip(q, lo, np.maximum(lo, hi)), q)


@jit.on_warm_up
def warm_up() -> None:
    """Compile (or load) the search with a tiny plan: two joints, free via
    velocity and position."""
    from dynamics import robots
    from planners.request import build

    waypoints: list[dict[str, Any]] = [{"q": [0.0] * 6}, {"q": [0.3, None, 0.1, 0.0, 0.2, None]},
                                       {"q": [0.5, 0.2, -0.3, 0.1, 0.0, 0.4]}]
    prob = build(robots.get("puma560"), waypoints)
    choose(prob, kinematic_bounds(prob))
