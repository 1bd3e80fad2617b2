"""Arms from standard Denavit–Hartenberg tables.

``A_i = Rz(theta) · Tz(d) · Tx(a) · Rx(alpha)``; the paper's s_i is ``d``.
Revolute: q = theta (``theta`` in the table is an offset added to q).
Prismatic: q = d (``d`` in the table is an offset added to q).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from dynamics.model import Arm, Body, Drive, Joint, JointLimits


def rot_x(alpha: float) -> np.ndarray:
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(theta: float) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x: float, y: float, z: float) -> np.ndarray:
    t = np.eye(4)
    t[:3, 3] = (x, y, z)
    return t


@dataclass(frozen=True)
class DHLink:
    """One row of a DH table with the link's inertial data and limits."""

    kind: str  # "revolute" | "prismatic"
    a: float
    d: float
    alpha: float
    theta: float = 0.0
    mass: float = 0.0
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[float, ...] = (0.0, 0.0, 0.0)  # (Ixx, Iyy, Izz) or 9 values
    limits: JointLimits | None = None
    drive: Drive = field(default_factory=Drive)
    name: str = ""


def dh_joint(link: DHLink, name: str, limits: JointLimits) -> Joint:
    """The Joint whose A(q) is the DH transform of ``link`` at joint value q."""
    z = np.array([0.0, 0.0, 1.0])
    if link.kind == "revolute":
        # Rz(theta0 + q) Tz(d) Tx(a) Rx(alpha): the offset is a placement about z.
        placement = rot_z(link.theta)
        after = trans(0, 0, link.d) @ trans(link.a, 0, 0) @ rot_x(link.alpha)
    else:
        # Rz(theta) Tz(d0 + q) Tx(a) Rx(alpha) = Tz(d0) Tz(q) Rz(theta) Tx(a) Rx(alpha).
        placement = trans(0, 0, link.d)
        after = rot_z(link.theta) @ trans(link.a, 0, 0) @ rot_x(link.alpha)
    return Joint(name, link.kind, placement, z, after, limits, link.drive)  # type: ignore[arg-type]


def arm_from_dh(name: str, links: Sequence[DHLink], *, gravity: Sequence[float] = (0, 0, -9.81),
                tool: np.ndarray | None = None, base: np.ndarray | None = None,
                spherical_wrist: bool = False, strict: bool = True) -> Arm:
    """Build an :class:`Arm` from DH rows (validated; raises InvalidModel)."""
    joints, bodies = [], []
    for i, link in enumerate(links):
        jname = link.name or f"joint{i + 1}"
        limits = link.limits or JointLimits(-np.pi, np.pi, 2.0, 5.0, 100.0)
        joints.append(dh_joint(link, jname, limits))
        bodies.append(Body(link.mass, np.array(link.com), np.array(link.inertia),
                           name=f"link{i + 1}", strict=strict))
    return Arm(name, tuple(joints), tuple(bodies), np.asarray(gravity, dtype=float),
               np.eye(4) if base is None else base, np.eye(4) if tool is None else tool,
               source="dh", spherical_wrist=spherical_wrist)
