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
from xml.etree.ElementTree import Element

import defusedxml.ElementTree as SafeET
import numpy as np
from defusedxml import DefusedXmlException

from dynamics.errors import InvalidModel
from dynamics.model import Arm, Body, Joint, JointLimits

UR5_ACCELERATION = (8.0, 8.0, 8.0, 12.0, 12.0, 12.0)  # rad/s², nominal
PANDA_ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)  # rad/s², Franka
DEFAULT_ACCELERATION = 10.0  # rad/s² or m/s², user uploads
MOVING = ("revolute", "continuous", "prismatic")
KINDS = (*MOVING, "fixed")
_PTR = "/urdf"


def _bad(message: str, where: str = "", **values: object) -> InvalidModel:
    return InvalidModel(message, pointer=f"{_PTR}{where}", **values)


def robots_dir() -> Path:
    """The ``example-robot-data`` robots folder of this interpreter."""
    rel = Path("share") / "example-robot-data" / "robots"
    for base in (Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix",
                 Path(sysconfig.get_paths()["platlib"]) / "cmeel.prefix", Path(sys.prefix)):
        if (base / rel).is_dir():
            return base / rel
    raise InvalidModel("example-robot-data is not installed (no share/example-robot-data)",
                       pointer="/robot")


def rpy_matrix(rpy: Sequence[float] | np.ndarray) -> np.ndarray:
    """URDF rotation Rz(yaw) Ry(pitch) Rx(roll), (3, 3)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _floats(text: str | None, count: int, where: str, default: str) -> np.ndarray:
    parts = (default if text is None else text).split()
    try:
        vals = np.array([float(p) for p in parts])
    except ValueError:
        raise _bad(f"{where}: not a number: {text!r}", where, value=text) from None
    if vals.shape != (count,) or not np.all(np.isfinite(vals)):
        raise _bad(f"{where}: expected {count} finite numbers, got {text!r}", where, value=text)
    return vals


def _origin(elem: Element | None, where: str) -> np.ndarray:
    t = np.eye(4)
    if elem is not None:
        t[:3, :3] = rpy_matrix(_floats(elem.get("rpy"), 3, f"{where}/origin/rpy", "0 0 0"))
        t[:3, 3] = _floats(elem.get("xyz"), 3, f"{where}/origin/xyz", "0 0 0")
    return t


def _attr(elem: Element, name: str, where: str, default: str | None = None) -> float:
    text = elem.get(name, default)
    if text is None:
        raise _bad(f"{where}: missing attribute {name!r}", f"{where}/{name}")
    return float(_floats(text, 1, f"{where}/{name}", "0")[0])


def _pseudo_inertia(link: Element) -> np.ndarray:
    """The link's 4x4 pseudo-inertia in its own frame (zero if no inertial)."""
    where = f"/links/{link.get('name')}"
    inertial = link.find("inertial")
    if inertial is None:
        return np.zeros((4, 4))
    mass_el, inertia_el = inertial.find("mass"), inertial.find("inertia")
    mass = 0.0 if mass_el is None else _attr(mass_el, "value", f"{where}/mass")
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    if inertia_el is None:
        vals = [0.0] * 6
    else:
        vals = [_attr(inertia_el, k, f"{where}/inertia", "0") for k in names]
    ixx, ixy, ixz, iyy, iyz, izz = vals
    local = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    t = _origin(inertial.find("origin"), where)
    try:
        body = Body(mass, t[:3, 3], t[:3, :3] @ local @ t[:3, :3].T, name=str(link.get("name")))
    except InvalidModel as exc:
        raise _bad(exc.message, f"{where}/{exc.values.get('field', 'inertial')}",
                   **exc.values) from None
    return body.pseudo_inertia()


