"""A planning problem in joint space, and the options every method reads.

:class:`Problem` is what every method plans: the arm (with any payload), its
waypoints in joint space (:class:`Waypoint`; a free component is NaN) and the
:class:`Limits` in force. :class:`PlanOptions` is the one home of the plan
options' defaults and ranges (the HTTP schema reads them from here). Building a
problem from a request (hand waypoints through IK, defaults filled, every
number validated) is ``planners.request.build``; solving it is a method's job
(``planners.methods``).

Arrays are per joint (n,), SI units.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any, Literal

import numpy as np

from dynamics import ranges
from dynamics.errors import InvalidRequest
from dynamics.model import Arm

#: The most waypoints a request may have (the switching planner is linear in
#: them: ~1 ms per waypoint for 6 joints with free via velocities); the HTTP
#: schema reads it, and the service's body-size limit is set to match.
MAX_WAYPOINTS = 10_000


@dataclass(frozen=True, eq=False)
class Limits:
    """Per-joint bounds, shape (n,) each. Velocity and acceleration may be
    asymmetric: ``min_velocity < 0 < max_velocity`` and likewise for
    acceleration. ``max_effort`` (N·m or N) bounds the joint forces of
    torque-limited plans (with ``Problem.effort_scaling``)."""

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


LIMIT_KEYS = tuple(f.name for f in fields(Limits))
#: Physically plausible magnitudes of a plan's limits, (least, largest) per kind, SI
#: (rad or m; rad/s or m/s; rad/s² or m/s²; N·m or N): a request's limit outside them,
#: or a limit in force (the robot's, scaled) below the least, is refused (HTTP 422 at
#: the field; the HTTP schema reads these). No real arm is outside them; inside them
#: every plan's durations and states are far from the edges of float.
LIMIT_RANGES: dict[str, tuple[float, float]] = {
    "position": (0.0, ranges.POSITION), **ranges.LIMITS}  # the robot models' own bounds
#: The least velocity, acceleration and effort scaling (a share of the robot's limits).
MIN_SCALING = 1e-3
#: The kind of each request limit, as ``JointLimits.hard()`` names them (which kinds
#: are the hardware's, per joint, is the arm's to say).
LIMIT_KIND = {"min_position": "position", "max_position": "position",
              "min_velocity": "velocity", "max_velocity": "velocity",
              "min_acceleration": "acceleration", "max_acceleration": "acceleration",
              "max_effort": "effort"}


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
    goal. ``torque_limits``: methods that can keep |F(q, q̇, q̈)| within
    ``effort`` = ``effort_scaling`` x ``limits.max_effort`` at every instant."""

    arm: Arm
    waypoints: tuple[Waypoint, ...]
    limits: Limits
    torque_limits: bool = False
    effort_scaling: float = 1.0

    @property
    def dof(self) -> int:
        return self.arm.dof

    @property
    def effort(self) -> np.ndarray:
        """The joint forces a torque-limited plan may use (n,), N·m or N."""
        return self.effort_scaling * self.limits.max_effort

    def positions(self) -> np.ndarray:
        """Waypoint positions (W, n), NaN where free."""
        return np.array([wp.q for wp in self.waypoints], float)

    def velocities(self) -> np.ndarray:
        """Waypoint velocities (W, n), NaN where free."""
        return np.array([wp.qd for wp in self.waypoints], float)

    def filled(self) -> tuple[np.ndarray, np.ndarray]:
        """Waypoint q (W, n) with free components linearly interpolated along the
        waypoint index from the specified ones (mid-range where none is); free
        velocities set to 0. A start for methods that cannot choose them."""
        q, qd = self.positions(), np.nan_to_num(self.velocities())
        idx = np.arange(len(q))
        lim = self.limits
        for j in range(q.shape[1]):
            known = ~np.isnan(q[:, j])
            if known.any():
                q[:, j] = np.interp(idx, idx[known], q[known, j])
            else:
                q[:, j] = 0.5 * (lim.min_position[j] + lim.max_position[j])
        return q, qd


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


def _meta(doc: str, **bounds: float) -> dict[str, Any]:
    """A PlanOptions field's metadata: its description and its numeric bounds
    (pydantic's names: gt, ge, le), which both the library check and the HTTP
    schema read."""
    return {"doc": doc, "bounds": bounds}


@dataclass(frozen=True)
class Payload:
    """A rigid payload in the last link's frame: ``mass`` kg, ``com`` (3,) m,
    ``inertia`` about its centre of mass, kg·m²: 3 principal moments, 6 values
    (xx, yy, zz, xy, yz, xz) or a 3x3 matrix."""

    mass: float
    com: tuple[float, ...] = (0.0, 0.0, 0.0)
    inertia: tuple[float, ...] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class PlanOptions:
    """What a plan request may tune (defaults here, nowhere else)."""

    dynamics: bool = field(default=False, metadata=_meta(
        "attach D, E at every segment start and the peak torque per joint"))
    allowed_planning_time: float = field(default=10.0, metadata=_meta(
        "s, per method", gt=0, le=600))
    velocity_scaling: float = field(default=1.0, metadata=_meta(
        "share of the velocity limits to use", ge=MIN_SCALING, le=1))
    acceleration_scaling: float = field(default=1.0, metadata=_meta(
        "share of the acceleration limits to use", ge=MIN_SCALING, le=1))
    torque_limits: bool = field(default=False, metadata=_meta(
        "keep |tau| <= effort_scaling x max_effort at every instant, in every method "
        "that can"))
    effort_scaling: float = field(default=1.0, metadata=_meta(
        "share of max_effort a torque-limited plan may use (the rest is left to the "
        "servo's feedback)", ge=MIN_SCALING, le=1))
    payload: Payload | None = field(default=None, metadata=_meta(
        "a rigid payload held by the hand"))
    topp_path: Literal["linear", "spline"] = field(default="linear", metadata=_meta(
        "topp: the path through the waypoints"))
    topp_gridpoints: int = field(default=100, metadata=_meta(
        "topp: grid intervals per waypoint interval", ge=2, le=1000))

    def __post_init__(self) -> None:
        for f in fields(self):
            _check_option(f.name, getattr(self, f.name), f.default, f.metadata["bounds"])
        if self.topp_path not in ("linear", "spline"):
            raise InvalidRequest(f"topp_path must be 'linear' or 'spline', got "
                                 f"{self.topp_path!r}", pointer="/options/topp_path",
                                 value=str(self.topp_path))


_CMP = {"gt": (lambda v, b: v > b, ">"), "ge": (lambda v, b: v >= b, ">="),
        "le": (lambda v, b: v <= b, "<=")}


def _check_option(name: str, value: Any, default: Any, bounds: dict[str, float]) -> None:
    """Type (bool for bool options, a finite number for numeric ones, an int for
    int ones) and bounds; raises InvalidRequest at /options/<name>."""
    where = f"/options/{name}"
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise InvalidRequest(f"{name} must be true or false, got {value!r}",
                                 pointer=where, value=repr(value))
        return
    if not bounds:
        return
    kind = int if isinstance(default, int) else float
    if isinstance(value, bool) or not isinstance(value, int | float) or (
            kind is int and not isinstance(value, int)) or not np.isfinite(value):
        raise InvalidRequest(f"{name} must be a finite {kind.__name__}, got {value!r}",
                             pointer=where, value=repr(value))
    for key, bound in bounds.items():
        test, sign = _CMP[key]
        if not test(value, bound):
            raise InvalidRequest(f"{name} must be {sign} {bound}, got {value!r}",
                                 pointer=where, value=value, limit=bound)
