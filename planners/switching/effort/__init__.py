"""Effort-limited switching plans: the fastest motion the arm can make, every
joint within ``effort_scaling`` x ``max_effort`` at every instant, in the
switching plan's form (constant joint accelerations per segment, waypoints met
exactly, every kinematic limit kept).

The method, in rounds (``ROUNDS``):

1. capacities (``capacity``): how fast each joint may accelerate on each
   waypoint segment, each way, within its effort — first at rest at the
   waypoints, then from the previous round's plan (its velocities, the coupling
   of the joints, the configurations it visits);
2. the free vias chosen for those capacities (the kinematic free-via search with
   the capacities as per-segment acceleration bounds);
3. every segment's shortest torque-feasible duration with the vias fixed
   (``timing.shortest``): every joint runs its gentlest profile of that duration
   (the least acceleration that arrives in time, so the least torque and
   coupling), the critical joint at its capacity; the torques of the full
   recurrence (inertia coupling, Coriolis/centrifugal, gravity) at samples of
   every constant-acceleration piece decide.

The shortest plan of the rounds is certified on ``timing.DENSE`` samples per
piece with a bound for the torque between them; a segment that fails is
lengthened until it passes. Torques come from the ``dynamics`` object
(``dynamics.fast.compiled(arm)``: the paper's recurrence compiled, its torques
and Paul's D and E). Measured against IPOPT with torque limits in
``benchmarks/bench_effort.py``; docs/effort.md explains the method.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from planners import jit
from planners.motion import Plan
from planners.problem import Problem
from planners.switching import freevia
from planners.switching.effort import capacity, straight, timing
from planners.switching.effort.timing import Dynamics
from planners.switching.freevia.search import segment_times
from planners.switching.segments import path_deviation_arrays

ROUNDS = 3
#: Free-via search levels after the first round (the capacities then change little).
LATER_LEVELS = 2
#: Rounds stop when one gains less than this (relative) on the round before (a round
#: that is longer does not stop them: its refined capacities may still lead to a
#: shorter plan; PUMA tight 5-waypoint seed 1: 6.63, 6.71, then 6.42 s).
GAIN = 2e-3
DEVIATION_SAMPLES = 16
#: The arm at rest at every via is tried when the capacities' minimum times of
#: those rest-to-rest segments sum to at most STOP_GATE times the chosen plan
#: (the stopping plans measured 0.92-1.0 of that sum; seeded moves with real
#: effort limits: 1.01-1.04, never shorter than moving through).
STOP_GATE = 1.0
#: A round's result: its evaluation, via states q, v (W, n), search facts, capacities.
Best = tuple[timing.Evaluation, np.ndarray, np.ndarray, dict[str, Any], np.ndarray]


def plan(problem: Problem, dynamics: Dynamics, *, levels: int = freevia.LEVELS,
         rounds: int | None = None) -> Plan:
    """The effort-limited switching plan (method "switching" with torque limits).
    ``info["effort"]``: the rounds' durations, the certified max |tau| / effort
    and the effort scaling; status "infeasible" (with the reason) when no segment
    timing keeps the torques within the effort."""
    start = time.perf_counter()
    lim = np.stack((problem.limits.min_position, problem.limits.max_position,
                    problem.limits.min_velocity, problem.limits.max_velocity))
    kin = freevia.kinematic_bounds(problem)
    cap = capacity.static(problem, dynamics.terms, kin)
    best: Best | None = None
    durations: list[float] = []
    guess: np.ndarray | None = None
    for r in range(ROUNDS if rounds is None else rounds):
        q, v, search = freevia.choose(problem, cap, levels=levels if r == 0 else
                                      min(levels, LATER_LEVELS))
        ev = timing.shortest(q, v, lim, cap, dynamics, problem.effort, guess)
        if ev is None:
            break
        durations.append(float(ev.T.sum()))
        if best is None or ev.T.sum() < best[0].T.sum():
            best = (ev, q, v, search, cap)
        if len(durations) > 1 and 0.0 <= durations[-2] - durations[-1] < GAIN * durations[-1]:
            break
        guess = ev.T
        d, _ = dynamics.terms(ev.xs, ev.vs)
        cap = capacity.refined(cap, kin, ev.segment, ev.qdd, d, ev.tau, problem.effort)
    if best is None:  # the vias' velocities may be what cannot be made: stop at them
        stop = _stopping(problem, dynamics, lim, q, v, search, cap, np.inf)
        if stop is None:
            return Plan.failed("switching", "infeasible", "no timing of the segments keeps "
                               "the joint torques within the effort",
                               time.perf_counter() - start)
        return _certified(problem, dynamics, lim, kin, stop, [float(stop[0].T.sum())], start)
    chosen = _certified(problem, dynamics, lim, kin, best, durations, start)
    _, q, v, search, cap = best
    stop = _stopping(problem, dynamics, lim, q, v, search, cap,
                     STOP_GATE * chosen.duration if chosen.ok else np.inf)
    if stop is not None:
        other = _certified(problem, dynamics, lim, kin, stop, durations, start)
        if other.ok and (not chosen.ok or other.duration < chosen.duration):
            return other
    return chosen


def _stopping(problem: Problem, dynamics: Dynamics, lim: np.ndarray, q: np.ndarray,
              v: np.ndarray, search: dict[str, Any], cap: np.ndarray,
              bound: float) -> Best | None:
    """The vias q with the arm at rest at each, timed, when every via velocity is
    free (or zero) and the capacities' minimum times of those rest-to-rest
    segments sum to at most ``bound`` s: straight on their lines (``straight``),
    they can beat moving through the vias where the effort is close to gravity.
    None otherwise."""
    rest = _rest(problem, v)
    if rest is None or segment_times(q, rest, lim, cap).sum() > bound:
        return None
    ev = timing.shortest(q, rest, lim, cap, dynamics, problem.effort)
    if ev is None:
        return None
    return ev, q, rest, {**search, "stops_at_vias": True}, cap


def _rest(problem: Problem, v: np.ndarray) -> np.ndarray | None:
    """Via velocities v (W, n) with the arm at rest at every via, if every via
    velocity is free or zero and some of v's are not; else None."""
    given = problem.velocities()[1:-1]
    if given.shape[0] == 0 or np.any(np.nan_to_num(given) != 0.0):
        return None
    rest = v.copy()
    rest[1:-1] = 0.0
    return None if np.array_equal(rest, v) else rest


