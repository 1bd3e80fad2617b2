"""One joint of an arm model: its transform and limits.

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

from dynamics import ranges
from dynamics.errors import InvalidModel

JointKind = Literal["revolute", "prismatic"]
JOINT_KINDS: tuple[str, ...] = ("revolute", "prismatic")


def finite(value: object, where: str, fld: str) -> np.ndarray:
    """``value`` as a float array; raises InvalidModel naming ``where/fld`` if
    any component is not finite."""
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InvalidModel(f"{where}: {fld} must be finite", pointer=f"{where}/{fld}",
                           field=fld, value=np.asarray(value, dtype=float).tolist())
    return arr


def skew(v: np.ndarray) -> np.ndarray:
    """3x3 cross-product matrix of a 3-vector."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


#: The robot's own limits: a plan request may tighten them, never widen them.
HARD_LIMITS: tuple[str, ...] = ("min_position", "max_position", "max_velocity", "max_effort")
#: Planning parameters, not properties of the robot (URDF carries none): a plan
#: request may set them freely.
SOFT_LIMITS: tuple[str, ...] = ("max_acceleration",)


@dataclass(frozen=True)
class JointLimits:
    """Per-joint bounds (rad or m, /s, /s², N·m or N).

    ``continuous``: a revolute joint without position limits (URDF
    ``continuous``); ``min_position``/``max_position`` are then a finite box
    chosen by phaseplan, not limits of the robot, so they are not hard.
    ``effort_known``: False when the description gave no effort limit (a DH row
    without ``max_effort``): ``max_effort`` is then a nominal value for reports,
    not the robot's, and torque-limited plans need the request to give one."""

    min_position: float
    max_position: float
    max_velocity: float
    max_acceleration: float
    max_effort: float
    continuous: bool = False
    effort_known: bool = True

    def hard(self) -> dict[str, bool]:
        """Which limits are the robot's (hard: a request may only tighten them) and
        which are planning parameters (soft): ``{position, velocity, acceleration,
        effort}``. Position is soft only for a continuous joint, effort where the
        description gave none."""
        return {"position": not self.continuous, "velocity": True, "acceleration": False,
                "effort": self.effort_known}

    def validate(self, where: str) -> None:
        """Positions ordered and within ``dynamics.ranges.POSITION``; velocity,
        acceleration and effort positive, finite and within their plausible
        magnitudes; raises InvalidModel at ``where/<field>`` with the value."""
        for fld in ("min_position", "max_position", "max_velocity", "max_acceleration",
                    "max_effort"):
            value = getattr(self, fld)
            if np.isnan(value):
                raise InvalidModel(f"{where}: {fld} is NaN", pointer=f"{where}/{fld}", field=fld)
        if not self.min_position <= self.max_position:
            raise InvalidModel(f"{where}: min_position {self.min_position} > max_position "
                               f"{self.max_position}", pointer=f"{where}/min_position",
                               min_position=self.min_position, max_position=self.max_position)
        for fld in ("min_position", "max_position"):
            ranges.within(getattr(self, fld), ranges.POSITION, f"{where}/{fld}",
                          f"{where}: {fld}", "rad or m")
        for fld, kind, unit in (("max_velocity", "velocity", "rad/s or m/s"),
                                ("max_acceleration", "acceleration", "rad/s² or m/s²"),
                                ("max_effort", "effort", "N·m or N")):
            value = getattr(self, fld)
            if not (value > 0 and np.isfinite(value)):
                raise InvalidModel(f"{where}: {fld} must be positive and finite, got {value}",
                                   pointer=f"{where}/{fld}", field=fld, value=value)
            ranges.between(value, ranges.LIMITS[kind], f"{where}/{fld}", f"{where}: {fld}",
                           unit)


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
        placement = finite(self.placement, where, "placement").reshape(4, 4)
        after = finite(self.after, where, "after").reshape(4, 4)
        axis = finite(self.axis, where, "axis").reshape(3)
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
