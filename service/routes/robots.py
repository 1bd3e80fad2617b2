"""GET /robots, POST /robots."""

from __future__ import annotations

import logging

from fastapi import APIRouter, Request, Response

from dynamics import robots
from dynamics.errors import PhaseplanError
from dynamics.model import Arm
from service import userarms
from service.routes.common import arm, problems, state
from service.schemas import JointInfo, RobotCreate, RobotInfo

router = APIRouter(tags=["robots"])
log = logging.getLogger("phaseplan.service")


def robot_info(arm: Arm) -> RobotInfo:
    joints = [JointInfo(name=j.name, type="revolute" if j.revolute else "prismatic",
                        min_position=j.limits.min_position, max_position=j.limits.max_position,
                        max_velocity=j.limits.max_velocity,
                        max_acceleration=j.limits.max_acceleration,
                        max_effort=j.limits.max_effort) for j in arm.joints]
    return RobotInfo(name=arm.name, dof=arm.dof, source=arm.source, joints=joints)


@router.get("/robots", response_model=list[RobotInfo])
def list_robots(request: Request) -> list[RobotInfo]:
    """Every known arm (built-in first) with its joint limits."""
    known = set(robots.names())
    for name in state(request).store.robots():  # also those another process stored
        if name not in known:
            try:
                arm(request, name)
            except PhaseplanError:
                log.exception("stored robot %s no longer loads", name)
    return [robot_info(robots.get(n)) for n in robots.names()]


@router.post("/robots", response_model=RobotInfo, status_code=201,
             responses=problems("validation_error", "invalid_model", "invalid_request"))
def create_robot(body: RobotCreate, request: Request, response: Response) -> RobotInfo:
    """Register an arm from a DH table or a URDF string (validated; stored)."""
    definition = body.model_dump(mode="json", exclude_none=True)
    arm = userarms.register(definition)
    state(request).store.save_robot(arm.name, definition)
    response.headers["Location"] = f"/robots/{arm.name}"
    return robot_info(arm)
