"""Arm models in the paper's terms: joints, links (bodies) and arms.

An :class:`Arm` is a serial chain: joint ``i`` (:mod:`dynamics.joint`:
``A_i(q) = placement · Motion(axis, q) · after``, DH and URDF alike, with the
constant matrices C0, Cs, Cc, Q every backend needs) moves link ``i``
(:mod:`dynamics.body`: mass, centre of mass, inertia and the paper's
pseudo-inertia J_i); ``base`` places the chain in the world and ``tool`` the
hand frame in the last link. ``Joint``, ``JointLimits``, ``Drive``, ``Body``,
``skew`` and the joint kinds are re-exported here, so
``from dynamics.model import ...`` keeps working for all of them.

SI units: m, rad, kg, kg·m², N, N·m.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from dynamics.body import Body
from dynamics.errors import InvalidModel
from dynamics.joint import (
    HARD_LIMITS,
    JOINT_KINDS,
    SOFT_LIMITS,
    Drive,
    Joint,
    JointKind,
    JointLimits,
    finite,
    skew,
)

__all__ = ["HARD_LIMITS", "JOINT_KINDS", "SOFT_LIMITS", "Arm", "Body", "Drive", "Joint",
           "JointKind", "JointLimits", "skew"]


@dataclass(frozen=True, eq=False)
class Arm:
    """A serial arm: ``joints[i]`` moves ``bodies[i]``; ``base`` (4x4) places
    joint 1's frame in the world; ``tool`` (4x4, in the last link frame)
    places the hand frame, whose origin is the paper's hand point H."""

    name: str
    joints: tuple[Joint, ...]
    bodies: tuple[Body, ...]
    gravity: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, -9.81]))
    base: np.ndarray = field(default_factory=lambda: np.eye(4))
    tool: np.ndarray = field(default_factory=lambda: np.eye(4))
    source: str = "dh"  # "dh" or "urdf"
    spherical_wrist: bool = False
    #: A hash of everything that determines the arm's motion and limits (not its name,
    #: not how it was described): joints, links, limits, drives, gravity, base, tool.
    #: Two arms with equal hashes plan and move identically; caches are keyed by it.
    content_hash: str = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.joints) == 0:
            raise InvalidModel("an arm needs at least one joint", pointer="joints")
        if len(self.joints) != len(self.bodies):
            raise InvalidModel(f"{len(self.joints)} joints but {len(self.bodies)} links",
                               pointer="links", joints=len(self.joints), links=len(self.bodies))
        object.__setattr__(self, "joints", tuple(self.joints))
        object.__setattr__(self, "bodies", tuple(self.bodies))
        object.__setattr__(self, "gravity", finite(self.gravity, "arm", "gravity").reshape(3))
        object.__setattr__(self, "base", finite(self.base, "arm", "base").reshape(4, 4))
        object.__setattr__(self, "tool", finite(self.tool, "arm", "tool").reshape(4, 4))
        object.__setattr__(self, "content_hash", _content_hash(self))

    @property
    def dof(self) -> int:
        return len(self.joints)

    @property
    def joint_names(self) -> list[str]:
        return [j.name for j in self.joints]

    def _limit(self, fld: str) -> np.ndarray:
        return np.array([getattr(j.limits, fld) for j in self.joints])

    @property
    def min_position(self) -> np.ndarray:
        return self._limit("min_position")

    @property
    def max_position(self) -> np.ndarray:
        return self._limit("max_position")

    @property
    def max_velocity(self) -> np.ndarray:
        return self._limit("max_velocity")

    @property
    def max_acceleration(self) -> np.ndarray:
        return self._limit("max_acceleration")

    @property
    def max_effort(self) -> np.ndarray:
        return self._limit("max_effort")

    @property
    def prismatic(self) -> np.ndarray:
        """Boolean mask (n,) of prismatic joints."""
        return np.array([not j.revolute for j in self.joints])

    @property
    def hand_point(self) -> np.ndarray:
        """H in the last link's frame, homogeneous (4,)."""
        return self.tool[:, 3].copy()

    def pseudo_inertias(self) -> np.ndarray:
        """The J_i of every link, shape (n, 4, 4)."""
        return np.stack([b.pseudo_inertia() for b in self.bodies])

    def gravity_h(self) -> np.ndarray:
        """Gravity as the paper's homogeneous row g = (gx, gy, gz, 0)."""
        return np.concatenate([self.gravity, [0.0]])

    def with_payload(self, payload: Body) -> Arm:
        """The same arm with ``payload`` (given in the last link frame) rigidly
        added to the last link."""
        bodies = (*self.bodies[:-1], self.bodies[-1].combined(payload))
        return Arm(self.name, self.joints, bodies, self.gravity, self.base, self.tool,
                   self.source, self.spherical_wrist)

    def with_joint_limits(self, **limits: np.ndarray) -> Arm:
        """The same arm with other joint limits: keyword arrays (n,) named as
        :class:`JointLimits` fields (min_position, max_position, max_velocity,
        max_acceleration, max_effort); those not given stay."""
        def changed(i: int) -> dict[str, Any]:  # the continuous flag stays
            return {k: float(np.asarray(v, float)[i]) for k, v in limits.items()}

        joints = tuple(replace(j, limits=replace(j.limits, **changed(i)))
                       for i, j in enumerate(self.joints))
        return Arm(self.name, joints, self.bodies, self.gravity, self.base, self.tool,
                   self.source, self.spherical_wrist)

    def check_q(self, q: object, fld: str = "q") -> np.ndarray:
        """Validate a joint vector (..., n): finite, right length."""
        from dynamics.errors import InvalidRequest

        arr = np.asarray(q, dtype=float)
        if arr.ndim == 0 or arr.shape[-1] != self.dof:
            raise InvalidRequest(f"{fld} must have {self.dof} components for {self.name}, "
                                 f"got shape {list(arr.shape)}", pointer=f"/{fld}",
                                 expected=self.dof, got=list(arr.shape))
        if not np.all(np.isfinite(arr)):
            raise InvalidRequest(f"{fld} must be finite", pointer=f"/{fld}",
                                 value=np.where(np.isfinite(arr), arr, 0).tolist())
        return arr


def _content_hash(arm: Arm) -> str:
    """24 hex digits of sha256 over the arm's joints (name, kind, placement, axis,
    after, limits with the continuous flag, drive), links (mass, com, inertia),
    gravity, base and tool."""
    h = hashlib.sha256(b"arm-v1")

    def put(*arrays: object) -> None:
        for a in arrays:
            h.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())

    for j in arm.joints:
        h.update(f"{j.name}\0{j.kind}\0".encode())
        lim, drv = j.limits, j.drive
        put(j.placement, j.axis, j.after,
            [lim.min_position, lim.max_position, lim.max_velocity, lim.max_acceleration,
             lim.max_effort, float(lim.continuous), float(lim.effort_known)],
            [drv.motor_inertia, drv.gear_ratio, drv.viscous, drv.coulomb_positive,
             drv.coulomb_negative])
    for b in arm.bodies:
        put([b.mass], b.com, b.inertia)
    put(arm.gravity, arm.base, arm.tool, [float(arm.spherical_wrist)])
    return h.hexdigest()[:24]
