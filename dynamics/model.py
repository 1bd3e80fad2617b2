"""Arm models in the paper's terms: joints, links (bodies) and arms.

A joint ``i`` joins link ``i-1`` to link ``i``. Its 4x4 homogeneous transform
(link ``i`` frame -> link ``i-1`` frame) is written

    A_i(q) = placement · Motion(axis, q) · after

with ``Motion`` a rotation about (revolute) or a translation along (prismatic)
a unit ``axis`` through the origin. A standard Denavit–Hartenberg link
``A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)`` is the case ``placement = I``,
``axis = z``; a URDF joint is ``placement = origin``, ``after = I``.

Because the motion is the exponential of a constant generator, ``A_i`` is
affine in (sin q, cos q) for a revolute joint and in q for a prismatic one:

    A_i(q) = C0 + sin(q) Cs + cos(q) Cc        (revolute)
    A_i(q) = C0 + q Cq                         (prismatic, Cq stored as Cs)

and ``dA_i/dq = Q_i A_i`` with the constant ``Q_i = placement · Q_axis ·
placement⁻¹`` — for DH joints exactly the paper's Q matrices. These constant
matrices are all any backend (numpy, casadi, the op counter) needs.

SI units: m, rad, kg, kg·m², N, N·m.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from dynamics.errors import InvalidModel

JointKind = Literal["revolute", "prismatic"]
JOINT_KINDS: tuple[str, ...] = ("revolute", "prismatic")


def _finite(value: object, where: str, fld: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InvalidModel(f"{where}: {fld} must be finite", pointer=f"{where}/{fld}",
                           field=fld, value=np.asarray(value, dtype=float).tolist())
    return arr


def skew(v: np.ndarray) -> np.ndarray:
    """3x3 cross-product matrix of a 3-vector."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


@dataclass(frozen=True)
class JointLimits:
    """Per-joint bounds (rad or m, /s, /s², N·m or N)."""

    min_position: float
    max_position: float
    max_velocity: float
    max_acceleration: float
    max_effort: float

    def validate(self, where: str) -> None:
        for fld in ("min_position", "max_position", "max_velocity", "max_acceleration",
                    "max_effort"):
            value = getattr(self, fld)
            if np.isnan(value):
                raise InvalidModel(f"{where}: {fld} is NaN", pointer=f"{where}/{fld}", field=fld)
        if not self.min_position <= self.max_position:
            raise InvalidModel(f"{where}: min_position {self.min_position} > max_position "
                               f"{self.max_position}", pointer=f"{where}/min_position",
                               min_position=self.min_position, max_position=self.max_position)
        for fld in ("max_velocity", "max_acceleration", "max_effort"):
            value = getattr(self, fld)
            if not (value > 0 and np.isfinite(value)):
                raise InvalidModel(f"{where}: {fld} must be positive and finite, got {value}",
                                   pointer=f"{where}/{fld}", field=fld, value=value)


@dataclass(frozen=True)
class Drive:
    """Motor and transmission data for a servo plant (optional). Motor inertia
    ``Jm`` (kg·m², motor side), gear ratio ``G``, viscous friction ``B``
    (N·m·s/rad, motor side) and Coulomb friction (N·m, motor side, + and −)."""

    motor_inertia: float = 0.0
    gear_ratio: float = 1.0
    viscous: float = 0.0
    coulomb_positive: float = 0.0
    coulomb_negative: float = 0.0


@dataclass(frozen=True, eq=False)
class Joint:
    """One joint: ``A(q) = placement · Motion(axis, q) · after`` (see module doc)."""

    name: str
    kind: JointKind
    placement: np.ndarray
    axis: np.ndarray
    after: np.ndarray
    limits: JointLimits
    drive: Drive = field(default_factory=Drive)

    def __post_init__(self) -> None:
        where = f"joints/{self.name}"
        if self.kind not in JOINT_KINDS:
            raise InvalidModel(f"{where}: unknown joint type {self.kind!r} "
                               f"(expected one of {JOINT_KINDS})", pointer=f"{where}/type",
                               field="type", value=str(self.kind))
        placement = _finite(self.placement, where, "placement").reshape(4, 4)
        after = _finite(self.after, where, "after").reshape(4, 4)
        axis = _finite(self.axis, where, "axis").reshape(3)
        norm = float(np.linalg.norm(axis))
        if norm < 1e-12:
            raise InvalidModel(f"{where}: axis must be nonzero", pointer=f"{where}/axis",
                               field="axis", value=axis.tolist())
        object.__setattr__(self, "placement", placement)
        object.__setattr__(self, "after", after)
        object.__setattr__(self, "axis", axis / norm)
        self.limits.validate(where)
        self._build_constants()

    def _build_constants(self) -> None:
        k = np.zeros((4, 4))
        if self.kind == "revolute":
            k[:3, :3] = skew(self.axis)
            # Motion = I + sin q K + (1 - cos q) K² on the rotation block.
            m0 = np.eye(4) + k @ k
            ms = k
            mc = -(k @ k)
        else:
            k[:3, 3] = self.axis
            m0, ms, mc = np.eye(4), k, np.zeros((4, 4))
        p, a = self.placement, self.after
        object.__setattr__(self, "C0", p @ m0 @ a)
        object.__setattr__(self, "Cs", p @ ms @ a)
        object.__setattr__(self, "Cc", p @ mc @ a)
        object.__setattr__(self, "Q", p @ k @ np.linalg.inv(p))

    # Set by _build_constants; declared for type checkers.
    C0: np.ndarray = field(init=False, repr=False)
    Cs: np.ndarray = field(init=False, repr=False)
    Cc: np.ndarray = field(init=False, repr=False)
    Q: np.ndarray = field(init=False, repr=False)

    @property
    def revolute(self) -> bool:
        return self.kind == "revolute"

    def transform(self, q: np.ndarray | float) -> np.ndarray:
        """A_i(q), shape (..., 4, 4) for q of shape (...)."""
        q = np.asarray(q, dtype=float)[..., None, None]
        if self.revolute:
            return self.C0 + np.sin(q) * self.Cs + np.cos(q) * self.Cc
        return self.C0 + q * self.Cs


