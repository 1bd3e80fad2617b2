"""POST /kinematics/forward, POST /kinematics/inverse."""

from __future__ import annotations

import numpy as np
from fastapi import APIRouter, Request

from dynamics import ik
from dynamics.errors import UnreachablePose
from dynamics.kinematics import hand_state
from service.routes.common import arm as arm_named
from service.routes.common import problems
from service.schemas import (
    ForwardRequest,
    ForwardResponse,
    Hand,
    InverseRequest,
    InverseResponse,
)

router = APIRouter(tags=["kinematics"])
ERRORS = problems("validation_error", "invalid_request", "unknown_robot", "unreachable_pose",
                  "singular_configuration", "busy")


@router.post("/kinematics/forward", response_model=ForwardResponse, responses=ERRORS)
def forward(body: ForwardRequest, request: Request) -> ForwardResponse:
    """Joint state -> hand position (m), angles (rad, R = Rz(psi) Ry(theta) Rx(phi)) and,
    with ``qd``, velocity (m/s), angular velocity and angle rates (rad/s)."""
    arm = arm_named(request, body.robot)
    q = arm.check_q(body.q, "q")
    qd = None if body.qd is None else arm.check_q(body.qd, "qd")
    hs = hand_state(arm, q, qd)
    hand = Hand(position=hs.position.tolist(), angles=hs.angles.tolist())
    if qd is not None:
        hand.velocity = hs.velocity.tolist()
        hand.angular_velocity = hs.angular_velocity.tolist()
        hand.angle_rates = hs.angle_rates.tolist()
    return ForwardResponse(hand=hand, transform=hs.transform.tolist())


@router.post("/kinematics/inverse", response_model=InverseResponse, responses=ERRORS)
def inverse(body: InverseRequest, request: Request) -> InverseResponse:
    """Hand pose -> every joint solution within limits, nearest to ``near`` first."""
    arm = arm_named(request, body.robot)
    near = None if body.near is None else arm.check_q(body.near, "near")
    with request.app.state.lanes.heavy():  # numeric IK: up to ~0.3 s of CPU
        sols = ik.solve(arm, np.array(body.hand.position), np.array(body.hand.angles),
                        near=near)
    if not sols:
        raise UnreachablePose("no joint configuration reaches the hand pose",
                              pointer="/hand", position=body.hand.position,
                              angles=body.hand.angles)
    return InverseResponse(solutions=[np.asarray(s, dtype=float).tolist() for s in sols])
