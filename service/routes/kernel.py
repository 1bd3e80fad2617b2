"""GET /robots/{name}/kernel.c and kernel.h: the exported servo kernel."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from fastapi import APIRouter, Query, Request, Response

from dynamics import kernel
from service.routes.common import arm as arm_named
from service.routes.common import problems
from service.schemas import RobotName

router = APIRouter(tags=["robots"])
Format = Literal["float64", "float32", "fixed"]
FormatQuery = Annotated[Format, Query(description="number format")]
C_SOURCE: dict[int | str, dict[str, Any]] = {
    200: {"content": {"text/x-c": {"schema": {"type": "string"}}}}}


@router.get("/robots/{name}/kernel.c", response_class=Response,
            responses={**C_SOURCE, **problems("unknown_robot", "validation_error")})
def kernel_source(name: RobotName, request: Request,
                  format: FormatQuery = "float64") -> Response:
    """Self-contained C (math.h, stdint.h, libm) exporting ``int
    phaseplan_torques(const double *q, const double *qd, const double *qdd, double
    *tau)``: the arm's joint forces by the paper's recurrence (0, or non-zero when
    a fixed-point range overflowed)."""
    return Response(kernel.source(arm_named(request, name), format),
                    media_type="text/x-c")


@router.get("/robots/{name}/kernel.h", response_class=Response,
            responses={**C_SOURCE, **problems("unknown_robot", "validation_error")})
def kernel_header(name: RobotName, request: Request,
                  format: FormatQuery = "float64") -> Response:
    """The kernel's header: the entry point, ``PHASEPLAN_DOF`` and the format."""
    return Response(kernel.header(arm_named(request, name), format),
                    media_type="text/x-c")
