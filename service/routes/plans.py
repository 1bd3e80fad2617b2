"""POST /plans, GET /plans/{id}, its trajectory, plots and HTML view.

Switching-only requests are solved in the request (synchronous, 201). A
request with ``optimal`` or ``topp`` becomes a job: 202 with ``Location:
/jobs/{id}`` and ``Retry-After``, unless ``?wait=S`` is given and the job
finishes within S seconds (then 201 with the plan, like the sync path).
The problem is built (and so validated, IK included) before queueing, so a
bad request is a 4xx at once, never a failed job.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable
from typing import Any, Literal

from fastapi import APIRouter, Query, Request, Response
from fastapi.responses import HTMLResponse, JSONResponse
from pydantic_core import to_json

from dynamics import robots
from dynamics.errors import InvalidRequest, PhaseplanError
from dynamics.model import Arm
from planners import methods as plan_methods
from planners.problem import PlanOptions, Problem
from service import convert, requestid, userarms
from service.routes.common import arm as arm_named
from service.routes.common import not_found, problems, state, unknown_robot
from service.schemas import JobOut, Method, PlanRequest, PlanResponse, TrajectoryResponse
from service.store import StoredRobot
from service.worker import run_request

router = APIRouter(tags=["plans"])
BINARY = {"type": "string", "format": "binary"}
PlanErrors = problems("validation_error", "invalid_request", "unknown_robot", "unreachable_pose",
                      "infeasible_problem", "busy", "body_too_large", "malformed_json",
                      "robot_changed", "limits_exceed_robot")


def _request_dict(body: PlanRequest) -> dict[str, Any]:
    return body.model_dump(mode="json", exclude_none=True)


def _build(request: Request, body: PlanRequest) -> tuple[Arm, tuple[Problem, PlanOptions]]:
    """The robot and the validated problem (IK included); a stored user robot costs a
    primary-key query (its version) and is built once per version. ``robot_changed``
    if the request names another content hash."""
    arm = arm_named(request, body.robot)
    userarms.check_hash(arm, body.robot_hash)
    return arm, convert.problem(arm, body)


def _job_robot(request: Request, body: PlanRequest) -> tuple[Arm, StoredRobot | None]:
    """The robot a job will plan with: a built-in, or the user robot's row as stored
    now (kept with the job, so a later PUT, DELETE or re-POST changes nothing for it)."""
    if body.robot in robots.builtin_names():
        return robots.get(body.robot), None
    row = state(request).store.robot(body.robot)
    if row is None:
        raise unknown_robot(request, body.robot)
    return userarms.cached(row).arm, row


def _solve_switching(st: Any, request: Request, body: PlanRequest,
                     req: dict[str, Any]) -> Response:
    """A switching plan, solved in the request: wait up to ``sync_wait`` s for a slot
    of its lane (small or large by estimated cost: ``service.lanes``)."""
    arm, prob = _build(request, body)
    with st.lanes.slot(prob[0]):
        outcome = run_request(body, None, problem=prob, arm=arm,
                              request_id=requestid.of_scope(request.scope))
    return _finish(st, req, outcome)


@router.post("/plans", status_code=201, response_model=PlanResponse,
             responses={**PlanErrors, 202: {"model": JobOut, "description": "queued as a job"}})
def create_plan(body: PlanRequest, request: Request, response: Response,
                wait: float = Query(0.0, ge=0, le=600,
                                    description="s to wait for an optimal/topp job")) -> Any:
    """Plan a motion through the waypoints with each method asked for."""
    st = state(request)
    req = _request_dict(body)
    if all(plan_methods.get(m).capabilities.in_request for m in body.methods):
        return _solve_switching(st, request, body, req)
    arm, row = _job_robot(request, body)
    userarms.check_hash(arm, body.robot_hash)
    convert.problem(arm, body)  # validated (and so a 4xx at once) before anything is queued
    req["robot_hash"] = arm.content_hash  # the worker plans this robot or refuses
    job = st.jobs.submit(req, row)
    waited = min(wait, st.settings.max_wait)
    if waited > 0:
        job = st.jobs.wait(job["id"], waited)
        if job["status"] == "succeeded":
            response.headers["Location"] = f"/plans/{job['plan_id']}"
            return st.store.get_plan(job["plan_id"])
    headers = {"Location": f"/jobs/{job['id']}", "Retry-After": str(st.settings.retry_after)}
    return JSONResponse(JobOut(**job).model_dump(), status_code=202, headers=headers)


def _finish(st: Any, req: dict[str, Any], outcome: dict[str, Any]) -> Response:
    """The 201 answer, serialised once (in the request thread) and stored as the
    same bytes. ``plan_to_dict`` writes every PlanResponse field in the model's
    order, so pydantic's JSON of the dict is what ``response_model=PlanResponse``
    would send (tests/test_service_api.py checks the bytes against a validation
    round trip); the validation itself is skipped."""
    if outcome["status"] != "ok":
        err = outcome["error"]
        return JSONResponse(err, status_code=err["status"], media_type="application/problem+json")
    resp = outcome["response"]
    body = to_json(resp)
    st.store.save_plan(resp["id"], req["robot"], req, body, resp.get("robot_hash"), resp)
    headers = {"Location": f"/plans/{resp['id']}"}
    if outcome.get("typical") is not None:  # options.typical
        st.store.save_typical(resp["id"], outcome["typical"])
        headers["Link"] = f"</plans/{resp['id']}/typical>; rel=\"typical\""
    for method, status, seconds in outcome["solves"]:
        st.metrics.observe_solve(method, status, seconds)
    return Response(body, status_code=201, media_type="application/json", headers=headers)


def _stored(request: Request, plan_id: str) -> dict[str, Any]:
    plan = state(request).store.get_plan(plan_id)
    if plan is None:
        raise not_found("plan", plan_id)
    return plan


def _method(stored: dict[str, Any], method: str | None) -> str:
    if method is not None:
        if stored["plans"].get(method, {}).get("status") != "ok":
            raise InvalidRequest(f"the plan has no usable {method!r} result (query 'method')",
                                 method=method,
                                 available=[m for m, p in stored["plans"].items()
                                            if p["status"] == "ok"])
        return method
    for m, p in stored["plans"].items():
        if p["status"] == "ok":
            return m
    raise InvalidRequest("no method produced a plan",
                         statuses={m: p["status"] for m, p in stored["plans"].items()})


@router.get("/plans/{plan_id}", response_model=PlanResponse,
            responses=problems("not_found"))
def get_plan(plan_id: str, request: Request) -> Any:
    """The stored plan response."""
    raw = state(request).store.plan_bytes(plan_id)
    if raw is None:
        raise not_found("plan", plan_id)
    return Response(raw, media_type="application/json")  # the bytes POST answered


Methods = Method


@router.get("/plans/{plan_id}/trajectory", response_model=TrajectoryResponse,
            responses=problems("not_found", "validation_error", "invalid_request"))
def trajectory(plan_id: str, request: Request,
               dt: float = Query(0.01, gt=0, le=10, description="sample period, s"),
               method: Methods | None = None) -> TrajectoryResponse:
    """Uniform samples of one method's plan (the first ok method by default), with
    ``effort`` when the plan was made with ``options.dynamics``."""
    from service import trajectory as sampling

    stored = _stored(request, plan_id)
    doc = sampling.sample(stored, _method(stored, method), dt, _robot(request, stored))
    return TrajectoryResponse.model_validate(doc)


PlotKind = Literal["time", "phase"]
PLOT_ERRORS = problems("not_found", "validation_error", "invalid_request")


_RENDERED: OrderedDict[tuple[str, str, str], bytes] = OrderedDict()
_RENDER_CACHE = 32  # stored plans never change, so a rendering can be reused
_RENDER_LOCK = threading.Lock()  # sync routes run on several threads at once


def _cached(key: tuple[str, str, str], make: Callable[[], bytes]) -> bytes:
    with _RENDER_LOCK:
        data = _RENDERED.get(key)
        if data is not None:
            _RENDERED.move_to_end(key)
            return data
    data = make()  # outside the lock: two threads may render the same key once each
    with _RENDER_LOCK:
        _RENDERED[key] = data
        while len(_RENDERED) > _RENDER_CACHE:
            _RENDERED.popitem(last=False)
    return data


def _robot(request: Request, stored: dict[str, Any]) -> Arm | None:
    """The plan's robot with the request's payload, if the robot still exists and is
    the one the plan was made for (same content hash), else None (for τ)."""
    try:
        arm = arm_named(request, str(stored["robot"]))
    except PhaseplanError:
        return None
    if stored.get("robot_hash") not in (None, arm.content_hash):
        return None  # replaced since
    req = state(request).store.plan_request(str(stored["id"])) or {}
    p = (req.get("options") or {}).get("payload")
    if p:
        from dynamics import payload

        arm = arm.with_payload(payload.from_inertia(p["mass"], p.get("com", [0.0] * 3),
                                                    p.get("inertia", [0.0] * 3)))
    return arm


def _plot(request: Request, plan_id: str, fmt: str, kind: str,
          method: str | None) -> Response:
    from service import plots

    stored = _stored(request, plan_id)
    _method(stored, method)
    data = _cached((plan_id, kind, f"{fmt}:{method or ''}"),
                   lambda: plots.render(stored, kind, fmt, _robot(request, stored), method))
    return Response(data, media_type="image/png" if fmt == "png" else "image/svg+xml")


@router.get("/plans/{plan_id}/plot.png", response_class=Response,
            responses={200: {"content": {"image/png": {"schema": BINARY}}}, **PLOT_ERRORS})
def plot_png(plan_id: str, request: Request, kind: PlotKind = "time",
             method: Methods | None = None) -> Response:
    """q, q̇, q̈ (τ with dynamics) against time (``kind=time``) or the paper's
    Fig. III.1 phase planes with the switching points (``kind=phase``), every ok
    method overlaid, or only ``method``'s plan."""
    return _plot(request, plan_id, "png", kind, method)


@router.get("/plans/{plan_id}/plot.svg", response_class=Response,
            responses={200: {"content": {"image/svg+xml": {"schema": BINARY}}}, **PLOT_ERRORS})
def plot_svg(plan_id: str, request: Request, kind: PlotKind = "time",
             method: Methods | None = None) -> Response:
    """The same plots as SVG."""
    return _plot(request, plan_id, "svg", kind, method)


@router.get("/plans/{plan_id}/view", response_class=HTMLResponse,
            responses=problems("not_found"))
def view(plan_id: str, request: Request) -> HTMLResponse:
    """One self-contained HTML page: plots, comparison table, segments."""
    from service import view as view_mod

    stored = _stored(request, plan_id)
    return HTMLResponse(_cached((plan_id, "view", "html"), lambda: view_mod.page(
        stored, _robot(request, stored)).encode()).decode())



