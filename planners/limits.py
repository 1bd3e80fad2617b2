"""The limits in force for a request, and the waypoints checked against them.

A robot's position, velocity and effort limits are its hardware's (hard): a
request may tighten them, never widen them (``LimitsExceedRobot``, code
``limits_exceed_robot``). Acceleration limits are planning parameters (URDF
carries none): a request may set them freely. Velocity and acceleration
scaling (0, 1] apply after the overrides.

A waypoint is checked for its positions and velocities against the limits.
A given velocity at a free via position must be brakable both ways somewhere
inside the position limits (``problem.velocity_window``: the planner places
free positions there). All waypoints are checked in one pass of array
operations; the first bad one is then checked alone for its exact error, the
first bad joint (its position before its velocity) reported. Then every
segment a joint fully gives is checked exactly (``planners.feasibility``): a
request is infeasible only with a proof, stated in the error with its numbers.

Units: SI; arrays (n,) per joint.
"""

from __future__ import annotations

import numpy as np

from dynamics.errors import InfeasibleProblem, InvalidRequest, LimitsExceedRobot
from dynamics.model import Arm
from planners import feasibility
from planners.problem import LIMIT_KIND, LIMIT_RANGES, Limits, Problem, Waypoint, velocity_window

#: Relative slack for limit checks on user input (rounding of JSON numbers).
INPUT_TOL = 1e-12


def _first(bad: np.ndarray) -> int:
    return int(np.flatnonzero(bad)[0])


def _check_lengths(given: dict[str, np.ndarray], n: int) -> None:
    for key, v in given.items():
        if v.shape != (n,):
            raise InvalidRequest(f"/limits/{key} must have {n} components, got {len(v)}",
                                 pointer=f"/limits/{key}", expected=n, got=len(v))


def _check_hard(arm: Arm, given: dict[str, np.ndarray]) -> None:
    """Every given limit the arm's joints call hard (``JointLimits.hard()``:
    position unless continuous, velocity, effort) within the robot's (INPUT_TOL
    relative slack)."""
    robot = {"min_position": arm.min_position, "max_position": arm.max_position,
             "min_velocity": -arm.max_velocity, "max_velocity": arm.max_velocity,
             "max_effort": arm.max_effort}
    hard = [j.limits.hard() for j in arm.joints]
    for key, have in robot.items():
        if key not in given:
            continue
        want = given[key]
        slack = INPUT_TOL * np.maximum(1.0, np.abs(have))
        wider = want < have - slack if key.startswith("min") else want > have + slack
        wider &= np.array([h[LIMIT_KIND[key]] for h in hard])
        if wider.any():
            j = _first(wider)
            raise LimitsExceedRobot(
                f"{key}[{j}] = {want[j]} is wider than {arm.name}'s {key}[{j}] = {have[j]}: "
                f"a request may tighten the robot's position, velocity and effort limits, "
                f"never exceed them", pointer=f"/limits/{key}/{j}", joint=j, field=key,
                value=float(want[j]), limit=float(have[j]))


def _check_signs(out: dict[str, np.ndarray]) -> None:
    for key, sign in (("max_velocity", 1), ("min_velocity", -1), ("max_acceleration", 1),
                      ("min_acceleration", -1)):
        bad = ~(sign * out[key] > 0)
        if bad.any():
            j = _first(bad)
            raise InvalidRequest(f"{key}[{j}] = {out[key][j]} must be "
                                 f"{'positive' if sign > 0 else 'negative'}",
                                 pointer=f"/limits/{key}/{j}", joint=j,
                                 value=float(out[key][j]), limit=0.0)
    bad = ~(out["min_position"] <= out["max_position"])
    if bad.any():
        j = _first(bad)
        raise InvalidRequest(f"min_position[{j}] > max_position[{j}]",
                             pointer=f"/limits/min_position/{j}", joint=j,
                             value=float(out["min_position"][j]),
                             limit=float(out["max_position"][j]))
    effort = out["max_effort"]
    bad = ~((effort > 0) & np.isfinite(effort))
    if bad.any():
        j = _first(bad)
        raise InvalidRequest(f"max_effort[{j}] = {effort[j]} must be positive and finite",
                             pointer=f"/limits/max_effort/{j}", joint=j,
                             value=float(effort[j]), limit=0.0)


