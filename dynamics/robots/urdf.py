"""Serial arms from URDF, parsed here (``defusedxml``), not by Pinocchio.

The kinematic tree is reduced to one serial chain from the base link to the
tool link (:mod:`dynamics.robots.urdf_chain` chooses it; other moving joints
are locked or do not affect the arm):

* every revolute/continuous/prismatic joint on the chain becomes a
  :class:`~dynamics.model.Joint` with ``placement`` = the fixed transforms met
  since the previous moving joint · the joint's ``origin`` (xyz, rpy), its
  ``axis`` and ``after = I`` — so link frame i is the URDF frame of the
  child link of moving joint i, and frame 0 is the base link's frame;
* fixed joints and *locked* moving joints (held at their given value) are
  merged into the next joint's placement, or into the arm's ``tool`` after
  the last moving joint;
* every link's ``<inertial>`` (origin xyz/rpy, mass, ixx..izz) becomes part
  of the body of the nearest moving joint above it, in that joint's child
  link frame (pseudo-inertias add: J' = T J Tᵀ). Links fixed to the base do
  not move and are ignored;
* gravity is (0, 0, -9.81) m/s² in the root link's frame, expressed in the
  base link's frame;
* meshes (``package://`` or any URI), visuals, collisions, transmissions and
  gazebo tags are ignored: never opened, never fetched.

URDF limits: ``lower``/``upper``, ``velocity`` and ``effort`` (hard: a plan
request may only tighten them). A continuous joint has no position limits; it
gets the finite box ±2π (``urdf_tree.CONTINUOUS_BOX``), marked continuous, so
its position limits are soft. URDF has no acceleration limit, so defaults are
stated here (accelerations are soft: every request may set them):

* UR5: (8, 8, 8, 12, 12, 12) rad/s² — NOMINAL phaseplan test values (Universal
  Robots publishes no per-joint figure in the URDF);
* Panda: (15, 7.5, 10, 12.5, 15, 20, 20) rad/s² — Franka's published
  per-joint maxima (libfranka);
* user uploads: the upload's ``max_acceleration``, else per joint its velocity
  limit / ``DEFAULT_RAMP_TIME`` (0.25 s to full speed; nominal, not vendor data).

The built-in files come from PyPI ``example-robot-data`` (installed into the
interpreter's prefix, under ``share/example-robot-data/robots``).
"""

from __future__ import annotations

import sys
import sysconfig
from collections.abc import Mapping, Sequence
from functools import cache
from pathlib import Path

import numpy as np

from dynamics.errors import InvalidModel
from dynamics.model import Arm, Body, Joint
from dynamics.robots import urdf_chain, urdf_tree
from dynamics.robots.urdf_chain import Chain, carried_joint_error
from dynamics.robots.urdf_tree import (
    MOVING,
    Tree,
    axis,
    bad,
    fixed_transform,
    limits,
    origin,
    pseudo_inertia,
    velocity,
)

UR5_ACCELERATION = (8.0, 8.0, 8.0, 12.0, 12.0, 12.0)  # rad/s², nominal
PANDA_ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)  # rad/s², Franka
DEFAULT_RAMP_TIME = 0.25  # s: default acceleration = velocity limit / this (user uploads)
GRAVITY = np.array([0.0, 0.0, -9.81])  # m/s², in the URDF's root frame


def robots_dir() -> Path:
    """The ``example-robot-data`` robots folder of this interpreter."""
    rel = Path("share") / "example-robot-data" / "robots"
    for base in (Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix",
                 Path(sysconfig.get_paths()["platlib"]) / "cmeel.prefix", Path(sys.prefix)):
        if (base / rel).is_dir():
            return base / rel
    raise InvalidModel("example-robot-data is not installed (no share/example-robot-data)",
                       pointer="/robot")


Frames = dict[str, tuple[int, np.ndarray]]


