"""POST /plans/{id}/typical, GET /plans/{id}/typical: stored typical trajectories."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Query, Request, Response

from dynamics import typical
from service import typicals
from service.routes.common import arm as arm_named
from service.routes.common import not_found, problems, state
from service.schemas_servo import TypicalSummary, TypicalTerms

router = APIRouter(tags=["servo"])
Methods = Literal["switching", "optimal", "topp"]


@router.post("/plans/{plan_id}/typical", status_code=201, response_model=TypicalSummary,
             responses=problems("not_found", "validation_error", "invalid_request",
                                "unknown_robot"))
def store_typical(plan_id: str, request: Request, response: Response,
                  method: Annotated[Methods | None, Query(description="default: first ok")] = None,
                  spacing: float = Query(typical.SPACING, gt=0, le=1.0,
                                         description="s between knots")) -> TypicalSummary:
    """Store a plan as a typical trajectory: D, E and their partials with respect
    to q and q̇ at knots ``spacing`` s apart (replaces an earlier one)."""
    st = state(request)
    stored = st.store.get_plan(plan_id)
    if stored is None:
        raise not_found("plan", plan_id)
    summary, data = typicals.compute(arm_named(request, stored["robot"]), stored, method,
                                     spacing)
    st.store.save_typical(plan_id, data)
    response.headers["Location"] = summary["url"]
    return TypicalSummary(**summary)


@router.get("/plans/{plan_id}/typical", response_model=TypicalTerms,
            responses=problems("not_found"))
def get_typical(plan_id: str, request: Request) -> Response:
    """The stored typical trajectory of a plan (404 if none was stored)."""
    data = state(request).store.get_typical(plan_id)
    if data is None:
        raise not_found("typical trajectory for plan", plan_id)
    return Response(data, media_type="application/json")