def resolve_limits(arm: Arm, given: dict[str, np.ndarray], velocity_scaling: float = 1.0,
                   acceleration_scaling: float = 1.0, torque_limits: bool = False) -> Limits:
    """The arm's limits overridden by ``given`` (arrays (n,) by LIMIT_KEYS name;
    min_* default to -max_*), then velocity/acceleration scaled. Under
    ``torque_limits`` the acceleration limits not given default to
    ``recurrence.peak_acceleration`` (the effort binds, not a nominal box). Raises
    InvalidRequest or LimitsExceedRobot (a hard limit wider than the robot's)."""
    _check_lengths(given, arm.dof)
    vmax = given.get("max_velocity", arm.max_velocity)
    nominal = arm.max_acceleration
    if torque_limits:
        from dynamics import recurrence

        nominal = np.maximum(nominal, recurrence.peak_acceleration(arm))
    amax = given.get("max_acceleration", nominal)
    out = {"min_position": given.get("min_position", arm.min_position),
           "max_position": given.get("max_position", arm.max_position),
           "max_velocity": vmax, "min_velocity": given.get("min_velocity", -vmax),
           "max_acceleration": amax, "min_acceleration": given.get("min_acceleration", -amax),
           "max_effort": given.get("max_effort", arm.max_effort)}
    _check_signs(out)
    _check_hard(arm, given)
    vs, acs = velocity_scaling, acceleration_scaling
    return Limits(out["min_position"], out["max_position"], out["min_velocity"] * vs,
                  out["max_velocity"] * vs, out["min_acceleration"] * acs,
                  out["max_acceleration"] * acs, out["max_effort"])


#: The scaling option that shrinks each kind of limit.
SCALING = {"velocity": "velocity_scaling", "acceleration": "acceleration_scaling",
           "effort": "effort_scaling"}


def check_plausible(problem: Problem, given: set[str]) -> None:
    """The limits in force (the request's, else the robot's scaled) within
    ``LIMIT_RANGES`` (the effort only under torque limits; a given limit also
    below the largest magnitude): raises InvalidRequest at the request's limit,
    or at the scaling option that made the robot's limit that small, with the
    value and the bound. ``given``: the limit names the request set."""
    # the request's own limits first: a min_velocity derived from a given max_velocity
    # is reported at the max_velocity the request gave
    for key, kind in sorted(LIMIT_KIND.items(), key=lambda kv: kv[0] not in given):
        least, largest = LIMIT_RANGES[kind]
        values = np.abs(getattr(problem.limits, key))
        if key in given and (values > largest).any():
            j = _first(values > largest)
            raise InvalidRequest(f"joint {j}: {key} {values[j]:.3g} is beyond the largest "
                                 f"plausible magnitude {largest:g} (SI)",
                                 pointer=f"/limits/{key}/{j}", joint=j,
                                 value=float(values[j]), limit=largest)
        if kind == "position" or (kind == "effort" and not problem.torque_limits):
            continue
        if kind == "effort":
            values = values * problem.effort_scaling
        if (values < least).any():
            j = _first(values < least)
            where = f"/limits/{key}/{j}" if key in given else f"/options/{SCALING[kind]}"
            raise InvalidRequest(
                f"joint {j}: the {key.replace('_', ' ')} in force, {values[j]:.3g}, is below "
                f"the least plausible magnitude {least:g} (SI)", pointer=where, joint=j,
                value=float(values[j]), limit=least)


def check_effort(problem: Problem, given: bool) -> None:
    """For a torque-limited problem: every joint has an effort limit (the robot's,
    or ``given`` in the request), and gravity alone does not exceed the allowed
    effort at any waypoint whose position is fully given (InfeasibleProblem naming
    the waypoint, the joint, the gravity torque and the limit)."""
    from dynamics import recurrence

    arm = problem.arm
    unknown = [j for j, jt in enumerate(arm.joints) if not jt.limits.effort_known]
    if unknown and not given:
        raise InvalidRequest(f"torque_limits needs effort limits, and {arm.name} has none for "
                             f"joints {unknown}: give limits.max_effort",
                             pointer="/limits/max_effort", joints=unknown)
    q = problem.positions()
    full = np.flatnonzero(~np.isnan(q).any(axis=1))
    if not full.size:
        return
    zero = np.zeros((full.size, arm.dof))
    g = np.asarray(recurrence.torques(arm, q[full], zero, zero))
    over = np.abs(g) > problem.effort
    if over.any():
        r, j = (int(x) for x in np.argwhere(over)[0])
        i = int(full[r])
        raise InfeasibleProblem(
            f"waypoint {i} joint {j}: gravity alone needs {g[r, j]:.6g} there, beyond the "
            f"allowed effort {problem.effort[j]:.6g} (effort_scaling x max_effort): no "
            f"torque-limited plan can hold that pose", pointer=f"/waypoints/{i}", waypoint=i,
            joint=j, gravity=float(g[r, j]), limit=float(problem.effort[j]))


