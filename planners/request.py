"""Building a :class:`~planners.problem.Problem` from a plan request, validated.

A request names waypoints (:class:`WaypointSpec`: joint values with free
components, or a hand pose, :class:`HandSpec`), limit overrides
(:class:`LimitSpec`) and :class:`~planners.problem.PlanOptions`. The service
builds these typed specs from its validated HTTP models; library callers may
pass plain mappings in the HTTP shape (``{"q": [0.1, None, ...], "qd": [...]}``,
``{"hand": {"position": [...], "angles": [...]}}``), which are read here with
the same errors. :func:`build` converts hand waypoints with IK (the solution
nearest the waypoint's ``near``, else the previous waypoint, on the waypoint's
``branch`` if it names one: ``dynamics.ik_branch``), fills defaults (the
start's and goal's qd are 0, a via's qd is free) and checks every number
against the limits, raising the library's errors with a JSON pointer to the offending field.

Free components are NaN in the specs and in the problem. Units: SI.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from dynamics.errors import InvalidRequest, PhaseplanError
from dynamics.ik_branch import CHOICES, Branch
from dynamics.model import Arm
from planners.limits import check_effort, check_plausible, check_waypoints, resolve_limits
from planners.problem import LIMIT_KEYS, MAX_WAYPOINTS, PlanOptions, Problem, Waypoint

WAYPOINT_KEYS = ("q", "qd", "hand", "branch", "near")
HAND_KEYS = ("position", "angles", "velocity", "angle_rates")


@dataclass(frozen=True, eq=False)
class HandSpec:
    """A hand pose: ``position`` (3,) m, ``angles`` (3,) rad (the paper's
    orientation angles), optional ``velocity`` (3,) m/s and ``angle_rates``
    (3,) rad/s (then the joint velocity follows by Whitney's resolved rate)."""

    position: np.ndarray
    angles: np.ndarray
    velocity: np.ndarray | None = None
    angle_rates: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class WaypointSpec:
    """A requested waypoint: exactly one of ``q`` (n,) (NaN = free at a via) and
    ``hand``; ``qd`` (n,) (NaN = free; None = the default: rest at the start and
    goal, free at a via). A hand waypoint may name the IK ``branch`` (arm/elbow/
    wrist choices) and ``near`` (n,), joint values the solution stays closest to
    (default: the previous waypoint's)."""

    q: np.ndarray | None = None
    qd: np.ndarray | None = None
    hand: HandSpec | None = None
    branch: Branch | None = None
    near: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class LimitSpec:
    """Limit overrides, each (n,) or None (the robot's; min_* default to -max_*)."""

    min_position: np.ndarray | None = None
    max_position: np.ndarray | None = None
    min_velocity: np.ndarray | None = None
    max_velocity: np.ndarray | None = None
    min_acceleration: np.ndarray | None = None
    max_acceleration: np.ndarray | None = None
    max_effort: np.ndarray | None = None

    def given(self) -> dict[str, np.ndarray]:
        return {f.name: v for f in fields(self) if (v := getattr(self, f.name)) is not None}


def vector(value: object, pointer: str, allow_free: bool) -> np.ndarray:
    """A list (or array) of finite numbers as a float array (None -> NaN where
    ``allow_free``); raises InvalidRequest naming the item at ``pointer``/i."""
    if type(value) is list and all(type(x) is float for x in value):
        out = np.array(value, dtype=float)  # the common case at once
        if np.isfinite(out).all():
            return out
    if not isinstance(value, list | tuple | np.ndarray):
        raise InvalidRequest(f"{pointer} must be a list of numbers", pointer=pointer,
                             value=repr(value)[:80])
    out = np.empty(len(value))
    for j, item in enumerate(value):
        where = f"{pointer}/{j}"
        if item is None and allow_free:
            out[j] = np.nan
        elif isinstance(item, bool) or not isinstance(item, int | float | np.number):
            raise InvalidRequest(f"{where} must be a number, got {item!r}", pointer=where,
                                 value=repr(item)[:80])
        elif not np.isfinite(float(item)):
            raise InvalidRequest(f"{where} must be finite, got {item}", pointer=where,
                                 value=str(item))
        else:
            out[j] = float(item)
    return out


def _object(raw: object, where: str, keys: tuple[str, ...]) -> Mapping[str, Any]:
    if not isinstance(raw, Mapping):
        raise InvalidRequest(f"{where} must be an object", pointer=where)
    for key in raw:
        if key not in keys:
            raise InvalidRequest(f"unknown key {key!r} in {where}", pointer=f"{where}/{key}")
    return raw


def hand_from_mapping(raw: object, where: str) -> HandSpec:
    """A :class:`HandSpec` from ``{"position", "angles", "velocity"?, "angle_rates"?}``."""
    hand = _object(raw, where, HAND_KEYS)
    for key in ("position", "angles"):
        if key not in hand:
            raise InvalidRequest(f"{where}/{key} is required", pointer=f"{where}/{key}")
    vals = {k: None if hand.get(k) is None else vector(hand[k], f"{where}/{k}", False)
            for k in HAND_KEYS}
    for k, v in vals.items():
        if v is not None and v.shape != (3,):
            raise InvalidRequest(f"{where}/{k} must have 3 components, got {v.shape[0]}",
                                 pointer=f"{where}/{k}", expected=3, got=v.shape[0])
    position, angles = vals["position"], vals["angles"]
    assert position is not None and angles is not None  # both required, checked above
    return HandSpec(position, angles, vals["velocity"], vals["angle_rates"])


def waypoint_from_mapping(raw: object, where: str) -> WaypointSpec:
    """A :class:`WaypointSpec` from a mapping in the HTTP shape (None = free)."""
    wp = _object(raw, where, WAYPOINT_KEYS)
    if ("q" in wp) == ("hand" in wp):
        raise InvalidRequest(f"{where} needs exactly one of 'q' and 'hand'", pointer=where)
    branch = wp.get("branch")
    if branch is not None:
        try:
            branch = Branch.from_mapping(_object(branch, f"{where}/branch", tuple(CHOICES)))
        except InvalidRequest as exc:
            exc.pointer = where + exc.pointer
            raise
    return WaypointSpec(
        None if "q" not in wp else vector(wp["q"], f"{where}/q", True),
        None if wp.get("qd") is None else vector(wp["qd"], f"{where}/qd", True),
        None if "hand" not in wp else hand_from_mapping(wp["hand"], f"{where}/hand"),
        branch, None if wp.get("near") is None else vector(wp["near"], f"{where}/near", False))


def limits_from_mapping(raw: object) -> LimitSpec:
    """A :class:`LimitSpec` from ``{"max_velocity": [...], ...}`` (keys LIMIT_KEYS)."""
    if raw is None:
        return LimitSpec()
    if not isinstance(raw, Mapping):
        raise InvalidRequest("/limits must be an object", pointer="/limits",
                             value=repr(raw)[:80])
    given = raw
    for key in given:
        if key not in LIMIT_KEYS:
            raise InvalidRequest(f"unknown limit {key!r} (expected one of {LIMIT_KEYS})",
                                 pointer=f"/limits/{key}", value=key)
    return LimitSpec(**{k: vector(v, f"/limits/{k}", False) for k, v in given.items()})


def options_from_mapping(raw: Mapping[str, Any] | None) -> PlanOptions:
    """:class:`PlanOptions` from keyword values; an unknown name is InvalidRequest."""
    known = {f.name for f in fields(PlanOptions)}
    for key in raw or {}:
        if key not in known:
            raise InvalidRequest(f"unknown option {key!r} (expected one of {sorted(known)})",
                                 pointer=f"/options/{key}", value=key)
    return PlanOptions(**(raw or {}))


def _length(v: np.ndarray | None, n: int, pointer: str) -> None:
    if v is not None and v.shape != (n,):
        raise InvalidRequest(f"{pointer} must have {n} components, got {len(v)}",
                             pointer=pointer, expected=n, got=len(v))


def _resolve(arm: Arm, spec: WaypointSpec, i: int, last: int,
             near: np.ndarray | None) -> Waypoint:
    """Joint values of one requested waypoint (IK for a hand pose); defaults for qd."""
    where, n, via = f"/waypoints/{i}", arm.dof, 0 < i < last
    qd = spec.qd
    for key in ("branch", "near"):
        if getattr(spec, key) is not None and spec.hand is None:
            raise InvalidRequest(f"{where}/{key} is for hand waypoints only (this one gives "
                                 "q)", pointer=f"{where}/{key}")
    if spec.hand is not None and spec.q is None:
        _length(spec.near, n, f"{where}/near")
        q, rate = _hand(arm, spec, near if spec.near is None else spec.near, where)
        qd = rate if qd is None else qd
    elif spec.q is not None and spec.hand is None:
        q = spec.q
        _length(q, n, f"{where}/q")
    else:
        raise InvalidRequest(f"{where} needs exactly one of 'q' and 'hand'", pointer=where)
    _length(qd, n, f"{where}/qd")
    for name, v in (("q", q), ("qd", qd)):
        if not via and v is not None and np.isnan(v).any():
            j = int(np.flatnonzero(np.isnan(v))[0])
            raise InvalidRequest(f"the {'start' if i == 0 else 'goal'} must be fully "
                                 f"specified: {where}/{name}/{j} is free",
                                 pointer=f"{where}/{name}/{j}", waypoint=i, joint=j)
    if qd is None:
        qd = np.full(n, np.nan) if via else np.zeros(n)
    return Waypoint(q, qd)


def _hand(arm: Arm, spec: WaypointSpec, near: np.ndarray | None,
          where: str) -> tuple[np.ndarray, np.ndarray | None]:
    """(q, qd or None) for a hand waypoint (pose, branch), by ``dynamics.ik``; errors
    point into ``where`` (its /hand, or its /branch)."""
    from dynamics import ik

    hand = spec.hand
    if hand is None:
        raise InvalidRequest(f"{where} is not a hand waypoint", pointer=where)
    try:
        q = np.asarray(ik.solve(arm, hand.position, hand.angles, near=near,
                                branch=spec.branch)[0], dtype=float)
        if hand.velocity is None and hand.angle_rates is None:
            return q, None
        vel = np.zeros(3) if hand.velocity is None else hand.velocity
        rates = np.zeros(3) if hand.angle_rates is None else hand.angle_rates
        return q, np.asarray(ik.resolved_rate(arm, q, vel, rates), dtype=float)
    except PhaseplanError as exc:
        if not exc.pointer.startswith("/waypoints"):
            exc.pointer = where + (exc.pointer if exc.pointer.startswith("/branch")
                                   else "/hand")
        raise


def _clip(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``np.clip`` (NaN stays NaN) without its dispatch cost."""
    return np.minimum(np.maximum(x, lo), hi)


def build(arm: Arm, waypoints: Sequence[WaypointSpec | Mapping[str, Any]],
          limits: LimitSpec | Mapping[str, Any] | None = None, *,
          options: PlanOptions | None = None, **option_values: Any) -> Problem:
    """A validated joint-space problem (the arm with ``options.payload``, if any).

    ``waypoints``: specs or mappings in the HTTP shape; ``limits``: a spec or a
    mapping; ``options`` or option values as keywords (``velocity_scaling=0.5``).
    Raises InvalidRequest (bad shapes, non-finite numbers, values outside limits),
    LimitsExceedRobot (a position, velocity or effort limit wider than the
    robot's) or InfeasibleProblem (braking impossible)."""
    opts = options if options is not None else options_from_mapping(option_values)
    if opts.payload is not None:
        from dynamics import payload

        p = opts.payload
        arm = arm.with_payload(payload.from_inertia(p.mass, p.com, p.inertia,
                                                    pointer="/options/payload"))
    spec = limits if isinstance(limits, LimitSpec) else limits_from_mapping(limits)
    lim = resolve_limits(arm, spec.given(), opts.velocity_scaling, opts.acceleration_scaling,
                         opts.torque_limits)
    if not isinstance(waypoints, list | tuple) or len(waypoints) < 2:
        raise InvalidRequest("at least two waypoints (start and goal) are needed",
                             pointer="/waypoints", got=len(waypoints)
                             if isinstance(waypoints, list | tuple) else 0)
    if len(waypoints) > MAX_WAYPOINTS:
        raise InvalidRequest(f"at most {MAX_WAYPOINTS} waypoints, got {len(waypoints)}",
                             pointer="/waypoints", got=len(waypoints), limit=MAX_WAYPOINTS)
    last = len(waypoints) - 1
    raw: list[Waypoint] = []
    near: np.ndarray | None = None
    failure: PhaseplanError | None = None
    for i, item in enumerate(waypoints):
        try:
            wspec = item if isinstance(item, WaypointSpec) else waypoint_from_mapping(
                item, f"/waypoints/{i}")
            wp = _resolve(arm, wspec, i, last, near)
        except PhaseplanError as exc:  # raised after the checks of the waypoints before it
            failure = exc
            break
        raw.append(wp)
        near = np.where(np.isnan(wp.q), near if near is not None else 0.5 * (
            lim.min_position + lim.max_position), wp.q)
    if raw:
        check_waypoints(raw, lim)  # the first bad waypoint's error, before a later malformed one
    if failure is not None:
        raise failure
    # within the limits (the input tolerance allows rounding past them); NaN stays
    out = tuple(Waypoint(_clip(w.q, lim.min_position, lim.max_position),
                         _clip(w.qd, lim.min_velocity, lim.max_velocity)) for w in raw)
    problem = Problem(arm, out, lim, opts.torque_limits, opts.effort_scaling)
    check_plausible(problem, set(spec.given()))
    if opts.torque_limits:
        check_effort(problem, "max_effort" in spec.given())
    return problem
