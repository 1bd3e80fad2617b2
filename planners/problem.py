"""A planning problem in joint space: limits, partially specified waypoints.

Building a problem (``build``: hand waypoints converted with IK, defaults
filled, everything validated) is separate from solving it (``switching``,
``optimal``, ``topp``). A free component is stored as NaN in ``Waypoint.q``
or ``Waypoint.qd``; user input is checked for NaN before that encoding.

Arrays are per joint (n,), SI units.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics.errors import InfeasibleProblem, InvalidRequest, PhaseplanError
from dynamics.model import Arm


@dataclass(frozen=True, eq=False)
class Limits:
    """Per-joint bounds, shape (n,) each. Velocity and acceleration may be
    asymmetric: ``min_velocity <= 0 <= max_velocity`` and likewise for
    acceleration (strictly: min < 0 < max). ``max_effort`` is used by
    torque-limited methods only."""

    min_position: np.ndarray
    max_position: np.ndarray
    min_velocity: np.ndarray
    max_velocity: np.ndarray
    min_acceleration: np.ndarray
    max_acceleration: np.ndarray
    max_effort: np.ndarray

    @property
    def dof(self) -> int:
        return int(self.min_position.shape[0])

    @staticmethod
    def from_arm(arm: Arm, velocity_scaling: float = 1.0,
                 acceleration_scaling: float = 1.0) -> Limits:
        """The arm's own limits, velocity/acceleration scaled (MoveIt-style)."""
        vmax = arm.max_velocity * velocity_scaling
        amax = arm.max_acceleration * acceleration_scaling
        return Limits(arm.min_position, arm.max_position, -vmax, vmax, -amax, amax,
                      arm.max_effort)


@dataclass(frozen=True, eq=False)
class Waypoint:
    """A phase-space point; NaN components are free. ``q`` and ``qd`` (n,)."""

    q: np.ndarray
    qd: np.ndarray

    @property
    def free_q(self) -> np.ndarray:
        return np.isnan(self.q)

    @property
    def free_qd(self) -> np.ndarray:
        return np.isnan(self.qd)


@dataclass(frozen=True, eq=False)
class Problem:
    """``waypoints[0]`` is the start (fully specified), ``waypoints[-1]`` the
    goal. ``torque_limits``: methods that can, keep |F(q, q̇, q̈)| within
    ``limits.max_effort``."""

    arm: Arm
    waypoints: tuple[Waypoint, ...]
    limits: Limits
    torque_limits: bool = False

    @property
    def dof(self) -> int:
        return self.arm.dof


LIMIT_KEYS = ("min_position", "max_position", "min_velocity", "max_velocity",
              "min_acceleration", "max_acceleration", "max_effort")
WAYPOINT_KEYS = ("q", "qd", "hand")
HAND_KEYS = ("position", "angles", "velocity", "angle_rates")
#: Relative slack for limit checks on user input (rounding of JSON numbers).
INPUT_TOL = 1e-12


