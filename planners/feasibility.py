"""The proof that a request is infeasible: every waypoint segment whose ends a
joint fully gives (position and velocity at both) checked exactly, inside the
position, velocity and acceleration limits.

A joint's motion on a segment can leave its position limits only where it
turns back (``planners.switching.box``): in the first ramp, at x0 + v0²/(2|amin|)
(v0 > 0; the least overshoot of any motion from v0) or in the last, coming from
x1 + v1²/(2|amin|) (v1 < 0; the least of any motion arriving with v1), and
mirrored with amax. A turn point beyond a limit forbids turning there; then:

- both directions forbidden: no motion (``InfeasibleProblem`` states both turn
  points and the limits);
- one direction forbidden and the displacement shorter than the straight ramp
  from v0 to v1 (the least displacement of a motion that does not turn back):
  no motion (the ramp's length and the displacement stated);
- every joint feasible alone, but no common duration: one joint cannot take
  longer than t_max without turning back, another needs more (both stated).

Anything else has a plan: the switching planner's profiles are exactly these.
Units: SI, as the limits.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from dynamics.errors import InfeasibleProblem
from planners.problem import Limits, Waypoint

#: Slack before a turn point counts as beyond a limit, relative to the position
#: range (at least 1): ``planners.switching.box.TURN_TOL``, the same test.
TURN_TOL = 1e-12


def _slack(lim: Limits) -> np.ndarray:
    return TURN_TOL * np.maximum(1.0, np.abs(lim.min_position) + np.abs(lim.max_position))


def _turn_reasons(x0: float, v0: float, x1: float, v1: float, j: int,
                  lim: Limits) -> tuple[list[tuple[int, str]], list[tuple[int, str]]]:
    """Why joint j may not turn back upward / downward: (0 = the segment's start,
    1 = its end, the reason) each; empty lists: it may."""
    tol = _slack(lim)[j]
    pmin, pmax = lim.min_position[j] - tol, lim.max_position[j] + tol
    amin, amax = lim.min_acceleration[j], lim.max_acceleration[j]
    up: list[tuple[int, str]] = []
    down: list[tuple[int, str]] = []
    if v0 > 0 and x0 - 0.5 * v0 * v0 / amin > pmax:
        up.append((0, f"braking from {v0:.9g} at {x0:.9g} takes {-0.5 * v0 * v0 / amin:.9g} "
                      f"(at {amin:.9g}) but max_position {pmax:.9g} is {pmax - x0:.9g} away"))
    if v1 > 0 and x1 - 0.5 * v1 * v1 / amax < pmin:
        up.append((1, f"arriving with {v1:.9g} at {x1:.9g} after turning needs "
                      f"{0.5 * v1 * v1 / amax:.9g} below it (at {amax:.9g}) but min_position "
                      f"{pmin:.9g} is {x1 - pmin:.9g} away"))
    if v0 < 0 and x0 - 0.5 * v0 * v0 / amax < pmin:
        down.append((0, f"braking from {v0:.9g} at {x0:.9g} takes {0.5 * v0 * v0 / amax:.9g} "
                        f"(at {amax:.9g}) but min_position {pmin:.9g} is {x0 - pmin:.9g} "
                        f"away"))
    if v1 < 0 and x1 - 0.5 * v1 * v1 / amin > pmax:
        down.append((1, f"arriving with {v1:.9g} at {x1:.9g} after turning needs "
                        f"{-0.5 * v1 * v1 / amin:.9g} above it (at {amin:.9g}) but "
                        f"max_position {pmax:.9g} is {pmax - x1:.9g} away"))
    return up, down


def _ramp(v0: float, v1: float, j: int, lim: Limits) -> float:
    """Displacement of the straight full-acceleration ramp from v0 to v1."""
    a = lim.max_acceleration[j] if v1 > v0 else lim.min_acceleration[j]
    return float(0.5 * (v1 * v1 - v0 * v0) / a) + 0.0  # + 0.0: no -0


def _joint_error(k: int, j: int, q: np.ndarray, v: np.ndarray, lim: Limits
                 ) -> InfeasibleProblem:
    """The proof for joint j on segment k, which has no motion inside the limits."""
    x0, v0, x1, v1 = (float(q[k, j]), float(v[k, j]), float(q[k + 1, j]),
                      float(v[k + 1, j]))
    up, down = _turn_reasons(x0, v0, x1, v1, j, lim)
    first = (up or down or [(1, "")])[0][0]
    i = k + first
    where = f"waypoints {k} -> {k + 1} joint {j}"
    facts: dict[str, Any] = dict(waypoint=i, joint=j, segment=k, position=float(q[i, j]),
                                 value=float(v[i, j]))
    pointer = f"/waypoints/{i}/qd/{j}"
    if up and down:
        return InfeasibleProblem(
            f"{where}: no motion stays within the position limits: it cannot turn back "
            f"upward ({'; '.join(r for _, r in up)}) nor downward "
            f"({'; '.join(r for _, r in down)})", pointer=pointer, **facts)
    ramp = _ramp(v0, v1, j, lim)
    side, why = ("upward", up) if up else ("downward", down)
    return InfeasibleProblem(
        f"{where}: it cannot turn back {side} ({'; '.join(r for _, r in why)}), and "
        f"without turning back it cannot go from velocity {v0:.9g} to {v1:.9g}: that takes "
        f"a displacement of at least {ramp:.9g} (the straight ramp), the segment has "
        f"{x1 - x0:.9g}", pointer=pointer, displacement=x1 - x0, least_displacement=ramp,
        **facts)


def _sync_error(k: int, sets: np.ndarray, given: np.ndarray) -> InfeasibleProblem:
    t_min, lo, hi = sets[0, k], sets[1, k], sets[2, k]
    bounded = given & np.isinf(hi)
    short = int(np.flatnonzero(bounded)[np.argmin(lo[bounded])]) if bounded.any() else -1
    slow = int(np.flatnonzero(given)[np.nanargmax(t_min[given])])
    if short >= 0 and t_min[slow] > lo[short]:
        return InfeasibleProblem(
            f"waypoints {k} -> {k + 1}: joint {short} cannot take longer than "
            f"{lo[short]:.9g} s without turning back past a position limit, and joint {slow} "
            f"needs at least {t_min[slow]:.9g} s", pointer=f"/waypoints/{k + 1}",
            waypoint=k + 1, segment=k, joint=short, longest=float(lo[short]),
            other_joint=slow, shortest=float(t_min[slow]))
    sets_text = ", ".join(
        f"joint {j}: [{t_min[j]:.9g}, {lo[j]:.9g}] and [{hi[j]:.9g}, inf)" if hi[j] > lo[j]
        else f"joint {j}: [{t_min[j]:.9g}, inf)" for j in np.flatnonzero(given))
    return InfeasibleProblem(f"waypoints {k} -> {k + 1}: no duration is feasible for every "
                             f"joint ({sets_text} s)", pointer=f"/waypoints/{k + 1}",
                             waypoint=k + 1, segment=k)


def _first_after(idx: np.ndarray, i: int) -> int:
    pos = int(np.searchsorted(idx, i, side="right"))
    return int(idx[pos]) if pos < idx.size else -1


def _last_before(idx: np.ndarray, i: int) -> int:
    pos = int(np.searchsorted(idx, i, side="left"))
    return int(idx[pos - 1]) if pos > 0 else -1


def _chain_violations(x: np.ndarray, v: np.ndarray, sign: float
                      ) -> tuple[np.ndarray, np.ndarray]:
    """For one joint (W,) and a direction: the waypoints that break a motion in
    that direction (velocity given and not of that sign, or a given position not
    beyond the previous given one), looking forward and looking backward."""
    given = np.flatnonzero(~np.isnan(x))
    back = ~(sign * np.nan_to_num(v, nan=1.0 * sign) > 0)
    fwd = back.copy()
    steps = sign * np.diff(x[given]) <= 0  # given[s + 1] not beyond given[s]
    fwd[given[1:][steps]] = True
    back[given[:-1][steps]] = True
    return np.flatnonzero(fwd), np.flatnonzero(back)


def _check_chain(q: np.ndarray, v: np.ndarray, lim: Limits) -> None:
    """A velocity that can neither be braked before a position limit (looking
    forward) nor have been reached since a turn (looking backward) pins the joint
    to one direction until the goal (or since the start): a later (earlier)
    waypoint that breaks that direction is a proof of infeasibility."""
    amin, amax = lim.min_acceleration, lim.max_acceleration
    pmin, pmax = lim.min_position - _slack(lim), lim.max_position + _slack(lim)
    with np.errstate(invalid="ignore"):
        fwd = {1.0: (v > 0) & (q - 0.5 * v * v / amin > pmax),
               -1.0: (v < 0) & (q - 0.5 * v * v / amax < pmin)}
        bwd = {1.0: (v > 0) & (q - 0.5 * v * v / amax < pmin),
               -1.0: (v < 0) & (q - 0.5 * v * v / amin > pmax)}
    for sign in (1.0, -1.0):
        for i, j in zip(*np.nonzero(fwd[sign] | bwd[sign]), strict=True):
            after, before = _chain_violations(q[:, j], v[:, j], sign)
            m = _first_after(after, i) if fwd[sign][i, j] else -1
            m2 = _last_before(before, i) if bwd[sign][i, j] else -1
            if m >= 0 or m2 >= 0:
                raise _chain_error(int(i), int(j), m if m >= 0 else m2, m >= 0, sign, q, v,
                                   lim)


def _chain_error(i: int, j: int, m: int, forward: bool, sign: float, q: np.ndarray,
                 v: np.ndarray, lim: Limits) -> InfeasibleProblem:
    """The proof that joint j, pinned to one direction at waypoint i, meets a
    waypoint m that breaks it."""
    x, vel = float(q[i, j]), float(v[i, j])
    up, down = _turn_reasons(x, vel, x, vel, j, lim)
    reasons = [r for w, r in (up if sign > 0 else down) if (w == 0) == forward]
    direction = "up" if sign > 0 else "down"
    what = ("it can never stop or turn back" if forward else
            "it cannot have turned since the start")
    return InfeasibleProblem(
        f"waypoint {i} joint {j}: {reasons[0]}: {what}, so it moves {direction} at every "
        f"instant {'after' if forward else 'before'} waypoint {i}; waypoint {m} (position "
        f"{q[m, j]:.9g}, velocity {v[m, j]:.9g}) breaks that", pointer=f"/waypoints/{i}/qd/{j}",
        waypoint=i, joint=j, value=vel, position=x, other_waypoint=m)


def check_segments(wps: list[Waypoint], lim: Limits) -> None:
    """Raise InfeasibleProblem (with its proof) for the first waypoint segment on
    which the joints given at both ends have no common motion inside the limits."""
    from planners.switching import box
    from planners.switching.synchronize import common_duration

    if len(wps) < 2:
        return
    q = np.ascontiguousarray([w.q for w in wps], dtype=float)
    v = np.ascontiguousarray([w.qd for w in wps], dtype=float)
    f = np.ascontiguousarray
    sets, _ = box.segment_sets(q, v, f(lim.min_position), f(lim.max_position),
                                   f(lim.min_velocity), f(lim.max_velocity),
                                   f(lim.min_acceleration), f(lim.max_acceleration))
    if np.isnan(q).any() or np.isnan(v).any():  # else the segments below decide exactly
        _check_chain(q, v, lim)
    given = ~np.isnan(sets[0])
    bad = given & np.isinf(sets[0])
    for k in range(sets.shape[1]):
        if bad[k].any():
            j = int(np.flatnonzero(bad[k])[0])
            raise _joint_error(k, j, q, v, lim)
        g = given[k]
        if g.any() and np.isinf(sets[2, k, g]).any():
            T = common_duration(f(sets[0, k, g]), f(sets[1, k, g]), f(sets[2, k, g]))
            if not math.isfinite(T):
                raise _sync_error(k, sets, g)
