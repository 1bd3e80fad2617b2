"""URDF documents read safely: elements to numbers, and the link/joint tree.

Used by :mod:`dynamics.robots.urdf` (see there for how the tree becomes an
arm). Every problem raises :class:`InvalidModel` with a pointer under
``/urdf`` naming the link or joint (``/urdf/joints/<name>/limit``, ...).
"""

from __future__ import annotations

from collections.abc import Sequence
from xml.etree.ElementTree import Element

import numpy as np

from dynamics.errors import InvalidModel
from dynamics.model import Body, JointLimits

MOVING = ("revolute", "continuous", "prismatic")
KINDS = (*MOVING, "fixed")
PTR = "/urdf"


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
        t[:3, :3] = rpy_matrix(floats(elem.get("rpy"), 3, f"{where}/origin/rpy", "0 0 0"))
        t[:3, 3] = floats(elem.get("xyz"), 3, f"{where}/origin/xyz", "0 0 0")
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


class Tree:
    """Links and joints of a URDF document, checked to form a tree."""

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
        if len(roots) != 1:
            raise bad(f"a URDF arm needs exactly one root link, found {roots}", "/links",
                       roots=roots)
        self.root = roots[0]
        seen, stack = set(), [self.root]
        while stack:
            link = stack.pop()
            seen.add(link)
            stack.extend(self.child(j) for j in self.children[link])
        if len(seen) != len(self.links):
            raise bad("links not connected to the root (a cycle?): "
                       f"{sorted(set(self.links) - seen)}", "/links")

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
            raise bad(f"link {cname!r} has two parent joints (not a tree)", where,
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
                raise bad(f"unknown tool link {tool_link!r}", "/tool_link", link=tool_link)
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
                raise bad(f"not a single serial chain: link {link!r} carries moving "
                           f"branches {branches}", f"/joints/{branches[1]}", joints=branches)
            path.append(branches[0])
            link = self.child(branches[0])


def limits(j: Element, name: str, accel: float) -> JointLimits:
    kind = j.get("type")
    where = f"/joints/{name}/limit"
    lim = j.find("limit")
    if lim is None:
        raise bad(f"joint {name!r}: a {kind} joint needs <limit velocity= effort=>", where,
                   joint=name)
    if kind == "continuous":
        lo, hi = -2 * np.pi, 2 * np.pi
    else:
        lo, hi = attr(lim, "lower", where, "0"), attr(lim, "upper", where, "0")
    vel, eff = attr(lim, "velocity", where), attr(lim, "effort", where)
    limits = JointLimits(lo, hi, vel, accel, eff)
    try:
        limits.validate(f"joints/{name}")
    except InvalidModel as exc:
        raise bad(f"joint {name!r}: {exc.message}", where, **exc.values) from None
    return limits


def fixed_transform(tree: Tree, name: str) -> np.ndarray:
    """The transform of a fixed or locked joint (locked at 0 clipped to its limits)."""
    j = tree.joints[name]
    t = origin(j.find("origin"), f"/joints/{name}")
    kind = j.get("type")
    if kind == "fixed":
        return t
    lim = j.find("limit")
    lo = -np.inf if lim is None else attr(lim, "lower", f"/joints/{name}/limit", "0")
    hi = np.inf if lim is None else attr(lim, "upper", f"/joints/{name}/limit", "0")
    q = float(np.clip(0.0, lo, hi)) if kind != "continuous" else 0.0
    return t @ motion(kind, axis(j, name), q)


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