def velocity_window(x: np.ndarray, limits: Limits, forward: bool = True,
                    backward: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Velocities (lo, hi), (n,) each, allowed at position x (n,): within the
    velocity bounds, and such that full braking forward in time (to stop
    later) and backward in time (to have come from rest) stays inside the
    position limits. Every accelerate–coast–accelerate profile between two
    states inside their windows then stays inside the position limits."""
    up = np.maximum(limits.max_position - x, 0.0)
    down = np.maximum(x - limits.min_position, 0.0)
    hi, lo = limits.max_velocity.copy(), limits.min_velocity.copy()
    if forward:  # v > 0 stops after v²/(2|amin|); v < 0 after v²/(2 amax)
        hi = np.minimum(hi, np.sqrt(-2.0 * limits.min_acceleration * up))
        lo = np.maximum(lo, -np.sqrt(2.0 * limits.max_acceleration * down))
    if backward:  # v > 0 came from x - v²/(2 amax); v < 0 from x + v²/(2|amin|)
        hi = np.minimum(hi, np.sqrt(2.0 * limits.max_acceleration * down))
        lo = np.maximum(lo, -np.sqrt(-2.0 * limits.min_acceleration * up))
    return lo, hi


def _vector(value: object, n: int, pointer: str, allow_none: bool) -> np.ndarray:
    """A length-n list of finite numbers (None -> NaN if allowed)."""
    if (type(value) is list and len(value) == n
            and all(type(x) is float or (x is None and allow_none) for x in value)):
        out = np.array(value, dtype=float)  # the common case at once (None -> NaN)
        finite = np.isfinite(out)
        if finite.all() or all(f or x is None for f, x in zip(finite.tolist(), value,
                                                            strict=True)):
            return out  # else: the item by item checks below say what is wrong
    if not isinstance(value, list | tuple | np.ndarray):
        raise InvalidRequest(f"{pointer} must be a list of {n} numbers", pointer=pointer,
                             value=repr(value)[:80], expected=n)
    if len(value) != n:
        raise InvalidRequest(f"{pointer} must have {n} components, got {len(value)}",
                             pointer=pointer, expected=n, got=len(value))
    out = np.empty(n)
    for j, item in enumerate(value):
        where = f"{pointer}/{j}"
        if item is None and allow_none:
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


def _scaling(value: float, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 < value <= 1:
        raise InvalidRequest(f"{name} must be in (0, 1], got {value!r}",
                             pointer=f"/options/{name}", value=repr(value), limit="(0, 1]")
    return float(value)


def build_limits(arm: Arm, limits: dict[str, Any] | None, velocity_scaling: float = 1.0,
                 acceleration_scaling: float = 1.0) -> Limits:
    """The arm's limits overridden by ``limits`` (keys LIMIT_KEYS, lists of n;
    min_* default -max_*), velocity/acceleration scaled. Raises InvalidRequest."""
    vs = _scaling(velocity_scaling, "velocity_scaling")
    acs = _scaling(acceleration_scaling, "acceleration_scaling")
    if limits is not None and not isinstance(limits, dict):
        raise InvalidRequest("/limits must be an object", pointer="/limits",
                             value=repr(limits)[:80])
    given = dict(limits or {})
    for key in given:
        if key not in LIMIT_KEYS:
            raise InvalidRequest(f"unknown limit {key!r} (expected one of {LIMIT_KEYS})",
                                 pointer=f"/limits/{key}", value=key)
    n = arm.dof
    vals = {k: _vector(v, n, f"/limits/{k}", False) for k, v in given.items()}
    vmax = vals.get("max_velocity", arm.max_velocity)
    amax = vals.get("max_acceleration", arm.max_acceleration)
    out = {"min_position": vals.get("min_position", arm.min_position),
           "max_position": vals.get("max_position", arm.max_position),
           "max_velocity": vmax, "min_velocity": vals.get("min_velocity", -vmax),
           "max_acceleration": amax, "min_acceleration": vals.get("min_acceleration", -amax)}
    for key, sign in (("max_velocity", 1), ("min_velocity", -1), ("max_acceleration", 1),
                      ("min_acceleration", -1)):
        bad = np.flatnonzero(~(sign * out[key] > 0))
        if bad.size:
            j = int(bad[0])
            raise InvalidRequest(f"{key}[{j}] = {out[key][j]} must be "
                                 f"{'positive' if sign > 0 else 'negative'}",
                                 pointer=f"/limits/{key}/{j}", joint=j,
                                 value=float(out[key][j]), limit=0.0)
    bad = np.flatnonzero(~(out["min_position"] <= out["max_position"]))
    if bad.size:
        j = int(bad[0])
        raise InvalidRequest(f"min_position[{j}] > max_position[{j}]",
                             pointer=f"/limits/min_position/{j}", joint=j,
                             value=float(out["min_position"][j]),
                             limit=float(out["max_position"][j]))
    effort = vals.get("max_effort", arm.max_effort)
    bad = np.flatnonzero(~((effort > 0) & np.isfinite(effort)))
    if bad.size:
        j = int(bad[0])
        raise InvalidRequest(f"max_effort[{j}] = {effort[j]} must be positive and finite",
                             pointer=f"/limits/max_effort/{j}", joint=j,
                             value=float(effort[j]), limit=0.0)
    return Limits(out["min_position"], out["max_position"], out["min_velocity"] * vs,
                  out["max_velocity"] * vs, out["min_acceleration"] * acs,
                  out["max_acceleration"] * acs, effort)


def _hand_waypoint(arm: Arm, hand: object, near: np.ndarray | None,
                   where: str) -> tuple[np.ndarray, np.ndarray | None]:
    """(q, qd or None) for a hand-coordinate waypoint, via dynamics.ik."""
    from dynamics import ik

    if not isinstance(hand, dict):
        raise InvalidRequest(f"{where} must be an object", pointer=where)
    for key in hand:
        if key not in HAND_KEYS:
            raise InvalidRequest(f"unknown key {key!r} in {where}", pointer=f"{where}/{key}")
    for key in ("position", "angles"):
        if key not in hand:
            raise InvalidRequest(f"{where}/{key} is required", pointer=f"{where}/{key}")
    pos = _vector(hand["position"], 3, f"{where}/position", False)
    ang = _vector(hand["angles"], 3, f"{where}/angles", False)
    try:
        q = np.asarray(ik.solve(arm, pos, ang, near=near)[0], dtype=float)  # nearest branch
        if "velocity" not in hand and "angle_rates" not in hand:
            return q, None
        vel = _vector(hand.get("velocity", [0.0] * 3), 3, f"{where}/velocity", False)
        rates = _vector(hand.get("angle_rates", [0.0] * 3), 3, f"{where}/angle_rates", False)
        return q, np.asarray(ik.resolved_rate(arm, q, vel, rates), dtype=float)
    except PhaseplanError as exc:
        if not exc.pointer.startswith("/waypoints"):
            exc.pointer = where
        raise


def _waypoint(arm: Arm, raw: object, i: int, last: int,
              near: np.ndarray | None) -> Waypoint:
    where = f"/waypoints/{i}"
    if not isinstance(raw, dict):
        raise InvalidRequest(f"{where} must be an object", pointer=where)
    for key in raw:
        if key not in WAYPOINT_KEYS:
            raise InvalidRequest(f"unknown key {key!r} in {where}", pointer=f"{where}/{key}")
    n, via = arm.dof, 0 < i < last
    if ("q" in raw) == ("hand" in raw):
        raise InvalidRequest(f"{where} needs exactly one of 'q' and 'hand'", pointer=where)
    qd: np.ndarray | None = None
    if "hand" in raw:
        q, qd = _hand_waypoint(arm, raw["hand"], near, f"{where}/hand")
    else:
        q = _vector(raw["q"], n, f"{where}/q", via)
    if "qd" in raw:
        qd = _vector(raw["qd"], n, f"{where}/qd", via)
    if qd is None:
        qd = np.full(n, np.nan) if via else np.zeros(n)
    return Waypoint(q, qd)


def _clip(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``np.clip`` (NaN stays NaN) without its dispatch cost."""
    return np.minimum(np.maximum(x, lo), hi)


