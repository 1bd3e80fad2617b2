"""URDF documents read safely (``parse``): elements to numbers, and the link/joint tree.

Used by :mod:`dynamics.robots.urdf` (see there for how the tree becomes an
arm). Every problem raises :class:`InvalidModel` with a pointer under
``/urdf`` naming the link or joint (``/urdf/joints/<name>/limit``, ...).
"""

from __future__ import annotations

from collections.abc import Sequence
from xml.etree.ElementTree import Element

import defusedxml.ElementTree as SafeET
import numpy as np
from defusedxml import DefusedXmlException

from dynamics import ranges
from dynamics.errors import InvalidModel
from dynamics.model import Body, JointLimits

MOVING = ("revolute", "continuous", "prismatic")
KINDS = (*MOVING, "fixed")
PTR = "/urdf"
#: JointLimits fields -> the <limit> attributes they come from.
URDF_ATTRIBUTE = {"min_position": "lower", "max_position": "upper", "max_velocity": "velocity",
                  "max_effort": "effort"}
CONTINUOUS_BOX = 2 * np.pi  # rad: the finite position box of a continuous joint (soft)


def bad(message: str, where: str = "", **values: object) -> InvalidModel:
    return InvalidModel(message, pointer=f"{PTR}{where}", **values)


def rpy_matrix(rpy: Sequence[float] | np.ndarray) -> np.ndarray:
    """URDF rotation Rz(yaw) Ry(pitch) Rx(roll), (3, 3)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def floats(text: str | None, count: int, where: str, default: str) -> np.ndarray:
    parts = (default if text is None else text).split()
    try:
        vals = np.array([float(p) for p in parts])
    except ValueError:
        raise bad(f"{where}: not a number: {text!r}", where, value=text) from None
    if vals.shape != (count,) or not np.all(np.isfinite(vals)):
        raise bad(f"{where}: expected {count} finite numbers, got {text!r}", where, value=text)
    return vals


def origin(elem: Element | None, where: str) -> np.ndarray:
    t = np.eye(4)
    if elem is not None:
        rpy = floats(elem.get("rpy"), 3, f"{where}/origin/rpy", "0 0 0")
        xyz = floats(elem.get("xyz"), 3, f"{where}/origin/xyz", "0 0 0")
        ranges.within(rpy, ranges.ANGLE, f"{PTR}{where}/origin/rpy", f"{where}: origin rpy",
                      "rad")
        ranges.within(xyz, ranges.LENGTH, f"{PTR}{where}/origin/xyz", f"{where}: origin xyz",
                      "m")
        t[:3, :3] = rpy_matrix(rpy)
        t[:3, 3] = xyz
    return t


def attr(elem: Element, name: str, where: str, default: str | None = None) -> float:
    text = elem.get(name, default)
    if text is None:
        raise bad(f"{where}: missing attribute {name!r}", f"{where}/{name}")
    return float(floats(text, 1, f"{where}/{name}", "0")[0])


def pseudo_inertia(link: Element) -> np.ndarray:
    """The link's 4x4 pseudo-inertia in its own frame (zero if no inertial)."""
    where = f"/links/{link.get('name')}"
    inertial = link.find("inertial")
    if inertial is None:
        return np.zeros((4, 4))
    mass_el, inertia_el = inertial.find("mass"), inertial.find("inertia")
    mass = 0.0 if mass_el is None else attr(mass_el, "value", f"{where}/mass")
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    if inertia_el is None:
        vals = [0.0] * 6
    else:
        vals = [attr(inertia_el, k, f"{where}/inertia", "0") for k in names]
    ixx, ixy, ixz, iyy, iyz, izz = vals
    local = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    t = origin(inertial.find("origin"), where)
    try:
        body = Body(mass, t[:3, 3], t[:3, :3] @ local @ t[:3, :3].T, name=str(link.get("name")))
    except InvalidModel as exc:
        raise bad(exc.message, f"{where}/{exc.values.get('field', 'inertial')}",
                   **exc.values) from None
    return body.pseudo_inertia()


def parse(text: str | bytes, max_bytes: int = 1_000_000) -> Tree:
    """The checked link/joint tree of URDF text; raises InvalidModel (pointer
    ``/urdf``) for oversize input, entities, DTDs, external references and
    malformed XML (``defusedxml``: nothing is fetched or expanded)."""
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
    return Tree(root)


