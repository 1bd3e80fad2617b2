"""A planning problem in joint space: limits, partially specified waypoints.

Building a problem (``build``: hand waypoints converted with IK, defaults
filled, everything validated) is separate from solving it (``switching``,
``optimal``, ``topp``). A free component is stored as NaN in ``Waypoint.q``
or ``Waypoint.qd``; user input is checked for NaN before that encoding.

Arrays are per joint (n,), SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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
