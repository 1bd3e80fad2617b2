"""Serial arms from URDF, parsed here (``defusedxml``), not by Pinocchio.

The kinematic tree is reduced to one serial chain from the root link to the
tool link:

* every revolute/continuous/prismatic joint on the chain becomes a
  :class:`~dynamics.model.Joint` with ``placement`` = the fixed transforms met
  since the previous moving joint · the joint's ``origin`` (xyz, rpy), its
  ``axis`` and ``after = I`` — so link frame i is the URDF frame of the
  child link of moving joint i;
* fixed joints (and *locked* moving joints, frozen at 0 clipped into their
  limits) are merged into the next joint's placement, or into the arm's
  ``tool`` after the last moving joint;
* every link's ``<inertial>`` (origin xyz/rpy, mass, ixx..izz) becomes part
  of the body of the nearest moving joint above it, in that joint's child
  link frame (pseudo-inertias add: J' = T J Tᵀ). Links fixed to the root do
  not move and are ignored;
* meshes, visuals, collisions, transmissions and gazebo tags are ignored.

URDF limits: ``lower``/``upper`` (continuous joints get ±2π so the position
box stays finite; a request can override it), ``velocity`` and ``effort``.
URDF has no acceleration limit, so defaults are stated here:

* UR5: (8, 8, 8, 12, 12, 12) rad/s² — NOMINAL phaseplan test values (Universal
  Robots publishes no per-joint figure in the URDF);
* Panda: (15, 7.5, 10, 12.5, 15, 20, 20) rad/s² — Franka's published
  per-joint maxima (libfranka);
* user uploads: ``DEFAULT_ACCELERATION`` (10 rad/s² or m/s²) per joint.

The built-in files come from PyPI ``example-robot-data`` (installed into the
interpreter's prefix, under ``share/example-robot-data/robots``).
"""

from __future__ import annotations

import sys
import sysconfig
from collections.abc import Sequence
from functools import cache
from pathlib import Path

import defusedxml.ElementTree as SafeET
import numpy as np
from defusedxml import DefusedXmlException

from dynamics.errors import InvalidModel
from dynamics.model import Arm, Body, Joint
from dynamics.robots.urdf_tree import (
    Tree,
    axis,
    bad,
    fixed_transform,
    limits,
    origin,
    pseudo_inertia,
)

UR5_ACCELERATION = (8.0, 8.0, 8.0, 12.0, 12.0, 12.0)  # rad/s², nominal
PANDA_ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)  # rad/s², Franka
DEFAULT_ACCELERATION = 10.0  # rad/s² or m/s², user uploads


def robots_dir() -> Path:
    """The ``example-robot-data`` robots folder of this interpreter."""
    rel = Path("share") / "example-robot-data" / "robots"
    for base in (Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix",
                 Path(sysconfig.get_paths()["platlib"]) / "cmeel.prefix", Path(sys.prefix)):
        if (base / rel).is_dir():
            return base / rel
    raise InvalidModel("example-robot-data is not installed (no share/example-robot-data)",
                       pointer="/robot")


def _assemble(name: str, tree: Tree, chain: list[str], locked: Sequence[str],
              accel: Sequence[float] | None, strict: bool) -> Arm:
    moving = [j for j in chain if tree.moving(j, locked)]
    if not moving:
        raise bad("the chain to the tool link has no moving joint", "/joints")
    if accel is not None and len(accel) != len(moving):
        raise bad(f"{len(accel)} acceleration limits for {len(moving)} joints", "/joints")
    index = {j: k + 1 for k, j in enumerate(moving)}
    # Walk the whole tree: each link -> (body index, transform from that body's frame).
    frames: dict[str, tuple[int, np.ndarray]] = {tree.root: (0, np.eye(4))}
    placements: dict[str, np.ndarray] = {}
    stack = [tree.root]
    while stack:
        link = stack.pop()
        body, t_link = frames[link]
        for j in tree.children[link]:
            child = tree.child(j)
            if j in index:
                placements[j] = t_link @ origin(tree.joints[j].find("origin"), f"/joints/{j}")
                frames[child] = (index[j], np.eye(4))
            elif tree.moving(j, locked):
                raise bad(f"not a single serial chain: moving joint {j!r} is off the chain "
                           "to the tool link", f"/joints/{j}", joint=j)
            else:
                frames[child] = (body, t_link @ fixed_transform(tree, j))
            stack.append(child)
    pseudo = np.zeros((len(moving) + 1, 4, 4))
    for link, (body, t_link) in frames.items():
        pseudo[body] += t_link @ pseudo_inertia(tree.links[link]) @ t_link.T
    joints, bodies = [], []
    for k, j in enumerate(moving):
        elem = tree.joints[j]
        kind = "prismatic" if elem.get("type") == "prismatic" else "revolute"
        a = DEFAULT_ACCELERATION if accel is None else accel[k]
        joints.append(Joint(j, kind, placements[j], axis(elem, j), np.eye(4),  # type: ignore[arg-type]
                            limits(elem, j, a)))
        child = tree.child(j)
        try:
            bodies.append(Body.from_pseudo_inertia(pseudo[k + 1], child, strict))
        except InvalidModel as exc:
            raise bad(f"link {child!r}: {exc.message}", f"/links/{child}/inertial",
                       **exc.values) from None
    tool = frames[tree.child(chain[-1])][1]
    return Arm(name, tuple(joints), tuple(bodies), base=np.eye(4), tool=tool, source="urdf",
               spherical_wrist=False)