@dataclass(frozen=True, eq=False)
class Body:
    """Rigid link: mass (kg), centre of mass ``com`` (m, link frame) and
    inertia tensor ``inertia`` about the centre of mass (kg·m², link axes)."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray
    name: str = ""
    #: Also require the triangle inequality on the principal moments (a mass
    #: distribution exists). Some published tables break it (the Puma 560's
    #: massless link 1 carries only a rotor inertia; the Stanford arm's link 5
    #: has moments 0.003, 0.0004, 0): the built-in models pass ``strict=False``.
    strict: bool = True

    def __post_init__(self) -> None:
        where = f"links/{self.name}"
        mass = float(_finite(self.mass, where, "mass"))
        com = _finite(self.com, where, "com").reshape(3)
        inertia = _finite(self.inertia, where, "inertia")
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        inertia = inertia.reshape(3, 3)
        if mass < 0:
            raise InvalidModel(f"{where}: mass must be >= 0, got {mass}",
                               pointer=f"{where}/mass", field="mass", value=mass)
        if not np.allclose(inertia, inertia.T, atol=1e-12):
            raise InvalidModel(f"{where}: inertia must be symmetric",
                               pointer=f"{where}/inertia", field="inertia", value=inertia.tolist())
        eig = np.linalg.eigvalsh(inertia)
        tol = 1e-12 * max(1.0, float(np.max(np.abs(eig))))
        ordered = np.sort(eig)
        triangle_broken = ordered[0] + ordered[1] < ordered[2] - tol
        if eig[0] < -tol or (self.strict and triangle_broken):
            raise InvalidModel(f"{where}: inertia is not physically valid (principal moments "
                               f"{eig.tolist()} must be >= 0 and satisfy the triangle "
                               "inequality)", pointer=f"{where}/inertia", field="inertia",
                               value=inertia.tolist())
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "com", com)
        object.__setattr__(self, "inertia", inertia)

    def inertia_about_origin(self) -> np.ndarray:
        """Inertia tensor about the link frame origin (3x3, parallel axes)."""
        c = self.com
        return self.inertia + self.mass * (float(c @ c) * np.eye(3) - np.outer(c, c))

    def pseudo_inertia(self) -> np.ndarray:
        """The paper's 4x4 J = ∫ r rᵀ dm with r = (x, y, z, 1) in link frame."""
        i_o = self.inertia_about_origin()
        sigma = 0.5 * np.trace(i_o) * np.eye(3) - i_o
        j = np.zeros((4, 4))
        j[:3, :3] = sigma
        j[:3, 3] = j[3, :3] = self.mass * self.com
        j[3, 3] = self.mass
        return j

    @staticmethod
    def from_pseudo_inertia(j: np.ndarray, name: str = "", strict: bool = True) -> Body:
        """Inverse of ``pseudo_inertia`` (raises InvalidModel if not physical)."""
        j = np.asarray(j, dtype=float)
        mass = float(j[3, 3])
        com = j[:3, 3] / mass if mass > 0 else np.zeros(3)
        sigma = j[:3, :3]
        i_o = np.trace(sigma) * np.eye(3) - sigma
        inertia = i_o - mass * (float(com @ com) * np.eye(3) - np.outer(com, com))
        return Body(mass, com, inertia, name, strict)

    def combined(self, other: Body) -> Body:
        """The rigid union of two bodies given in the same frame."""
        return Body.from_pseudo_inertia(self.pseudo_inertia() + other.pseudo_inertia(),
                                        self.name, self.strict and other.strict)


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

    def __post_init__(self) -> None:
        if len(self.joints) == 0:
            raise InvalidModel("an arm needs at least one joint", pointer="joints")
        if len(self.joints) != len(self.bodies):
            raise InvalidModel(f"{len(self.joints)} joints but {len(self.bodies)} links",
                               pointer="links", joints=len(self.joints), links=len(self.bodies))
        object.__setattr__(self, "joints", tuple(self.joints))
        object.__setattr__(self, "bodies", tuple(self.bodies))
        object.__setattr__(self, "gravity", _finite(self.gravity, "arm", "gravity").reshape(3))
        object.__setattr__(self, "base", _finite(self.base, "arm", "base").reshape(4, 4))
        object.__setattr__(self, "tool", _finite(self.tool, "arm", "tool").reshape(4, 4))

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