def _certified(problem: Problem, dynamics: Dynamics, lim: np.ndarray, kin: np.ndarray,
               best: Best, durations: list[float], start: float) -> Plan:
    """The best round's plan, checked densely; a segment over its effort between
    the search's samples is lengthened (the torques scale about as 1/T²)."""
    ev, q, v, search, cap = best
    grow = np.ones(ev.T.shape[0])
    for _ in range(12):
        dense = timing.evaluate(ev.T, q, v, lim, cap, dynamics, problem.effort,
                                count=timing.DENSE, curvature=True)
        over = dense.rho > 1.0 + timing.ROUNDING
        if not over.any():
            break
        # at least the 1/T² estimate; squared each time (near gravity's limit it falls slowly)
        first = np.maximum(np.sqrt(np.where(np.isfinite(dense.rho), dense.rho, 4.0)), 1.0001)
        grow = np.where(over, np.where(grow > 1.0, np.minimum(grow * grow, 4.0), first), 1.0)
        ev = timing.evaluate(ev.T * grow, q, v, lim, cap, dynamics, problem.effort)
    else:
        return Plan.failed("switching", "infeasible", "the plan's torques exceed the effort "
                           "between samples", time.perf_counter() - start)
    st = straight.straighten(q, v, lim, kin, dynamics,
                             problem.effort, dense.T, dense.td, dense.states, dense.times,
                             dense.rho)
    # a straight segment stays on the polyline: zero duration measures it as 0
    worst, rel = path_deviation_arrays(q, v, np.where(st.straight, 0.0, dense.T), dense.prof,
                                       DEVIATION_SAMPLES)
    info: dict[str, Any] = {
        "search": search, "path_deviation": {"max": worst, "relative": rel},
        "effort": {"rounds": durations, "max_torque_ratio": float(st.rho.max()),
                   "effort_scaling": problem.effort_scaling,
                   "straight_segments": int(st.straight.sum())}}
    td, states = st.td, st.states
    return Plan.from_arrays("switching", "ok", td[0], td[1], states[0], states[1], states[2],
                            st.times, time.perf_counter() - start, "", info)


@jit.on_warm_up
def warm_up() -> None:
    """Compile (or load) the effort kernels (gentle profiles, the straight-line
    phase plane) with a tiny torque-limited rest-to-rest plan."""
    from dynamics import fast, robots
    from planners.request import build

    arm = robots.get("puma560")
    prob = build(arm, [{"q": [0.0] * arm.dof}, {"q": [0.2] * arm.dof}], torque_limits=True)
    p = plan(prob, fast.compiled(arm))
    if not p.ok:
        raise RuntimeError(f"effort warm-up plan failed: {p.reason}")