class _Tree:
    """Links and joints of a URDF document, checked to form a tree."""

    def __init__(self, root: Element) -> None:
        if root.tag != "robot":
            raise _bad(f"the document element must be <robot>, got <{root.tag}>")
        self.links = {str(e.get("name")): e for e in root.findall("link")}
        self.joints: dict[str, Element] = {}
        self.parent_joint: dict[str, str] = {}
        self.children: dict[str, list[str]] = {name: [] for name in self.links}
        for j in root.findall("joint"):
            self._add_joint(j)
        roots = [n for n in self.links if n not in self.parent_joint]
        if len(roots) != 1:
            raise _bad(f"a URDF arm needs exactly one root link, found {roots}", "/links",
                       roots=roots)
        self.root = roots[0]
        seen, stack = set(), [self.root]
        while stack:
            link = stack.pop()
            seen.add(link)
            stack.extend(self.child(j) for j in self.children[link])
        if len(seen) != len(self.links):
            raise _bad("links not connected to the root (a cycle?): "
                       f"{sorted(set(self.links) - seen)}", "/links")

    def _add_joint(self, j: Element) -> None:
        name = str(j.get("name"))
        where = f"/joints/{name}"
        kind = j.get("type")
        if kind not in KINDS:
            raise _bad(f"joint {name!r}: unsupported type {kind!r} (supported: {KINDS})",
                       f"{where}/type", joint=name, type=kind)
        parent, child = j.find("parent"), j.find("child")
        pname = None if parent is None else parent.get("link")
        cname = None if child is None else child.get("link")
        for role, link in (("parent", pname), ("child", cname)):
            if link not in self.links:
                raise _bad(f"joint {name!r}: unknown {role} link {link!r}", f"{where}/{role}",
                           joint=name, link=link)
        if name in self.joints:
            raise _bad(f"duplicate joint name {name!r}", where, joint=name)
        if cname in self.parent_joint:
            raise _bad(f"link {cname!r} has two parent joints (not a tree)", where,
                       joint=name, link=cname)
        self.joints[name] = j
        self.parent_joint[str(cname)] = name
        self.children[str(pname)].append(name)

    def child(self, joint: str) -> str:
        return str(self.joints[joint].find("child").get("link"))  # type: ignore[union-attr]

    def parent(self, joint: str) -> str:
        return str(self.joints[joint].find("parent").get("link"))  # type: ignore[union-attr]

    def moving(self, joint: str, locked: Sequence[str]) -> bool:
        return self.joints[joint].get("type") in MOVING and joint not in locked

    def has_moving(self, link: str, locked: Sequence[str]) -> bool:
        return any(self.moving(j, locked) or self.has_moving(self.child(j), locked)
                   for j in self.children[link])

    def chain(self, tool_link: str | None, locked: Sequence[str]) -> list[str]:
        """Joint names from the root to the tool link (or to the last moving joint)."""
        if tool_link is not None:
            if tool_link not in self.links:
                raise _bad(f"unknown tool link {tool_link!r}", "/tool_link", link=tool_link)
            path, link = [], tool_link
            while link != self.root:
                path.append(self.parent_joint[link])
                link = self.parent(path[-1])
            return path[::-1]
        path, link = [], self.root
        while True:
            branches = [j for j in self.children[link]
                        if self.moving(j, locked) or self.has_moving(self.child(j), locked)]
            if not branches:
                return path
            if len(branches) > 1:
                raise _bad(f"not a single serial chain: link {link!r} carries moving "
                           f"branches {branches}", f"/joints/{branches[1]}", joints=branches)
            path.append(branches[0])
            link = self.child(branches[0])


def _limits(j: Element, name: str, accel: float) -> JointLimits:
    kind = j.get("type")
    where = f"/joints/{name}/limit"
    lim = j.find("limit")
    if lim is None:
        raise _bad(f"joint {name!r}: a {kind} joint needs <limit velocity= effort=>", where,
                   joint=name)
    if kind == "continuous":
        lo, hi = -2 * np.pi, 2 * np.pi
    else:
        lo, hi = _attr(lim, "lower", where, "0"), _attr(lim, "upper", where, "0")
    vel, eff = _attr(lim, "velocity", where), _attr(lim, "effort", where)
    limits = JointLimits(lo, hi, vel, accel, eff)
    try:
        limits.validate(f"joints/{name}")
    except InvalidModel as exc:
        raise _bad(f"joint {name!r}: {exc.message}", where, **exc.values) from None
    return limits


