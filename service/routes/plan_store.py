"""Stored plans as a resource: GET /plans (paged, filtered), DELETE /plans/{id}.

Plans are kept for ``PHASEPLAN_PLAN_MAX_AGE`` s and at most
``PHASEPLAN_PLAN_MAX_COUNT`` of them (``service.retention``)."""

from __future__ import annotations

from typing import Annotated
from urllib.parse import urlencode

from fastapi import APIRouter, Query, Request, Response
from fastapi.exceptions import RequestValidationError

from service.resource_schemas import PlanList
from service.routes.common import not_found, problems, state
from service.schemas import RobotName
from service.store_plans import decode_cursor, encode_cursor

router = APIRouter(tags=["plans"])
MAX_PAGE = 1000


@router.get("/plans", response_model=PlanList, responses=problems("validation_error"))
def list_plans(request: Request,
               robot: Annotated[RobotName | None,
                                Query(description="only this robot's plans")] = None,
               created_after: Annotated[float | None, Query(
                   allow_inf_nan=False, description="s since the epoch, exclusive")] = None,
               created_before: Annotated[float | None, Query(
                   allow_inf_nan=False, description="s since the epoch, exclusive")] = None,
               limit: Annotated[int, Query(ge=1, le=MAX_PAGE,
                                           description="plans per page")] = 50,
               cursor: Annotated[str | None, Query(
                   max_length=200, description="from the previous page's `next`")] = None,
               ) -> PlanList:
    """Stored plans, newest first, a page at a time."""
    after = None
    if cursor is not None:
        after = decode_cursor(cursor)
        if after is None:
            raise RequestValidationError([{"type": "value_error", "loc": ("query", "cursor"),
                                           "msg": "not a cursor from GET /plans (its 'next')",
                                           "input": cursor}])
    rows = state(request).store.list_plans(robot=robot, created_after=created_after,
                                           created_before=created_before, limit=limit + 1,
                                           after=after)
    page, more = rows[:limit], len(rows) > limit
    nxt = None
    if more:
        query = {k: v for k, v in (("robot", robot), ("created_after", created_after),
                                   ("created_before", created_before)) if v is not None}
        query.update(limit=limit, cursor=encode_cursor(page[-1]["created"], page[-1]["id"]))
        nxt = f"/plans?{urlencode(query)}"
    return PlanList.model_validate({"items": page, "next": nxt})


@router.delete("/plans/{plan_id}", status_code=204, response_class=Response,
               responses=problems("not_found"))
def delete_plan(plan_id: str, request: Request) -> Response:
    """Remove a stored plan (its trajectory, plots and view go with it)."""
    if not state(request).store.delete_plan(plan_id):
        raise not_found("plan", plan_id)
    return Response(status_code=204)
