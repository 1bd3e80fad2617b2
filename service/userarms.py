"""User robots: a stored definition -> an Arm, cached by content hash.

A definition is the POST /robots body as a dict: ``{"name", "dh": {...}}`` or
``{"name", "urdf": "<robot ...>", "base_link"?, "tool_link"?, "locked_joints"?,
"max_acceleration"?}``. Nothing here is a registry by name: every use looks the
definition up in the store (a primary-key query) and takes the arm from a small
cache keyed by (name, content hash, update time), so a PUT in any service process is
seen by the next request in every process. A job carries the stored row it was
submitted with (and its request the content hash): the job worker builds that row, in
the same cache, and ``check_hash`` refuses an arm whose hash is not the request's, so
no job plans with a definition other than the one its request was validated against.
"""

from __future__ import annotations

import logging
import threading
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics import robots
from dynamics.errors import InvalidModel
from dynamics.model import Arm
from dynamics.robots import urdf, user
from dynamics.robots.urdf_chain import Chain
from service.errors import ServiceError
from service.schemas import MAX_DOF
from service.store import StoredRobot

log = logging.getLogger("phaseplan.service")
URDF_OPTIONS = ("base_link", "tool_link", "locked_joints", "max_acceleration")
CACHE_SIZE = 64


@dataclass(frozen=True)
class UserRobot:
    """An arm with how it was described: the URDF chain (None for DH tables) and
    the definition it was built from."""

    arm: Arm
    chain: Chain | None
    definition: Mapping[str, Any]


def build(definition: Mapping[str, Any]) -> UserRobot:
    """The robot a definition describes, validated by the library (InvalidModel
    naming the field); at most ``MAX_DOF`` moving joints."""
    name = str(definition["name"])
    if definition.get("urdf") is not None:
        arm, chain = urdf.load(
            name, str(definition["urdf"]), base_link=definition.get("base_link"),
            tool_link=definition.get("tool_link"),
            locked_joints=definition.get("locked_joints"),
            accelerations=definition.get("max_acceleration"), max_dof=MAX_DOF)
        return UserRobot(arm, chain, definition)
    for key in URDF_OPTIONS:
        if definition.get(key) is not None:
            raise InvalidModel(f"{key} applies to URDF robots only", pointer=f"/{key}",
                               field=key)
    dh = definition["dh"]
    tool = dh.get("tool")
    arm = user.arm_from_dh_table(name, list(dh["rows"]),
                                 gravity=tuple(dh.get("gravity", (0.0, 0.0, -9.81))),
                                 tool=None if tool is None else np.asarray(tool, dtype=float),
                                 pointer_prefix="/dh/rows")
    return UserRobot(arm, None, definition)


Key = tuple[str, str, float]  # (name, content hash as stored, updated)
_CACHE: OrderedDict[Key, UserRobot] = OrderedDict()
_LOCK = threading.Lock()  # sync routes run on several threads


def _key(stored: StoredRobot) -> Key:
    return (stored["name"], stored["content_hash"] or "", float(stored["updated"]))


def lookup(name: str, content_hash: str | None, updated: float) -> UserRobot | None:
    """The cached robot of that stored version (``Store.robot_version``), if any."""
    key = (name, content_hash or "", float(updated))
    with _LOCK:
        hit = _CACHE.get(key)
        if hit is not None:
            _CACHE.move_to_end(key)
        return hit


def cached(stored: StoredRobot) -> UserRobot:
    """The robot of a stored row, built once per (name, content hash, update time)
    in this process. A row whose stored hash differs from what the library builds
    now (an older library) is served as built: the arm's own hash is the truth."""
    key = _key(stored)
    hit = lookup(*key)
    if hit is not None:
        return hit
    robot = build(stored["definition"])
    if stored["content_hash"] not in (None, robot.arm.content_hash):
        log.warning("robot %s: stored hash %s, built %s", stored["name"],
                    stored["content_hash"], robot.arm.content_hash)
    with _LOCK:
        _CACHE[key] = robot
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
    return robot


def resolve(name: str, stored: StoredRobot | None) -> Arm:
    """The arm called ``name``: built-in, or the stored row's; raises UnknownRobot."""
    if stored is not None and stored["name"] == name:
        return cached(stored).arm
    return robots.get(name)


def check_hash(arm: Arm, robot_hash: str | None, pointer: str = "/robot_hash") -> None:
    """Raise ``robot_changed`` (409) unless ``arm`` is the robot of ``robot_hash``
    (its ``content_hash``; None: any)."""
    if robot_hash is not None and robot_hash != arm.content_hash:
        raise ServiceError("robot_changed", f"robot {arm.name!r} is now {arm.content_hash}, "
                           f"not {robot_hash} as the request says (it was replaced)",
                           pointer=pointer, robot=arm.name, robot_hash=robot_hash,
                           current=arm.content_hash)


def clear_cache() -> None:
    """Forget every cached user robot (tests: as a fresh process would)."""
    with _LOCK:
        _CACHE.clear()
