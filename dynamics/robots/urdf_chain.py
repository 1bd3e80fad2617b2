"""Choosing the serial chain of a URDF tree: base link, tool link, locked joints.

A URDF is a tree (a hand with fingers, a two-arm torso); an arm is one path
in it, from ``base_link`` (default: the root link) down to ``tool_link``
(default: the child link of the last moving joint, when that is unambiguous).
Every moving joint that could change the arm's motion must be either on that
path or held at a value:

* ``locked_joints`` {name: value} (rad or m, within the joint's limits) hold
  moving joints, e.g. the fingers of a hand;
* a ``<mimic>`` joint whose leader is held follows it (multiplier · value +
  offset); a mimic joint that would follow a moving joint of the chain is
  refused (coupled joints are not supported): lock it;
* moving joints between the root and ``base_link`` must be locked (they
  decide where the base, and so gravity, points);
* moving joints that hang off a moving link of the chain (fingers below the
  tool link, a gripper) must be locked; those that hang off links fixed to the
  base (the other arm of a torso) are ignored with everything they carry.

Errors are :class:`InvalidModel` with pointers into the upload body:
``/base_link``, ``/tool_link``, ``/locked_joints/<name>``, ``/urdf/joints/...``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from dynamics.errors import InvalidModel
from dynamics.robots.urdf_tree import MOVING, Tree, bad, position_range


@dataclass(frozen=True)
class Chain:
    """The chosen path: ``joints`` from ``base_link`` to ``tool_link`` (fixed and
    moving), ``moving`` (the arm's joints, in order) and ``held`` (every joint
    held at a value: locked ones and the mimic joints following them)."""

    base_link: str
    tool_link: str
    joints: tuple[str, ...]
    moving: tuple[str, ...]
    held: Mapping[str, float] = field(default_factory=dict)


def _check_locks(tree: Tree, locked: Mapping[str, float]) -> dict[str, float]:
    out = {}
    for name, value in locked.items():
        where = f"/locked_joints/{name}"
        if name not in tree.joints:
            raise InvalidModel(f"unknown locked joint {name!r}", pointer=where, joint=name)
        if tree.kind(name) not in MOVING:
            raise InvalidModel(f"locked joint {name!r} is a {tree.kind(name)} joint; only "
                               "moving joints can be locked", pointer=where, joint=name)
        value = float(value)
        lo, hi = position_range(tree, name)
        if not (np.isfinite(value) and lo <= value <= hi):
            raise InvalidModel(f"locked joint {name!r}: value {value} is outside its limits "
                               f"[{lo}, {hi}]", pointer=where, joint=name, value=value,
                               min_position=lo, max_position=hi)
        out[name] = value
    return out


def _follow_mimics(tree: Tree, held: dict[str, float]) -> dict[str, float]:
    """``held`` plus every mimic joint whose leader is held (transitively); a
    mimic joint locked explicitly must agree with its leader."""
    mimics = {j: m for j in tree.joints if (m := tree.mimic(j)) is not None}
    changed = True
    while changed:
        changed = False
        for joint, (leader, mult, offset) in mimics.items():
            if leader not in held:
                continue
            value = mult * held[leader] + offset
            if joint not in held:
                held[joint], changed = value, True
            elif abs(held[joint] - value) > 1e-9 * max(1.0, abs(value)):
                raise InvalidModel(
                    f"locked joint {joint!r} mimics {leader!r}: locked at {held[joint]}, but "
                    f"{mult} * {held[leader]} + {offset} = {value}",
                    pointer=f"/locked_joints/{joint}", joint=joint, leader=leader,
                    value=held[joint], expected=value)
    return held


def _moving(tree: Tree, joint: str, held: Mapping[str, float]) -> bool:
    return tree.kind(joint) in MOVING and joint not in held


def _default_tool(tree: Tree, base: str, held: Mapping[str, float]) -> str:
    """The child link of the last moving joint below ``base``, if unambiguous."""
    has_moving = {link: False for link in tree.links}
    for link in reversed(tree.order):  # children before parents
        has_moving[link] = any(_moving(tree, j, held) or has_moving[tree.child(j)]
                               for j in tree.children[link])
    link = base
    while True:
        branches = [j for j in tree.children[link]
                    if _moving(tree, j, held) or has_moving[tree.child(j)]]
        if not branches:
            return link
        if len(branches) > 1:
            raise InvalidModel(
                f"not a single serial chain: link {link!r} carries moving branches "
                f"{branches}; name the hand frame (tool_link) or lock joints (locked_joints)",
                pointer="/tool_link", link=link, joints=branches)
        link = tree.child(branches[0])


def _check_above_base(tree: Tree, base: str, held: Mapping[str, float]) -> None:
    free = [j for j in tree.path(tree.root, base) or [] if _moving(tree, j, held)]
    if free:
        raise InvalidModel(
            f"joints {free} between the root link {tree.root!r} and base_link {base!r} "
            "move: lock them (locked_joints) so that the base is fixed",
            pointer=f"/locked_joints/{free[0]}", joints=free, base_link=base)


def _refuse_mimic(tree: Tree, joint: str, held: Mapping[str, float]) -> None:
    rule = tree.mimic(joint)
    if rule is not None and joint not in held:
        raise InvalidModel(
            f"joint {joint!r} mimics {rule[0]!r}, which moves: coupled (mimic) joints are "
            f"not supported; lock {joint!r} (and {rule[0]!r}) with locked_joints",
            pointer=f"/locked_joints/{joint}", joint=joint, leader=rule[0])


def choose(tree: Tree, base_link: str | None = None, tool_link: str | None = None,
           locked: Mapping[str, float] | None = None, max_dof: int | None = None) -> Chain:
    """The chain from ``base_link`` to ``tool_link`` (see the module doc); raises
    InvalidModel for unknown links or joints, a tool link not below the base, no
    moving joint, more than ``max_dof`` moving joints, and unlocked mimic joints."""
    explicit = _check_locks(tree, locked or {})
    held = _follow_mimics(tree, dict(explicit))
    base = tree.root if base_link is None else base_link
    if base not in tree.links:
        raise InvalidModel(f"unknown base link {base!r}", pointer="/base_link", link=base)
    if tool_link is not None and tool_link not in tree.links:
        raise InvalidModel(f"unknown tool link {tool_link!r}", pointer="/tool_link",
                           link=tool_link)
    tool = _default_tool(tree, base, held) if tool_link is None else tool_link
    path = tree.path(base, tool)
    if path is None:
        raise InvalidModel(f"tool link {tool!r} is not below base link {base!r}",
                           pointer="/tool_link", link=tool, base_link=base)
    moving = tuple(j for j in path if _moving(tree, j, held))
    if not moving:
        raise InvalidModel(f"the chain from {base!r} to {tool!r} has no moving joint",
                           pointer="/tool_link", base_link=base, tool_link=tool)
    if max_dof is not None and len(moving) > max_dof:
        raise bad(f"the chain from {base!r} to {tool!r} has {len(moving)} moving joints, "
                  f"more than the limit {max_dof}", "", dof=len(moving), limit=max_dof)
    for j in moving:
        _refuse_mimic(tree, j, held)
    for j in explicit:
        rule = tree.mimic(j)
        if rule is not None and rule[0] in moving:
            raise InvalidModel(f"locked joint {j!r} mimics {rule[0]!r}, a moving joint of the "
                               f"chain: it cannot be held while {rule[0]!r} moves; lock both",
                               pointer=f"/locked_joints/{j}", joint=j, leader=rule[0])
    _check_above_base(tree, base, held)
    return Chain(base, tool, tuple(path), moving, held)


def carried_joint_error(tree: Tree, joint: str, chain: Chain) -> InvalidModel:
    """The error for a moving joint off the chain that rides on a moving link."""
    if tree.mimic(joint) is not None:
        _refuse_mimic(tree, joint, chain.held)
    return InvalidModel(
        f"joint {joint!r} moves a part carried by the arm but is not on the chain from "
        f"{chain.base_link!r} to {chain.tool_link!r}: lock it (locked_joints) or choose "
        "another tool_link", pointer=f"/locked_joints/{joint}", joint=joint)
