"""The robots resource: GET/POST /robots, GET/PUT/DELETE /robots/{name},
GET /robots/{name}/definition.

Built-in robots are read-only. User robots live in the store (one row per
name, unique ignoring case) and are built from their definition on use
(``service.userarms``, cached by content hash). Plans keep the content hash of
the robot they were made for, so replacing or deleting a robot never changes
what a stored plan says.
"""

from __future__ import annotations

import logging

from fastapi import APIRouter, Path, Request, Response
from fastapi.responses import JSONResponse

from dynamics import robots
from dynamics.errors import PhaseplanError
from dynamics.model import Arm
from dynamics.robots.urdf_chain import Chain
from service import userarms
from service.errors import ServiceError
from service.robot_schemas import (
    HandFrame,
    JointHard,
    JointInfo,
    RobotCreate,
    RobotInfo,
    RobotSpec,
)
from service.routes.common import problems, state, unknown_robot
from service.store import StoredRobot

router = APIRouter(tags=["robots"])
log = logging.getLogger("phaseplan.service")
NAME = Path(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$",
            description="the robot's name")


def robot_info(arm: Arm, chain: Chain | None, stored: StoredRobot | None) -> RobotInfo:
    """The resource document of one robot."""
    joints = [JointInfo(name=j.name, type="revolute" if j.revolute else "prismatic",
                        min_position=j.limits.min_position, max_position=j.limits.max_position,
                        max_velocity=j.limits.max_velocity,
                        max_acceleration=j.limits.max_acceleration,
                        max_effort=j.limits.max_effort, continuous=j.limits.continuous,
                        hard=JointHard(**j.limits.hard())) for j in arm.joints]
    return RobotInfo(
        name=arm.name, dof=arm.dof, source=arm.source, joints=joints,
        origin="builtin" if stored is None else ("urdf" if chain is not None else "dh"),
        content_hash=arm.content_hash,
        hand=HandFrame(link=None if chain is None else chain.tool_link,
                       transform=arm.tool.tolist()),
        base_link=None if chain is None else chain.base_link, gravity=arm.gravity.tolist(),
        locked_joints={} if chain is None else dict(chain.held),
        created=None if stored is None else stored["created"],
        updated=None if stored is None else stored["updated"])


def _builtin_info(name: str) -> RobotInfo:
    return robot_info(robots.get(name), robots.builtin_chain(name), None)


def _stored_info(stored: StoredRobot) -> RobotInfo:
    robot = userarms.cached(stored)
    return robot_info(robot.arm, robot.chain, stored)


def _stored(request: Request, name: str) -> StoredRobot:
    if name in robots.builtin_names():
        raise ServiceError("builtin_robot", f"{name!r} is a built-in robot: it cannot be "
                           "replaced or deleted", pointer="", robot=name)
    stored = state(request).store.robot(name)
    if stored is None:
        raise unknown_robot(request, name, pointer="")
    return stored


@router.get("/robots", response_model=list[RobotInfo])
def list_robots(request: Request) -> list[RobotInfo]:
    """Every robot, built-in first, with its joint limits (which are hard), hand
    frame, origin and content hash."""
    out = [_builtin_info(n) for n in robots.builtin_names()]
    for stored in state(request).store.robots():
        try:
            out.append(_stored_info(stored))
        except PhaseplanError:
            log.exception("stored robot %s no longer loads", stored["name"])
    return out


@router.post("/robots", response_model=RobotInfo, status_code=201,
             responses=problems("validation_error", "invalid_model", "robot_exists",
                                "body_too_large"))
def create_robot(body: RobotCreate, request: Request, response: Response) -> RobotInfo:
    """Add a user robot from a DH table or URDF (validated, then stored). A name
    already taken, ignoring case (built-ins included), is 409 ``robot_exists``:
    replace a user robot with PUT /robots/{name}."""
    taken = robots.builtin_named_like(body.name) or state(request).store.robot_named_like(
        body.name)
    if taken is not None:
        raise _exists(body.name, taken)
    definition = body.model_dump(mode="json", exclude_none=True)
    robot = userarms.build(definition)
    clash = state(request).store.add_robot(body.name, definition, robot.arm.content_hash)
    if clash is not None:
        raise _exists(body.name, clash)
    response.headers["Location"] = f"/robots/{body.name}"
    return _stored_info(_created(request, body.name))


def _exists(name: str, taken: str) -> ServiceError:
    return ServiceError("robot_exists", f"a robot called {taken!r} exists (names are unique "
                        "ignoring case); replace a user robot with PUT /robots/{name}",
                        pointer="/name", name=name, existing=taken)


def _created(request: Request, name: str) -> StoredRobot:
    stored = state(request).store.robot(name)
    if stored is None:  # deleted by another process in between
        raise unknown_robot(request, name, pointer="")
    return stored


@router.get("/robots/{name}", response_model=RobotInfo,
            responses=problems("unknown_robot", "validation_error"))
def get_robot(request: Request, name: str = NAME) -> RobotInfo:
    """One robot: joints, limits and which are hard (position, velocity, effort;
    acceleration is a planning parameter), hand frame, origin, content hash."""
    if name in robots.builtin_names():
        return _builtin_info(name)
    stored = state(request).store.robot(name)
    if stored is None:
        raise unknown_robot(request, name, pointer="")
    return _stored_info(stored)


@router.put("/robots/{name}", response_model=RobotInfo,
            responses=problems("validation_error", "invalid_model", "unknown_robot",
                               "builtin_robot", "body_too_large"))
def replace_robot(body: RobotSpec, request: Request, name: str = NAME) -> RobotInfo:
    """Replace a user robot's definition deliberately. Plans made before keep the
    old robot's content hash; later plans and jobs use the new definition."""
    _stored(request, name)
    definition = {"name": name, **body.model_dump(mode="json", exclude_none=True)}
    robot = userarms.build(definition)
    if not state(request).store.replace_robot(name, definition, robot.arm.content_hash):
        raise unknown_robot(request, name, pointer="")
    return _stored_info(_created(request, name))


@router.delete("/robots/{name}", status_code=204, response_class=Response,
               responses=problems("unknown_robot", "builtin_robot", "validation_error"))
def delete_robot(request: Request, name: str = NAME) -> Response:
    """Remove a user robot (built-ins are refused). Plans made with it stay
    readable; new requests naming it get 404 ``unknown_robot``."""
    _stored(request, name)
    if not state(request).store.delete_robot(name):
        raise unknown_robot(request, name, pointer="")
    return Response(status_code=204)


@router.get("/robots/{name}/definition", response_class=JSONResponse,
            responses={200: {"model": RobotCreate, "description": "the stored definition"},
                       **problems("unknown_robot", "not_found", "validation_error")})
def get_definition(request: Request, name: str = NAME) -> JSONResponse:
    """A user robot's definition as stored (the POST /robots body), e.g. for
    ``phaseplan plan --url``; built-in robots have none (404 ``not_found``)."""
    if name in robots.builtin_names():
        raise ServiceError("not_found", f"{name!r} is a built-in robot: it has no stored "
                           "definition", robot=name)
    stored = state(request).store.robot(name)
    if stored is None:
        raise unknown_robot(request, name, pointer="")
    return JSONResponse(stored["definition"])
