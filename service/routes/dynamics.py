"""POST /dynamics/inverse, GET /dynamics/opcount."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from fastapi import APIRouter, Query, Request

from dynamics import lagrange, opcount, oracle, recurrence
from dynamics import payload as payload_mod
from dynamics.cache import arm_cache
from dynamics.errors import InvalidRequest
from dynamics.model import Arm
from service.codec import jsonable
from service.routes.common import arm as arm_named
from service.routes.common import problems
from service.schemas import InverseDynamicsRequest, InverseDynamicsResponse, RobotName

router = APIRouter(tags=["dynamics"])


@router.post("/dynamics/inverse", response_model=InverseDynamicsResponse,
             responses=problems("validation_error", "invalid_request", "unknown_robot",
                                "invalid_model", "busy"))
def inverse_dynamics(body: InverseDynamicsRequest, request: Request) -> InverseDynamicsResponse:
    """Joint torques/forces (N·m, N) for (q, qd, qdd) by the paper's recurrence,
    Uicker/Kahn's Lagrange form or Pinocchio's RNEA; optional payload on the hand."""
    arm = arm_named(request, body.robot)
    q, qd, qdd = (arm.check_q(v, f) for v, f in ((body.q, "q"), (body.qd, "qd"),
                                                  (body.qdd, "qdd")))
    if body.payload is not None:
        arm = arm.with_payload(payload_mod.from_inertia(
            body.payload.mass, np.array(body.payload.com), np.array(body.payload.inertia)))
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is answered below
        if body.method == "recurrence":
            tau = recurrence.torques(arm, q, qd, qdd)
        elif body.method == "lagrange":
            with request.app.state.lanes.heavy():  # O(n^4): ~0.13 s at 12 joints
                tau = lagrange.torques(arm, q, qd, qdd)
        else:
            tau = oracle.for_arm(arm).rnea(q, qd, qdd)
        tau = np.asarray(tau, dtype=float)
    if not np.all(np.isfinite(tau)):  # e.g. qd ~ 1e200: q̇² overflows
        size = {f: float(np.max(np.abs(v))) for f, v in (("q", q), ("qd", qd), ("qdd", qdd))}
        worst = max(size, key=lambda f: size[f])
        raise InvalidRequest(f"the joint forces overflow (beyond ±{np.finfo(float).max:.3g}) "
                             f"for these inputs; the largest is |{worst}| = {size[worst]:.3g}",
                             pointer=f"/{worst}", value=size[worst],
                             limit=float(np.finfo(float).max), **{f"max_abs_{f}": size[f]
                                                                  for f in size})
    return InverseDynamicsResponse(tau=tau.tolist(), method=body.method)


@arm_cache(64)
def _counts(arm: Arm) -> dict[str, Any]:
    """The operation counts of ``arm`` as JSON, once per content hash (at the 12-joint
    cap a count takes ~0.15 s of CPU: repeating the request costs nothing)."""
    return dict(jsonable(opcount.counts(arm)))


@router.get("/dynamics/opcount",
            responses=problems("validation_error", "unknown_robot", "busy"))
def opcount_route(request: Request,
                  robot: Annotated[RobotName, Query()] = "puma560") -> dict[str, Any]:
    """Operation counts of the recurrence and the Lagrange form, counted by running
    them on the counting backend (cached per robot content)."""
    arm = arm_named(request, robot)
    with request.app.state.lanes.heavy():  # a first count: up to ~0.15 s of CPU
        return _counts(arm)
