"""The importable unit of work: one plan request -> one outcome dict.

Used by the job worker processes, ``phaseplan plan``/``batch`` and dask
workers (which import functions by module path, so this must stay a module).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

from dynamics.errors import PhaseplanError
from dynamics.model import Arm
from planners import pipeline
from planners.problem import PlanOptions, Problem
from service import codec, convert, typicals, userarms
from service.errors import ServiceError, internal_error, library_problem, problem_body
from service.schemas import PlanRequest
from service.store import StoredRobot, new_id

log = logging.getLogger("phaseplan.worker")


def run_request(request: PlanRequest | dict[str, Any],
                robot_def: StoredRobot | None = None, plan_id: str | None = None,
                problem: tuple[Problem, PlanOptions] | None = None,
                arm: Arm | None = None, request_id: str | None = None) -> dict[str, Any]:
    """Solve ``request`` (a validated PlanRequest, or its JSON dict as stored for a
    job); never raises. Returns ``{"status": "ok", "response", "solves": [(method,
    status, seconds)]}`` or ``{"status": "error", "error": problem}``. The robot:
    ``arm``, else the stored row ``robot_def`` (a user robot), else the built-in
    the request names. ``problem``: ``convert.problem`` of this request on that
    arm, if the caller has built it. The response records the robot's content
    hash (``robot_hash``; the robot as stored, without a request's payload). An
    unexpected failure is logged with ``request_id`` (default: the plan id) and
    answered as a 500 showing only that id."""
    try:
        body = request if isinstance(request, PlanRequest) else PlanRequest.model_validate(
            request)
        if arm is None:
            arm = userarms.resolve(body.robot, robot_def)
        userarms.check_hash(arm, body.robot_hash)  # a job: the hash it was submitted with
        if problem is None:
            problem = convert.problem(arm, body)
        prob, opts = problem
        result = pipeline.run(prob, body.methods, opts)
        solves = [(m, r.plan.status, float(r.plan.compute_time))
                  for m, r in result.results.items()]
        response = codec.plan_response(result, plan_id or new_id(),
                                       convert.hand_waypoints(body))
        response["robot_hash"] = arm.content_hash  # last, as in schemas.PlanResponse
        return {"status": "ok", "response": response, "solves": solves,
                "typical": typicals.for_request(prob.arm, body.options.typical, response)}
    except PhaseplanError as exc:
        return {"status": "error", "error": library_problem(exc)}
    except ServiceError as exc:
        return {"status": "error", "error": problem_body(
            exc.code, exc.detail, [{"pointer": exc.pointer, "detail": exc.detail}],
            values=exc.values)}
    except Exception:
        rid = request_id or plan_id or new_id()
        log.exception("plan request failed (request_id=%s)", rid)
        return {"status": "error", "error": internal_error(rid, "planning")}


def batch_item(line_no: int, text: str,
               robots: Mapping[str, StoredRobot] | None = None) -> dict[str, Any]:
    """One JSONL line -> one result line (for ``phaseplan batch``); ``robots``:
    user robots by name (built once per process, cached by content hash)."""
    from pydantic import ValidationError

    from service.errors import validation_errors
    from service.schemas import PlanRequest

    try:
        req = PlanRequest.model_validate_json(text)
    except ValidationError as exc:
        errs = validation_errors([{**e, "loc": ("body", *e["loc"])} for e in exc.errors()])
        code = "malformed_json" if any(e["type"] == "json_invalid" for e in exc.errors()) \
            else "validation_error"
        return {"line": line_no, "status": "error",
                "error": problem_body(code, errs[0]["detail"] if errs else "invalid", errs)}
    import hashlib

    # the id is a digest of the line, so every executor gives identical results
    out = run_request(req, (robots or {}).get(req.robot),
                      plan_id=hashlib.sha256(text.encode()).hexdigest()[:32])
    out.pop("solves", None)
    return {"line": line_no, **out}