class Tree:
    """Links and joints of a URDF document, checked to form a tree (one root link,
    one parent joint per link, no kinematic loop)."""

    def __init__(self, root: Element) -> None:
        if root.tag != "robot":
            raise bad(f"the document element must be <robot>, got <{root.tag}>")
        self.links = {str(e.get("name")): e for e in root.findall("link")}
        self.joints: dict[str, Element] = {}
        self.parent_joint: dict[str, str] = {}
        self.children: dict[str, list[str]] = {name: [] for name in self.links}
        for j in root.findall("joint"):
            self._add_joint(j)
        roots = [n for n in self.links if n not in self.parent_joint]
        if not roots:
            raise bad("kinematic loop: every link has a parent joint (no root link)", "/links")
        if len(roots) != 1:
            raise bad(f"a URDF arm needs exactly one root link, found {roots}", "/links",
                       roots=roots)
        self.root = roots[0]
        self.order = self._walk()  # every link, parents before children
        if len(self.order) != len(self.links):
            loop = sorted(set(self.links) - set(self.order))
            raise bad(f"kinematic loop: links {loop} form a cycle not connected to the root",
                       "/links", links=loop)

    def _walk(self) -> list[str]:
        order, stack = [], [self.root]
        while stack:
            link = stack.pop()
            order.append(link)
            stack.extend(self.child(j) for j in self.children[link])
        return order

    def _add_joint(self, j: Element) -> None:
        name = str(j.get("name"))
        where = f"/joints/{name}"
        kind = j.get("type")
        if kind not in KINDS:
            raise bad(f"joint {name!r}: unsupported type {kind!r} (supported: {KINDS})",
                       f"{where}/type", joint=name, type=kind)
        parent, child = j.find("parent"), j.find("child")
        pname = None if parent is None else parent.get("link")
        cname = None if child is None else child.get("link")
        for role, link in (("parent", pname), ("child", cname)):
            if link not in self.links:
                raise bad(f"joint {name!r}: unknown {role} link {link!r}", f"{where}/{role}",
                           joint=name, link=link)
        if name in self.joints:
            raise bad(f"duplicate joint name {name!r}", where, joint=name)
        if cname in self.parent_joint:
            raise bad(f"kinematic loop: link {cname!r} has two parent joints "
                       f"({self.parent_joint[str(cname)]!r} and {name!r}; not a tree)", where,
                       joint=name, link=cname)
        self.joints[name] = j
        self.parent_joint[str(cname)] = name
        self.children[str(pname)].append(name)

    def child(self, joint: str) -> str:
        return str(self.joints[joint].find("child").get("link"))  # type: ignore[union-attr]

    def parent(self, joint: str) -> str:
        return str(self.joints[joint].find("parent").get("link"))  # type: ignore[union-attr]

    def kind(self, joint: str) -> str:
        return str(self.joints[joint].get("type"))

    def path(self, top: str, bottom: str) -> list[str] | None:
        """Joint names from link ``top`` down to link ``bottom``; None if ``bottom``
        is not ``top`` or below it."""
        path, link = [], bottom
        while link != top:
            if link == self.root:
                return None
            path.append(self.parent_joint[link])
            link = self.parent(path[-1])
        return path[::-1]

    def mimic(self, joint: str) -> tuple[str, float, float] | None:
        """(leader joint, multiplier, offset) of a ``<mimic>`` joint, else None."""
        elem = self.joints[joint].find("mimic")
        if elem is None:
            return None
        where = f"/joints/{joint}/mimic"
        leader = str(elem.get("joint"))
        if leader not in self.joints:
            raise bad(f"joint {joint!r} mimics unknown joint {leader!r}", where, joint=joint,
                       leader=leader)
        return (leader, attr(elem, "multiplier", where, "1"), attr(elem, "offset", where, "0"))


def velocity(j: Element, name: str) -> float:
    """The ``<limit velocity=>`` of a moving joint (rad/s or m/s), checked later."""
    lim = j.find("limit")
    return 0.0 if lim is None else attr(lim, "velocity", f"/joints/{name}/limit", "0")


def limits(j: Element, name: str, accel: float) -> JointLimits:
    """A moving joint's limits: URDF ``lower``/``upper`` (a continuous joint gets the
    finite box ±``CONTINUOUS_BOX``, marked continuous), ``velocity``, ``effort``, and
    ``accel`` (URDF has none)."""
    kind = j.get("type")
    where = f"/joints/{name}/limit"
    lim = j.find("limit")
    if lim is None:
        raise bad(f"joint {name!r}: a {kind} joint needs <limit velocity= effort=>", where,
                   joint=name)
    if kind == "continuous":
        lo, hi = -CONTINUOUS_BOX, CONTINUOUS_BOX
    else:
        lo, hi = attr(lim, "lower", where, "0"), attr(lim, "upper", where, "0")
    vel, eff = attr(lim, "velocity", where), attr(lim, "effort", where)
    limits = JointLimits(lo, hi, vel, accel, eff, continuous=kind == "continuous")
    try:
        limits.validate(f"joints/{name}")
    except InvalidModel as exc:  # at the URDF attribute when there is one
        sub = URDF_ATTRIBUTE.get(str(exc.values.get("field")), "")
        raise bad(f"joint {name!r}: {exc.message.split(': ', 1)[-1]}",
                  f"{where}/{sub}" if sub else where, **exc.values) from None
    return limits


def fixed_transform(tree: Tree, name: str, value: float = 0.0) -> np.ndarray:
    """The constant transform of a fixed joint, or of a moving joint held at
    ``value`` (rad or m): origin · motion(value)."""
    j = tree.joints[name]
    t = origin(j.find("origin"), f"/joints/{name}")
    kind = j.get("type")
    if kind == "fixed":
        return t
    return t @ motion(kind, axis(j, name), value)


def position_range(tree: Tree, name: str) -> tuple[float, float]:
    """A moving joint's position range (±inf for a continuous joint)."""
    j = tree.joints[name]
    if j.get("type") == "continuous":
        return -np.inf, np.inf
    lim = j.find("limit")
    where = f"/joints/{name}/limit"
    if lim is None:
        raise bad(f"joint {name!r}: a {j.get('type')} joint needs <limit>", where, joint=name)
    return attr(lim, "lower", where, "0"), attr(lim, "upper", where, "0")


def axis(j: Element, name: str) -> np.ndarray:
    elem = j.find("axis")
    axis = floats(None if elem is None else elem.get("xyz"), 3, f"/joints/{name}/axis",
                   "1 0 0")
    if np.linalg.norm(axis) < 1e-12:
        raise bad(f"joint {name!r}: zero axis", f"/joints/{name}/axis", joint=name)
    return axis / np.linalg.norm(axis)


def motion(kind: str | None, axis: np.ndarray, q: float) -> np.ndarray:
    m = np.eye(4)
    if kind == "prismatic":
        m[:3, 3] = q * axis
    else:
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        m[:3, :3] = np.eye(3) + np.sin(q) * k + (1 - np.cos(q)) * k @ k
    return m