def _check_waypoint(wp: Waypoint, lim: Limits, i: int, last: int) -> None:
    """Position limits, velocity limits, braking (InvalidRequest/InfeasibleProblem);
    the first bad joint is reported (its position before its velocity)."""
    where = f"/waypoints/{i}"
    span = np.maximum(1.0, np.abs(lim.max_position) + np.abs(lim.min_position))
    q, qd = wp.q, wp.qd
    pos_bad = ~np.isnan(q) & ~((lim.min_position - INPUT_TOL * span <= q)
                               & (q <= lim.max_position + INPUT_TOL * span))
    vel_bad = ~np.isnan(qd) & ~((lim.min_velocity * (1 + INPUT_TOL) <= qd)
                                & (qd <= lim.max_velocity * (1 + INPUT_TOL)))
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
    x = _clip(wp.q, lim.min_position, lim.max_position)
    if np.any(np.isnan(x)):  # free position, given velocity: the best position for braking
        b, a = -lim.min_acceleration, lim.max_acceleration
        best = (b * lim.max_position + a * lim.min_position) / (a + b)
        x = np.where(np.isnan(x), best, x)
    lo, hi = velocity_window(x, lim, forward=True, backward=i > 0)
    for jj in np.flatnonzero((wp.qd < lo * (1 + INPUT_TOL)) | (wp.qd > hi * (1 + INPUT_TOL))):
        j = int(jj)
        v = float(wp.qd[j])
        raise InfeasibleProblem(
            f"waypoint {i} joint {j}: velocity {v} at position {x[j]} cannot be reached or "
            f"braked within the position limits [{lim.min_position[j]}, "
            f"{lim.max_position[j]}] (allowed velocity here: [{lo[j]}, {hi[j]}])",
            pointer=f"{where}/qd/{j}", waypoint=i, joint=j, value=v,
            limit=float(lo[j] if v < 0 else hi[j]), position=float(x[j]))


