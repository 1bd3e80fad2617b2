"""The phase-space switching-point planner (the paper's section III).

Per waypoint segment every joint runs one accelerate–coast–accelerate
profile (``phase.py``) and all joints take the same duration: the smallest
T that every joint can meet *exactly* (T >= each joint's minimum and outside
each joint's infeasible gap). The choice among a joint's profiles of
duration T, aiming at the straight joint-space line between the waypoints:

- if its boundary velocities are proportional to its displacement with the
  ratio of the critical (slowest) joint — rest-to-rest, say — it runs the
  critical joint's profile scaled by D_j / D_lead (reduced accelerations,
  the same switching times: exactly on the line) when that respects its
  limits (``follow_lead``);
- otherwise the profile with full-acceleration ramps whose coast velocity is
  nearest D/T (``phase.profile_from``).

``info["path_deviation"]`` measures the distance from the polyline.

Free via velocities (and free via positions) are chosen by ``freevia.py``
to minimise the total time; the plan is the union of all joints' switching
points: contiguous segments of constant acceleration.

Everything after the via choice is one compiled call
(``segments.plan_arrays``: ``sync`` for the durations and profiles, then
the segments and the path deviation); Python only wraps the arrays into
``Segment`` s. ``follow_lead`` here is the numpy reference of
``sync.follow_lead_row`` (tests compare the two).
"""

from __future__ import annotations

import math
import time

import numpy as np

from planners import freevia, jit, phase, segments, sync
from planners.plan import Plan, Segment
from planners.problem import Limits, Problem

#: Switching times closer than this (relative to the segment duration) merge.
MERGE_TOL = segments.MERGE_TOL
#: Samples per waypoint segment for ``info["path_deviation"]``.
DEVIATION_SAMPLES = 16


def _limit_arrays(lim: Limits) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(vmin, vmax, amin, amax) (n,) as contiguous float64 (what the kernels
    are compiled for; no copy when they already are)."""
    return (np.ascontiguousarray(lim.min_velocity, dtype=np.float64),
            np.ascontiguousarray(lim.max_velocity, dtype=np.float64),
            np.ascontiguousarray(lim.min_acceleration, dtype=np.float64),
            np.ascontiguousarray(lim.max_acceleration, dtype=np.float64))


def plan(problem: Problem, *, levels: int = freevia.LEVELS) -> Plan:
    """Minimum-time plan through the waypoints (method "switching").

    ``info``: ``search`` (free-via search facts: levels, sweeps, the
    stop-at-every-via duration ``stop_duration`` when there are free vias),
    ``path_deviation`` (largest joint-space distance from the polyline through
    the waypoint positions, rad or m, and relative to that segment's length),
    and a note when torque limits were requested (this method ignores them).
    ``levels``: refinement levels of the free-via search (each about a third
    of the cost; beyond 3 the grid restarts wide, which finds better vias on
    hard problems with free positions).
    A validated problem always has a plan; anything else is reported as
    status "failed" with the reason, never raised."""
    start = time.perf_counter()
    try:
        q, v, search = freevia.choose(problem, levels=levels)
        q = np.ascontiguousarray(q, dtype=np.float64)
        v = np.ascontiguousarray(v, dtype=np.float64)
        durations, td, states, times, worst, rel = segments.plan_arrays(
            q, v, *_limit_arrays(problem.limits), DEVIATION_SAMPLES)
        if not all(math.isfinite(T) for T in durations.tolist()):
            raise FloatingPointError(f"non-finite segment durations {durations.tolist()}")
    except (ArithmeticError, ValueError) as exc:
        return Plan.failed("switching", "failed", f"{type(exc).__name__}: {exc}",
                           time.perf_counter() - start)
    t, d = td.tolist()
    segs = [Segment(*row) for row in zip(t, d, *states, strict=True)]
    if not segs:  # every waypoint equal and at rest: one empty segment
        segs.append(Segment(0.0, 0.0, q[0].copy(), v[0].copy(), np.zeros(q.shape[1])))
    info: dict[str, object] = {"search": search,
                               "path_deviation": {"max": worst, "relative": rel}}
    if problem.torque_limits:
        info["note"] = "torque limits are not enforced by the switching planner"
    return Plan("switching", "ok", segs, times.tolist(), time.perf_counter() - start, "", info)


def synchronize(q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray,
                lim: Limits) -> tuple[np.ndarray, phase.Profile]:
    """Common durations (K,) s and every joint's profile (K, n) for K segments
    between states (K, n) (compiled: ``sync.synchronize_arrays``)."""
    a, b, c, d = (np.ascontiguousarray(x, dtype=np.float64)
                  for x in np.broadcast_arrays(q0, v0, q1, v1))
    T, prof = sync.synchronize_arrays(a, b, c, d, *_limit_arrays(lim))
    return T, phase.Profile(*prof)


def follow_lead(prof: phase.Profile, q0: np.ndarray, v0: np.ndarray, q1: np.ndarray,
                v1: np.ndarray, t_min: np.ndarray, lim: Limits) -> phase.Profile:
    """Where a joint's boundary velocities are proportional to its displacement
    with the same ratio as the segment's critical joint (rest-to-rest, for
    instance), give it the critical joint's profile scaled by D_j / D_lead:
    same switching times, exactly on the straight joint-space line. Only when
    the lead moves monotonically and the scaled velocity and accelerations
    respect the joint's own limits; (K, n) arrays in and out."""
    K = t_min.shape[0]
    rows = np.arange(K)
    lead = np.argmax(t_min, axis=1)
    D = q1 - q0
    d_lead = D[rows, lead]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(d_lead[:, None] != 0.0, D / d_lead[:, None], np.nan)

    def of_lead(a: np.ndarray) -> np.ndarray:
        return a[rows, lead][:, None]

    a1, a3, vc = of_lead(prof.a1), of_lead(prof.a3), of_lead(prof.vc)
    sign = np.sign(of_lead(D))
    tol = 1e-12 * np.maximum(lim.max_velocity, -lim.min_velocity)
    ok = ((np.abs(v0 - r * of_lead(v0)) <= tol) & (np.abs(v1 - r * of_lead(v1)) <= tol)
          & (sign * of_lead(v0) >= 0) & (sign * vc >= 0) & (sign * of_lead(v1) >= 0)
          & (r * vc <= lim.max_velocity) & (r * vc >= lim.min_velocity))
    for a, t in ((a1, of_lead(prof.t1)), (a3, of_lead(prof.t3))):
        ok &= (t == 0) | ((r * a <= lim.max_acceleration) & (r * a >= lim.min_acceleration))
    ok &= np.isfinite(r)

    def scaled(mine: np.ndarray, theirs: np.ndarray) -> np.ndarray:
        return np.where(ok, theirs, mine)

    return phase.Profile(scaled(prof.a1, r * a1), scaled(prof.a3, r * a3),
                         scaled(prof.vc, r * vc), scaled(prof.t1, of_lead(prof.t1)),
                         scaled(prof.t2, of_lead(prof.t2)), scaled(prof.t3, of_lead(prof.t3)))