def _bodies(tree: Tree, chain: Chain) -> tuple[dict[str, np.ndarray], Frames]:
    """Walk the tree below the base: the placement of every moving joint of the chain
    (fixed and held transforms since the previous one · its origin) and, for every
    link that moves with the arm, (body index, transform in that body's frame).
    Links fixed to the base are body 0; what hangs off them through other moving
    joints (another arm) is skipped."""
    index = {j: k + 1 for k, j in enumerate(chain.moving)}
    frames: Frames = {chain.base_link: (0, np.eye(4))}
    placements: dict[str, np.ndarray] = {}
    stack = [chain.base_link]
    while stack:
        link = stack.pop()
        body, t_link = frames[link]
        for j in tree.children[link]:
            child = tree.child(j)
            if j in index:
                placements[j] = t_link @ origin(tree.joints[j].find("origin"), f"/joints/{j}")
                frames[child] = (index[j], np.eye(4))
            elif tree.kind(j) in MOVING and j not in chain.held:
                if body > 0:
                    raise carried_joint_error(tree, j, chain)
                continue  # moves only parts fixed to the base: no effect on the arm
            else:
                frames[child] = (body, t_link @ fixed_transform(tree, j, chain.held.get(j, 0.0)))
            stack.append(child)
    return placements, frames


def _accelerations(tree: Tree, chain: Chain,
                   accel: Sequence[float] | Mapping[str, float] | None) -> list[float]:
    """Per moving joint: given (a list in chain order or {joint: value}), else the
    joint's velocity limit / ``DEFAULT_RAMP_TIME``."""
    if accel is not None and not isinstance(accel, Mapping):
        if len(accel) != len(chain.moving):
            raise InvalidModel(f"{len(accel)} acceleration limits for {len(chain.moving)} "
                               f"joints {list(chain.moving)}", pointer="/max_acceleration",
                               given=len(accel), joints=list(chain.moving))
        return [float(a) for a in accel]
    given = dict(accel or {})
    for name in given:
        if name not in chain.moving:
            raise InvalidModel(f"max_acceleration names {name!r}, not a moving joint of the "
                               f"chain {list(chain.moving)}", pointer=f"/max_acceleration/{name}",
                               joint=name, joints=list(chain.moving))
    return [float(given[j]) if j in given
            else velocity(tree.joints[j], j) / DEFAULT_RAMP_TIME for j in chain.moving]


def _assemble(name: str, tree: Tree, chain: Chain,
              accel: Sequence[float] | Mapping[str, float] | None, strict: bool) -> Arm:
    placements, frames = _bodies(tree, chain)
    accels = _accelerations(tree, chain, accel)
    pseudo = np.zeros((len(chain.moving) + 1, 4, 4))
    for link, (body, t_link) in frames.items():  # body 0 (fixed to the base): checked only
        pseudo[body] += t_link @ pseudo_inertia(tree.links[link]) @ t_link.T
    joints, bodies = [], []
    for k, j in enumerate(chain.moving):
        elem = tree.joints[j]
        kind = "prismatic" if elem.get("type") == "prismatic" else "revolute"
        joints.append(Joint(j, kind, placements[j], axis(elem, j), np.eye(4),  # type: ignore[arg-type]
                            limits(elem, j, accels[k])))
        child = tree.child(j)
        try:
            bodies.append(Body.from_pseudo_inertia(pseudo[k + 1], child, strict))
        except InvalidModel as exc:
            raise bad(f"link {child!r}: {exc.message}", f"/links/{child}/inertial",
                       **exc.values) from None
    return Arm(name, tuple(joints), tuple(bodies), gravity=_gravity(tree, chain),
               base=np.eye(4), tool=frames[chain.tool_link][1], source="urdf",
               spherical_wrist=False)


def _gravity(tree: Tree, chain: Chain) -> np.ndarray:
    """(0, 0, -9.81) m/s² of the root frame, in the base link's frame."""
    t = np.eye(4)
    for j in tree.path(tree.root, chain.base_link) or []:
        t = t @ fixed_transform(tree, j, chain.held.get(j, 0.0))
    return t[:3, :3].T @ GRAVITY


