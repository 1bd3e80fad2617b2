"""The validated HTTP plan request as the library's typed request: waypoint and
limit specs and PlanOptions (no second walk over dicts: pydantic has checked
types, shapes and ranges; the library checks what needs the robot: lengths,
limits, IK, braking)."""

from __future__ import annotations

import numpy as np

from dynamics.ik_branch import Branch
from dynamics.model import Arm
from planners.problem import Payload, PlanOptions, Problem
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


def problem(arm: Arm, body: schemas.PlanRequest) -> tuple[Problem, PlanOptions]:
    """The validated problem of ``body`` on ``arm`` (IK included) and its options;
    limits in force within the plausible magnitudes (``limits.check_plausible``)."""
    opts = options(body.options)
    prob = build(arm, [waypoint(w) for w in body.waypoints], limits(body.limits),
                 options=opts)
    return prob, opts
