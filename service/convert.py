"""The validated HTTP plan request as the library's typed request: waypoint and
limit specs and PlanOptions (no second walk over dicts: pydantic has checked
types, shapes and ranges; the library checks what needs the robot: lengths,
limits, IK, braking)."""

from __future__ import annotations

import numpy as np

from dynamics.errors import InvalidRequest
from dynamics.ik_branch import Branch
from dynamics.model import Arm
from planners.problem import LIMIT_KIND, LIMIT_RANGES, Payload, PlanOptions, Problem
from planners.request import HandSpec, LimitSpec, WaypointSpec, build
from service import schemas


def _array(values: list[float | None] | list[float] | None) -> np.ndarray | None:
    return None if values is None else np.array(values, dtype=float)  # None -> NaN: free


def waypoint(wp: schemas.WaypointIn) -> WaypointSpec:
    hand, branch = wp.hand, wp.branch
    return WaypointSpec(_array(wp.q), _array(wp.qd), None if hand is None else HandSpec(
        np.array(hand.position, dtype=float), np.array(hand.angles, dtype=float)),
        None if branch is None else Branch(branch.arm, branch.elbow, branch.wrist),
        _array(wp.near))


def hand_waypoints(body: schemas.PlanRequest) -> frozenset[int]:
    """The indices of the request's waypoints given in hand coordinates."""
    return frozenset(i for i, w in enumerate(body.waypoints) if w.hand is not None)


def limits(lim: schemas.LimitsIn | None) -> LimitSpec:
    if lim is None:
        return LimitSpec()
    return LimitSpec(**{k: _array(v) for k, v in lim.model_dump(exclude_none=True).items()})


def options(opts: schemas.PlanOptions) -> PlanOptions:
    values = opts.model_dump(exclude={"payload", "typical"})  # typical: the service's
    p = opts.payload
    payload = None if p is None else Payload(p.mass, tuple(p.com), tuple(p.inertia))
    return PlanOptions(**values, payload=payload)


#: The scaling option that shrinks each kind of limit.
SCALING = {"velocity": "velocity_scaling", "acceleration": "acceleration_scaling",
           "effort": "effort_scaling"}


def plausible_limits(prob: Problem, body: schemas.PlanRequest) -> None:
    """The limits in force (the request's, else the robot's scaled) are no smaller
    than ``LIMIT_RANGES``' least magnitudes (the effort only under torque limits);
    raises InvalidRequest at the request's limit, or at the scaling option that made
    the robot's limit that small, with the value and the bound."""
    given = body.limits.model_dump(exclude_none=True) if body.limits else {}
    # the request's own limits first: a min_velocity derived from a given max_velocity
    # is reported at the max_velocity the request gave
    for key, kind in sorted(LIMIT_KIND.items(), key=lambda kv: kv[0] not in given):
        least = LIMIT_RANGES[kind][0]
        if kind == "position" or (kind == "effort" and not prob.torque_limits):
            continue
        values = np.abs(getattr(prob.limits, key))
        if kind == "effort":
            values = values * prob.effort_scaling
        small = np.flatnonzero(values < least)
        if small.size:
            j = int(small[0])
            where = f"/limits/{key}/{j}" if key in given else f"/options/{SCALING[kind]}"
            raise InvalidRequest(
                f"joint {j}: the {key.replace('_', ' ')} in force, {values[j]:.3g}, is below "
                f"the least plausible magnitude {least:g} (SI)", pointer=where, joint=j,
                value=float(values[j]), limit=least)


def problem(arm: Arm, body: schemas.PlanRequest) -> tuple[Problem, PlanOptions]:
    """The validated problem of ``body`` on ``arm`` (IK included) and its options;
    limits in force within the plausible magnitudes (:func:`plausible_limits`)."""
    opts = options(body.options)
    prob = build(arm, [waypoint(w) for w in body.waypoints], limits(body.limits),
                 options=opts)
    plausible_limits(prob, body)
    return prob, opts