def _fixed_transform(tree: _Tree, name: str) -> np.ndarray:
    """The transform of a fixed or locked joint (locked at 0 clipped to its limits)."""
    j = tree.joints[name]
    t = _origin(j.find("origin"), f"/joints/{name}")
    kind = j.get("type")
    if kind == "fixed":
        return t
    lim = j.find("limit")
    lo = -np.inf if lim is None else _attr(lim, "lower", f"/joints/{name}/limit", "0")
    hi = np.inf if lim is None else _attr(lim, "upper", f"/joints/{name}/limit", "0")
    q = float(np.clip(0.0, lo, hi)) if kind != "continuous" else 0.0
    return t @ _motion(kind, _axis(j, name), q)


def _axis(j: Element, name: str) -> np.ndarray:
    elem = j.find("axis")
    axis = _floats(None if elem is None else elem.get("xyz"), 3, f"/joints/{name}/axis",
                   "1 0 0")
    if np.linalg.norm(axis) < 1e-12:
        raise _bad(f"joint {name!r}: zero axis", f"/joints/{name}/axis", joint=name)
    return axis / np.linalg.norm(axis)


def _motion(kind: str | None, axis: np.ndarray, q: float) -> np.ndarray:
    m = np.eye(4)
    if kind == "prismatic":
        m[:3, 3] = q * axis
    else:
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        m[:3, :3] = np.eye(3) + np.sin(q) * k + (1 - np.cos(q)) * k @ k
    return m


def _assemble(name: str, tree: _Tree, chain: list[str], locked: Sequence[str],
              accel: Sequence[float] | None, strict: bool) -> Arm:
    moving = [j for j in chain if tree.moving(j, locked)]
    if not moving:
        raise _bad("the chain to the tool link has no moving joint", "/joints")
    if accel is not None and len(accel) != len(moving):
        raise _bad(f"{len(accel)} acceleration limits for {len(moving)} joints", "/joints")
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
                placements[j] = t_link @ _origin(tree.joints[j].find("origin"), f"/joints/{j}")
                frames[child] = (index[j], np.eye(4))
            elif tree.moving(j, locked):
                raise _bad(f"not a single serial chain: moving joint {j!r} is off the chain "
                           "to the tool link", f"/joints/{j}", joint=j)
            else:
                frames[child] = (body, t_link @ _fixed_transform(tree, j))
            stack.append(child)
    pseudo = np.zeros((len(moving) + 1, 4, 4))
    for link, (body, t_link) in frames.items():
        pseudo[body] += t_link @ _pseudo_inertia(tree.links[link]) @ t_link.T
    joints, bodies = [], []
    for k, j in enumerate(moving):
        elem = tree.joints[j]
        kind = "prismatic" if elem.get("type") == "prismatic" else "revolute"
        a = DEFAULT_ACCELERATION if accel is None else accel[k]
        joints.append(Joint(j, kind, placements[j], _axis(elem, j), np.eye(4),  # type: ignore[arg-type]
                            _limits(elem, j, a)))
        child = tree.child(j)
        try:
            bodies.append(Body.from_pseudo_inertia(pseudo[k + 1], child, strict))
        except InvalidModel as exc:
            raise _bad(f"link {child!r}: {exc.message}", f"/links/{child}/inertial",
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
        raise _bad(f"URDF is {len(data)} bytes, more than the limit {max_bytes}", "",
                   size=len(data), limit=max_bytes)
    try:
        root = SafeET.fromstring(data, forbid_dtd=True)
    except DefusedXmlException as exc:
        raise _bad(f"URDF rejected: {type(exc).__name__} (entities, DTDs and external "
                   "references are not allowed)", "", reason=type(exc).__name__) from None
    except SafeET.ParseError as exc:
        raise _bad(f"URDF is not well-formed XML: {exc}", "", reason=str(exc)) from None
    tree = _Tree(root)
    for j in locked_joints:
        if j not in tree.joints:
            raise _bad(f"unknown locked joint {j!r}", "/locked_joints", joint=j)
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