def arm_from_urdf_string(name: str, text: str | bytes, *, tool_link: str | None = None,
                         locked_joints: Sequence[str] = (),
                         accelerations: Sequence[float] | None = None,
                         max_bytes: int = 1_000_000, strict: bool = True) -> Arm:
    """An :class:`Arm` from URDF text (user uploads and the built-ins).

    ``tool_link``: the hand frame (default: the child link of the last moving
    joint). ``locked_joints``: moving joints frozen at 0 (clipped into their
    limits), e.g. grippers. ``accelerations``: per moving joint (rad/s², m/s²;
    default ``DEFAULT_ACCELERATION``). Raises InvalidModel (pointer under
    ``/urdf``) for oversize input, entity or DTD tricks, malformed XML,
    unsupported joint types, non-trees, branching moving chains and invalid
    numbers or inertias."""
    data = text.encode() if isinstance(text, str) else bytes(text)
    if len(data) > max_bytes:
        raise bad(f"URDF is {len(data)} bytes, more than the limit {max_bytes}", "",
                   size=len(data), limit=max_bytes)
    try:
        root = SafeET.fromstring(data, forbid_dtd=True)
    except DefusedXmlException as exc:
        raise bad(f"URDF rejected: {type(exc).__name__} (entities, DTDs and external "
                   "references are not allowed)", "", reason=type(exc).__name__) from None
    except SafeET.ParseError as exc:
        raise bad(f"URDF is not well-formed XML: {exc}", "", reason=str(exc)) from None
    tree = Tree(root)
    for j in locked_joints:
        if j not in tree.joints:
            raise bad(f"unknown locked joint {j!r}", "/locked_joints", joint=j)
    chain = tree.chain(tool_link, locked_joints)
    return _assemble(name, tree, chain, locked_joints, accelerations, strict)


def arm_from_urdf_file(name: str, path: Path | str, **kwargs: object) -> Arm:
    """:func:`arm_from_urdf_string` on a file (same keyword arguments)."""
    return arm_from_urdf_string(name, Path(path).read_bytes(), **kwargs)  # type: ignore[arg-type]


UR5_URDF = "ur_description/urdf/ur5_robot.urdf"
PANDA_URDF = "panda_description/urdf/panda.urdf"


@cache
def build_ur5() -> Arm:
    """UR5 (example-robot-data), 6 joints, hand frame ``tool0``."""
    return arm_from_urdf_file("ur5", robots_dir() / UR5_URDF, tool_link="tool0",
                              accelerations=UR5_ACCELERATION, max_bytes=10_000_000)


@cache
def build_panda() -> Arm:
    """Franka Panda (example-robot-data), the 7-joint arm with the fingers
    locked (closed); hand frame ``panda_hand_tcp`` (else ``panda_hand``)."""
    path = robots_dir() / PANDA_URDF
    text = path.read_bytes()
    tool = "panda_hand_tcp" if b'"panda_hand_tcp"' in text else "panda_hand"
    return arm_from_urdf_string("panda", text, tool_link=tool,
                                locked_joints=("panda_finger_joint1", "panda_finger_joint2"),
                                accelerations=PANDA_ACCELERATION, max_bytes=10_000_000)