def load(name: str, text: str | bytes, *, base_link: str | None = None,
         tool_link: str | None = None, locked_joints: Mapping[str, float] | None = None,
         accelerations: Sequence[float] | Mapping[str, float] | None = None,
         max_bytes: int = 1_000_000, max_dof: int | None = None,
         strict: bool = True) -> tuple[Arm, Chain]:
    """The arm and the chain chosen for it (see :func:`arm_from_urdf_string`)."""
    tree = urdf_tree.parse(text, max_bytes)
    chain = urdf_chain.choose(tree, base_link, tool_link, locked_joints, max_dof)
    return _assemble(name, tree, chain, accelerations, strict), chain


def arm_from_urdf_string(name: str, text: str | bytes, *, base_link: str | None = None,
                         tool_link: str | None = None,
                         locked_joints: Mapping[str, float] | None = None,
                         accelerations: Sequence[float] | Mapping[str, float] | None = None,
                         max_bytes: int = 1_000_000, max_dof: int | None = None,
                         strict: bool = True) -> Arm:
    """An :class:`Arm` from URDF text (user uploads and the built-ins).

    The chain runs from ``base_link`` (default: the root link; the arm's frame
    and the hand coordinates are this link's frame, gravity (0, 0, -9.81) m/s²
    of the root frame is expressed in it) to ``tool_link`` (the hand frame;
    default: the child link of the last moving joint). ``locked_joints``
    {name: value} (rad or m) hold moving joints, e.g. fingers
    (:mod:`dynamics.robots.urdf_chain`). ``accelerations``: rad/s² or m/s² per
    moving joint, a list in chain order or {joint: value}; default the joint's
    velocity limit / ``DEFAULT_RAMP_TIME``. ``max_dof``: the most moving joints
    accepted. Raises InvalidModel (pointer ``/urdf/...``, ``/tool_link``,
    ``/base_link``, ``/locked_joints/<name>``, ``/max_acceleration``) for
    oversize input, entity or DTD tricks, malformed XML, unsupported joint
    types, kinematic loops, bad chains and invalid numbers or inertias.
    Meshes, visuals, collisions, transmissions and gazebo tags are never read."""
    return load(name, text, base_link=base_link, tool_link=tool_link,
                locked_joints=locked_joints, accelerations=accelerations,
                max_bytes=max_bytes, max_dof=max_dof, strict=strict)[0]


def arm_from_urdf_file(name: str, path: Path | str, **kwargs: object) -> Arm:
    """:func:`arm_from_urdf_string` on a file (same keyword arguments)."""
    return arm_from_urdf_string(name, Path(path).read_bytes(), **kwargs)  # type: ignore[arg-type]


UR5_URDF = "ur_description/urdf/ur5_robot.urdf"
PANDA_URDF = "panda_description/urdf/panda.urdf"


UR5_TOOL = "tool0"
PANDA_LOCKED = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}  # m: closed


@cache
def builtin(name: str) -> tuple[Arm, Chain]:
    """The built-in URDF arms with their chains: ``ur5`` (6 joints, hand frame
    ``tool0``) and ``panda`` (the 7-joint arm, fingers locked closed, hand frame
    ``panda_hand_tcp``, else ``panda_hand`` in older files)."""
    if name == "ur5":
        return load("ur5", (robots_dir() / UR5_URDF).read_bytes(), tool_link=UR5_TOOL,
                    accelerations=UR5_ACCELERATION, max_bytes=10_000_000)
    if name != "panda":
        raise KeyError(name)
    text = (robots_dir() / PANDA_URDF).read_bytes()
    tool = "panda_hand_tcp" if b'"panda_hand_tcp"' in text else "panda_hand"
    return load("panda", text, tool_link=tool, locked_joints=PANDA_LOCKED,
                accelerations=PANDA_ACCELERATION, max_bytes=10_000_000)


def build_ur5() -> Arm:
    """UR5 (example-robot-data), 6 joints, hand frame ``tool0``."""
    return builtin("ur5")[0]


def build_panda() -> Arm:
    """Franka Panda (example-robot-data), fingers locked (closed)."""
    return builtin("panda")[0]
