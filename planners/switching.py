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

``synchronize`` builds the profiles with ``phase_scalar`` (plain floats,
bit-identical) when there are at most ``phase_scalar.SCALAR_MAX``
joint-segments, else with the array path.

Free via velocities (and free via positions) are chosen by ``freevia.py``
to minimise the total time; the plan is the union of all joints' switching
points: contiguous segments of constant acceleration.
"""

from __future__ import annotations

import time

import numpy as np

from planners import freevia, phase, phase_scalar
from planners.plan import Plan, Segment
from planners.problem import Limits, Problem

#: Switching times closer than this (relative to the segment duration) merge.
MERGE_TOL = 1e-15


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
        durations, profiles = synchronize(q[:-1], v[:-1], q[1:], v[1:], problem.limits)
        if not np.all(np.isfinite(durations)):
            raise FloatingPointError(f"non-finite segment durations {durations.tolist()}")
        segments, times = _segments(q, v, durations, profiles)
        deviation = path_deviation(profiles, q, v, durations)
    except (ArithmeticError, ValueError) as exc:
        return Plan.failed("switching", "failed", f"{type(exc).__name__}: {exc}",
                           time.perf_counter() - start)
    info: dict[str, object] = {"search": search, "path_deviation": deviation}
    if problem.torque_limits:
        info["note"] = "torque limits are not enforced by the switching planner"
    return Plan("switching", "ok", segments, times, time.perf_counter() - start, "", info)


def synchronize(q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray,
                lim: Limits) -> tuple[np.ndarray, phase.Profile]:
    """Common durations (K,) and every joint's profile (K, n) for K segments
    between states (K, n)."""
    args = (q0, v0, q1, v1, lim.min_velocity, lim.max_velocity, lim.min_acceleration,
            lim.max_acceleration)
    small = np.broadcast(q0, v0, q1, v1).size <= phase_scalar.SCALAR_MAX
    if small:  # few joints x segments: plain floats (the same values)
        t_min, gap_lo, gap_hi = phase_scalar.min_time_gap(*args)
    else:
        t_min, (gap_lo, gap_hi) = phase.min_time(*args), phase.infeasible_interval(*args)
    T = phase.common_duration(t_min, gap_lo, gap_hi)
    T_all = np.broadcast_to(T[..., None], t_min.shape)
    if small:
        prof = phase_scalar.profiles(T_all, *args)
    else:
        prof = phase.profile_from(phase.pieces(*args), T_all)
    return T, follow_lead(prof, q0, v0, q1, v1, t_min, lim)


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


def _states(prof: phase.Profile, k: int, x0: np.ndarray, v0: np.ndarray,
            tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, qd, qdd on the next piece), (S, n) each, of waypoint segment k's
    joints at local times tau (S,), integrating the profile exactly."""
    tau = tau[:, None]
    t1, t2, a1, a3, vc = prof.t1[k], prof.t2[k], prof.a1[k], prof.a3[k], prof.vc[k]
    s1 = np.minimum(tau, t1)
    s3 = np.maximum(tau - t1 - t2, 0.0)
    x = (x0 + v0 * s1 + 0.5 * a1 * s1 * s1 + vc * np.clip(tau - t1, 0.0, t2)
         + vc * s3 + 0.5 * a3 * s3 * s3)
    v = np.where(tau <= t1, v0 + a1 * s1, vc + a3 * s3)
    return x, v, np.where(tau < t1, a1, np.where(tau < t1 + t2, 0.0, a3))


def _segments(q: np.ndarray, v: np.ndarray, durations: np.ndarray,
              prof: phase.Profile) -> tuple[list[Segment], list[float]]:
    """Constant-acceleration segments at the union of the joints' switches."""
    segments: list[Segment] = []
    times = [0.0]
    t = 0.0
    for k, T in enumerate(durations.tolist()):
        switches = np.concatenate(([0.0], prof.t1[k], prof.t1[k] + prof.t2[k], [T]))
        switches = np.unique(np.clip(switches, 0.0, T))
        keep = np.diff(switches) > MERGE_TOL * max(T, 1e-300)  # drops rounding-level slivers
        starts = switches[:-1][keep]
        ends = np.append(starts[1:], T) if starts.size else starts
        x, xd, _ = _states(prof, k, q[k], v[k], starts)
        mid = (0.5 * (starts + ends))[:, None]
        acc = np.where(mid < prof.t1[k], prof.a1[k],
                       np.where(mid < prof.t1[k] + prof.t2[k], 0.0, prof.a3[k]))
        if starts.size:
            x[0], xd[0] = q[k], v[k]
        for i, (a, b) in enumerate(zip(starts.tolist(), ends.tolist(), strict=True)):
            segments.append(Segment(t + a, b - a, x[i], xd[i], acc[i]))
        t += T
        times.append(t)
    if not segments:  # every waypoint equal and at rest: one empty segment
        segments.append(Segment(0.0, 0.0, q[0].copy(), v[0].copy(), np.zeros(q.shape[1])))
    return segments, times


def path_deviation(prof: phase.Profile, q: np.ndarray, v: np.ndarray, durations: np.ndarray,
                   samples: int = 16) -> dict[str, float]:
    """Largest joint-space distance of the motion from the polyline through
    the waypoint positions q (W, n), sampled ``samples`` times per waypoint
    segment: ``max`` (rad or m) and ``relative`` (to the length of the
    waypoint segment where it occurs)."""
    worst, rel = 0.0, 0.0
    for k, T in enumerate(durations.tolist()):
        a, d = q[k], q[k + 1] - q[k]
        pts, _, _ = _states(prof, k, q[k], v[k], np.linspace(0.0, T, samples))
        length2 = float(d @ d)
        s = np.clip((pts - a) @ d / length2, 0.0, 1.0) if length2 > 0 else np.zeros(samples)
        dist = float(np.sqrt(np.max(np.sum((pts - a - s[:, None] * d) ** 2, axis=1))))
        if dist > worst:
            worst, rel = dist, dist / np.sqrt(length2) if length2 > 0 else 0.0
    return {"max": worst, "relative": float(rel)}
