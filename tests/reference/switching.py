"""Numpy statements of the switching planner's synchronisation (test oracles):
``follow_lead`` is the reference of ``planners.switching.synchronize.follow_lead_row``;
``synchronize`` and ``path_deviation`` call the compiled kernels on arrays and
return ``tests.reference.phase.Profile`` s."""

from __future__ import annotations

import numpy as np

from planners.problem import Limits
from planners.switching import segments
from planners.switching import synchronize as sync
from planners.switching.planner import DEVIATION_SAMPLES
from tests.reference import phase


def synchronize(q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray,
                lim: Limits) -> tuple[np.ndarray, phase.Profile]:
    """Common durations (K,) s and every joint's profile (K, n) for K segments
    between states (K, n) (compiled: ``sync.synchronize_arrays``)."""
    a, b, c, d = (np.ascontiguousarray(x, dtype=np.float64)
                  for x in np.broadcast_arrays(q0, v0, q1, v1))
    K = a.shape[0]
    tile = [np.ascontiguousarray(np.tile(x, (K, 1)), dtype=np.float64)
            for x in (lim.min_acceleration, lim.max_acceleration)]
    T, prof = sync.synchronize_arrays(a, b, c, d, np.ascontiguousarray(lim.min_velocity),
                                      np.ascontiguousarray(lim.max_velocity), *tile)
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


def segment_times(q: np.ndarray, v: np.ndarray, lim: Limits) -> np.ndarray:
    """Exact synchronized duration of every segment (K,) (closed forms)."""
    args = (q[:-1], v[:-1], q[1:], v[1:], lim.min_velocity, lim.max_velocity,
            lim.min_acceleration, lim.max_acceleration)
    return phase.common_duration(phase.min_time(*args), *phase.infeasible_interval(*args))