def _clip(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    return np.minimum(np.maximum(x, lo), hi)


def _braking_position(x: np.ndarray, lim: Limits) -> np.ndarray:
    """x clipped to the position limits; a free position becomes the best one for
    braking a given velocity (where the braking windows are widest)."""
    x = _clip(x, lim.min_position, lim.max_position)
    b, a = -lim.min_acceleration, lim.max_acceleration
    return np.where(np.isnan(x), (b * lim.max_position + a * lim.min_position) / (a + b), x)


def _outside(q: np.ndarray, qd: np.ndarray, lim: Limits) -> tuple[np.ndarray, np.ndarray]:
    """(position outside its limits, velocity outside its limits), NaN = free = inside."""
    span = np.maximum(1.0, np.abs(lim.max_position) + np.abs(lim.min_position))
    pos = ~np.isnan(q) & ~((lim.min_position - INPUT_TOL * span <= q)
                           & (q <= lim.max_position + INPUT_TOL * span))
    vel = ~np.isnan(qd) & ~((lim.min_velocity * (1 + INPUT_TOL) <= qd)
                            & (qd <= lim.max_velocity * (1 + INPUT_TOL)))
    return pos, vel


def _check_one(wp: Waypoint, lim: Limits, i: int) -> None:
    """One waypoint's position and velocity limits and braking (raises its error)."""
    where = f"/waypoints/{i}"
    q, qd = wp.q, wp.qd
    pos_bad, vel_bad = _outside(q, qd, lim)
    if pos_bad.any() or vel_bad.any():
        j = int(np.argmax(pos_bad | vel_bad))
        x, v = q[j], qd[j]
        if pos_bad[j]:
            limit = lim.min_position[j] if x < lim.min_position[j] else lim.max_position[j]
            raise InvalidRequest(f"waypoint {i} joint {j}: position {x} is outside the limits "
                                 f"[{lim.min_position[j]}, {lim.max_position[j]}]",
                                 pointer=f"{where}/q/{j}", waypoint=i, joint=j, value=float(x),
                                 limit=float(limit))
        limit = lim.min_velocity[j] if v < 0 else lim.max_velocity[j]
        raise InvalidRequest(f"waypoint {i} joint {j}: velocity {v} is outside the limits "
                             f"[{lim.min_velocity[j]}, {lim.max_velocity[j]}]",
                             pointer=f"{where}/qd/{j}", waypoint=i, joint=j, value=float(v),
                             limit=float(limit))
    x = _braking_position(q, lim)
    lo, hi = velocity_window(x, lim, forward=True, backward=i > 0)
    outside = (qd < lo * (1 + INPUT_TOL)) | (qd > hi * (1 + INPUT_TOL))
    for jj in np.flatnonzero(outside & np.isnan(q)):
        j = int(jj)
        v = float(qd[j])
        raise InfeasibleProblem(
            f"waypoint {i} joint {j}: velocity {v} with a free position cannot be braked "
            f"both ways within the position limits [{lim.min_position[j]}, "
            f"{lim.max_position[j]}] under accelerations [{lim.min_acceleration[j]}, "
            f"{lim.max_acceleration[j]}] at any position (at the best one, {x[j]}: "
            f"[{lo[j]}, {hi[j]}])", pointer=f"{where}/qd/{j}", waypoint=i, joint=j,
            value=v, limit=float(lo[j] if v < 0 else hi[j]), position=float(x[j]))


def check_waypoints(wps: list[Waypoint], lim: Limits) -> None:
    """Raise the error of the first waypoint that breaks a limit (all waypoints
    tested at once, that one then alone for its exact error), then of the first
    segment without a motion inside the limits (``feasibility.check_segments``)."""
    q = np.array([w.q for w in wps])
    qd = np.array([w.qd for w in wps])
    pos, vel = _outside(q, qd, lim)
    bad = pos | vel
    free_q = np.isnan(q)
    if free_q.any():  # a given velocity at a free position: brakable somewhere
        lo, hi = velocity_window(_braking_position(q, lim), lim, forward=True, backward=True)
        bad |= ((qd < lo * (1 + INPUT_TOL)) | (qd > hi * (1 + INPUT_TOL))) & free_q
    rows = np.flatnonzero(bad.any(axis=1))
    if rows.size:
        i = int(rows[0])
        _check_one(wps[i], lim, i)  # raises that waypoint's error
        raise InvalidRequest(f"waypoint {i} breaks a limit", pointer=f"/waypoints/{i}",
                             waypoint=i)
    feasibility.check_segments(wps, lim)