def build(arm: Arm, waypoints: list[dict[str, Any]], limits: dict[str, Any] | None = None,
          *, velocity_scaling: float = 1.0, acceleration_scaling: float = 1.0,
          torque_limits: bool = False) -> Problem:
    """A validated joint-space problem from request data (contract.md):
    waypoints ``{"q": [.. None = free], "qd"?: [..]}`` or ``{"hand": {"position",
    "angles", "velocity"?, "angle_rates"?}}`` (IK branch nearest the previous
    waypoint; Whitney's resolved rate for the velocity). The start must be
    fully given (qd defaults to 0), the goal's qd defaults to 0 (rest), a
    via's qd to free. Raises InvalidRequest (bad shapes, non-finite numbers,
    values outside limits) or InfeasibleProblem (braking impossible)."""
    lim = build_limits(arm, limits, velocity_scaling, acceleration_scaling)
    if not isinstance(waypoints, list | tuple) or len(waypoints) < 2:
        raise InvalidRequest("at least two waypoints (start and goal) are needed",
                             pointer="/waypoints", got=len(waypoints)
                             if isinstance(waypoints, list | tuple) else 0)
    last = len(waypoints) - 1
    raw_wps: list[Waypoint] = []
    out: list[Waypoint] = []
    near: np.ndarray | None = None
    failure: PhaseplanError | None = None
    for i, raw in enumerate(waypoints):
        try:
            wp = _waypoint(arm, raw, i, last, near)
        except PhaseplanError as exc:  # raised after the checks of the waypoints before it
            failure = exc
            break
        raw_wps.append(wp)
        # within the limits (the input tolerance allows rounding past them); NaN stays
        wp = Waypoint(_clip(wp.q, lim.min_position, lim.max_position),
                      _clip(wp.qd, lim.min_velocity, lim.max_velocity))
        out.append(wp)
        near = np.where(np.isnan(wp.q), near if near is not None else 0.5 * (
            lim.min_position + lim.max_position), wp.q)
    bad = _first_bad(raw_wps, lim) if raw_wps else -1
    if bad >= 0:
        _check_waypoint(raw_wps[bad], lim, bad, last)  # raises that waypoint's error
        raise AssertionError(f"waypoint {bad} failed the batch check but not its own")
    if failure is not None:
        raise failure
    return Problem(arm, tuple(out), lim, torque_limits)


def _first_bad(wps: list[Waypoint], lim: Limits) -> int:
    """Index of the first waypoint that :func:`_check_waypoint` rejects (-1: none), by
    the same tests on all waypoints at once; the caller re-checks that one waypoint
    for its error. (One pass of array operations instead of ~30 per waypoint.)"""
    q = np.array([w.q for w in wps])
    qd = np.array([w.qd for w in wps])
    span = np.maximum(1.0, np.abs(lim.max_position) + np.abs(lim.min_position))
    bad = ~np.isnan(q) & ~((lim.min_position - INPUT_TOL * span <= q)
                           & (q <= lim.max_position + INPUT_TOL * span))
    bad |= ~np.isnan(qd) & ~((lim.min_velocity * (1 + INPUT_TOL) <= qd)
                             & (qd <= lim.max_velocity * (1 + INPUT_TOL)))
    x = _clip(q, lim.min_position, lim.max_position)
    b, a = -lim.min_acceleration, lim.max_acceleration
    x = np.where(np.isnan(x), (b * lim.max_position + a * lim.min_position) / (a + b), x)
    lo, hi = velocity_window(x, lim, forward=True, backward=True)
    lo[0], hi[0] = velocity_window(x[0], lim, forward=True, backward=False)
    bad |= (qd < lo * (1 + INPUT_TOL)) | (qd > hi * (1 + INPUT_TOL))
    rows = np.flatnonzero(bad.any(axis=1))
    return int(rows[0]) if rows.size else -1