def path_deviation(prof: phase.Profile, q: np.ndarray, v: np.ndarray, durations: np.ndarray,
                   samples: int = DEVIATION_SAMPLES) -> dict[str, float]:
    """Largest joint-space distance of the motion from the polyline through
    the waypoint positions q (W, n), sampled ``samples`` times per waypoint
    segment: ``max`` (rad or m) and ``relative`` (to the length of the
    waypoint segment where it occurs). Profiles (K, n), durations (K,) s."""
    arr = np.ascontiguousarray(np.stack([prof.a1, prof.a3, prof.vc, prof.t1, prof.t2,
                                         prof.t3]), dtype=np.float64)
    worst, rel = segments.path_deviation_arrays(
        np.ascontiguousarray(q, dtype=np.float64), np.ascontiguousarray(v, dtype=np.float64),
        np.ascontiguousarray(durations, dtype=np.float64), arr, samples)
    return {"max": worst, "relative": rel}


@jit.on_warm_up
def warm_up() -> None:
    """Compile (or load) the kernels of the 2-point path: a tiny plan through
    every public entry point."""
    from dynamics import robots
    from planners import problem as pb

    arm = robots.get("puma560")
    prob = pb.build(arm, [{"q": [0.0] * arm.dof, "qd": [0.1] * arm.dof},
                          {"q": [0.5] * arm.dof, "qd": [-0.1] * arm.dof}])
    p = plan(prob)
    q = np.stack([w.q for w in prob.waypoints])
    v = np.stack([w.qd for w in prob.waypoints])
    T, prof = synchronize(q[:-1], v[:-1], q[1:], v[1:], prob.limits)
    path_deviation(prof, q, v, T)
    if not p.ok:
        raise RuntimeError(f"switching warm-up plan failed: {p.reason}")
