"""The one mapping from errors to RFC 9457 ``application/problem+json``.

Library errors (:class:`dynamics.errors.PhaseplanError` subclasses), FastAPI's
request validation errors, HTTP errors and service conditions (busy, not
found, unauthorized, body too large) all leave through :func:`problem`, so
every error answer has ``type``, ``title``, ``status``, ``detail``, a stable
``code`` and ``errors: [{pointer, detail}]``. The codes are listed in
``CODES`` (and in docs/service.md); they never change meaning.

A 5xx answer never carries an internal message (no exception text, no type name):
it is logged with the request's id (``service.requestid``), and its body carries
the same id as ``request_id``, so the log line that explains it can be found.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from dynamics.errors import PhaseplanError
from service import requestid
from service.codec import jsonable

log = logging.getLogger("phaseplan.service")

PROBLEM_TYPE = "https://phaseplan.invalid/problems/"
MEDIA_TYPE = "application/problem+json"

#: code -> (HTTP status, title). The stable error-code enum.
CODES: dict[str, tuple[int, str]] = {
    "validation_error": (422, "The request does not match the schema"),
    "malformed_json": (400, "The request body is not valid JSON"),
    "body_too_large": (413, "The request body is too large"),
    "unauthorized": (401, "Missing or wrong API key"),
    "not_found": (404, "No such resource"),
    "method_not_allowed": (405, "Method not allowed"),
    "busy": (503, "The service is saturated; retry later"),
    "job_finished": (409, "The job has already finished"),
    "robot_exists": (409, "A robot with this name exists"),
    "builtin_robot": (409, "Built-in robots cannot be replaced or deleted"),
    "robot_changed": (409, "The robot is not the one the request was written for"),
    "invalid_model": (422, "The arm model is invalid"),
    "invalid_request": (422, "The request is invalid"),
    "unknown_robot": (404, "Unknown robot"),
    "unreachable_pose": (422, "The hand pose is unreachable"),
    "singular_configuration": (422, "Singular configuration"),
    "infeasible_problem": (422, "The planning problem is infeasible"),
    "limits_exceed_robot": (422, "A requested limit exceeds the robot's hard limit"),
    "solver_timeout": (504, "The solver ran out of time"),
    "phaseplan_error": (400, "Error"),
    "internal_error": (500, "Internal error"),
}


class ServiceError(Exception):
    """A service condition with a code from CODES (not a library error)."""

    def __init__(self, code: str, detail: str, *, pointer: str = "",
                 headers: Mapping[str, str] | None = None, **values: Any) -> None:
        super().__init__(detail)
        self.code, self.detail, self.pointer = code, detail, pointer
        self.headers = dict(headers or {})
        self.values = values


def problem_body(code: str, detail: str, errors: Iterable[Mapping[str, Any]] = (),
                 status: int | None = None, **extra: Any) -> dict[str, Any]:
    """The problem+json document for ``code``."""
    default_status, title = CODES.get(code, CODES["internal_error"])
    body: dict[str, Any] = {
        "type": PROBLEM_TYPE + code, "title": title, "status": status or default_status,
        "detail": detail, "code": code, "errors": [dict(e) for e in errors]}
    body.update({k: jsonable(v) for k, v in extra.items() if k not in body})
    return body


def problem(code: str, detail: str, errors: Iterable[Mapping[str, Any]] = (),
            status: int | None = None, headers: Mapping[str, str] | None = None,
            **extra: Any) -> JSONResponse:
    body = problem_body(code, detail, errors, status, **extra)
    return JSONResponse(body, status_code=body["status"], media_type=MEDIA_TYPE,
                        headers=dict(headers or {}))


def server_error(body: dict[str, Any], request_id: str, context: str) -> dict[str, Any]:
    """``body`` with ``request_id`` if it is a 5xx answer, which is logged with the id
    (``context``: what failed, e.g. the route or the job). Other bodies unchanged."""
    if int(body.get("status", 0)) >= 500:
        body["request_id"] = request_id
        log.error("%s answered %s %s (request_id=%s): %s", context, body["status"],
                  body.get("code"), request_id, body.get("detail"))
    return body


def internal_error(request_id: str, what: str = "the service") -> dict[str, Any]:
    """The 500 body of an unexpected failure: no internal message, the request id
    (the caller logs the exception with the same id)."""
    return problem_body("internal_error", f"{what} failed unexpectedly; quote request id "
                        f"{request_id} when reporting it", request_id=request_id)


def library_problem(exc: PhaseplanError) -> dict[str, Any]:
    """problem+json body for a library error (also used for failed jobs)."""
    code = exc.code if exc.code in CODES else "phaseplan_error"
    return problem_body(code, exc.message, [{"pointer": exc.pointer, "detail": exc.message}],
                        status=exc.status, values=exc.values)


def _pointer(loc: Iterable[Any]) -> tuple[str, str]:
    """(where, JSON pointer) from a pydantic location. Pydantic puts union
    members into the location ("list[float]", "function-after[...]"); no field
    of ours has brackets in its name, so those parts are dropped."""
    parts = list(loc)
    where = str(parts[0]) if parts else "body"
    rest = [str(p) for p in parts[1:] if not (isinstance(p, str) and ("[" in p or "(" in p))]
    return where, "".join("/" + p.replace("~", "~0").replace("/", "~1") for p in rest)


def validation_errors(errors: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    out = []
    for err in errors:
        where, pointer = _pointer(err.get("loc", ()))
        item = {"pointer": pointer if where == "body" else "", "detail": str(err.get("msg"))}
        if where != "body":
            item["parameter"] = pointer.lstrip("/")
            item["in"] = where
        out.append(item)
    return out


def _on_validation(_: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    errs = list(exc.errors())
    if any(e.get("type") == "json_invalid" for e in errs):
        return problem("malformed_json", "the request body is not valid JSON",
                       [{"pointer": "", "detail": str(errs[0].get("msg"))}])
    items = validation_errors(errs)
    detail = "; ".join(f"{i['pointer'] or i.get('parameter', '')}: {i['detail']}"
                       for i in items[:5])
    return problem("validation_error", detail, items)


def _answer(request: Request, body: dict[str, Any],
            headers: Mapping[str, str] | None = None) -> JSONResponse:
    """The problem response; a 5xx one logged with the request id and showing it."""
    rid = requestid.of_scope(request.scope)
    body = server_error(body, rid, f"{request.method} {request.url.path}")
    return JSONResponse(body, status_code=body["status"], media_type=MEDIA_TYPE,
                        headers=dict(headers or {}))


def _on_library(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, PhaseplanError)
    return _answer(request, library_problem(exc))


def _on_service(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, ServiceError)
    return _answer(request, problem_body(exc.code, exc.detail, [
        {"pointer": exc.pointer, "detail": exc.detail}], values=exc.values), exc.headers)


#: HTTP errors raised by the framework (routing, methods), by status.
_HTTP_CODES = {404: "not_found", 405: "method_not_allowed", 401: "unauthorized",
               413: "body_too_large", 400: "malformed_json"}


def _on_http(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, StarletteHTTPException)
    code = _HTTP_CODES.get(exc.status_code)
    if code is None:  # a framework 5xx or an unexpected status: nothing internal shown
        log.error("HTTP %s from the framework: %s", exc.status_code, exc.detail)
        return _answer(request, internal_error(requestid.of_scope(request.scope)))
    headers = dict(getattr(exc, "headers", None) or {})
    if exc.status_code == 405:  # every method of the path, not only the first route's
        headers["Allow"] = _allowed(request) or headers.get("Allow", "")
    return _answer(request, problem_body(code, str(exc.detail), status=exc.status_code),
                   headers)


def _allowed(request: Request) -> str:
    """The methods some route answers at this request's path (for 405's ``Allow``)."""
    from starlette.routing import Match

    methods: set[str] = set()
    for route in request.app.router.routes:
        match, _ = route.matches(request.scope)
        if match != Match.NONE:
            methods |= set(getattr(route, "methods", None) or ())
    return ", ".join(sorted(methods))


def _on_unexpected(request: Request, exc: Exception) -> JSONResponse:
    rid = requestid.of_scope(request.scope)
    log.error("unexpected error in %s %s (request_id=%s)", request.method, request.url.path,
              rid, exc_info=exc)
    body = internal_error(rid)  # logged above, with the traceback
    return JSONResponse(body, status_code=500, media_type=MEDIA_TYPE,
                        headers={requestid.HEADER: rid})


def install(app: FastAPI) -> None:
    """Register the handlers on ``app``."""
    app.add_exception_handler(RequestValidationError, _on_validation)
    app.add_exception_handler(PhaseplanError, _on_library)
    app.add_exception_handler(ServiceError, _on_service)
    app.add_exception_handler(StarletteHTTPException, _on_http)
    app.add_exception_handler(Exception, _on_unexpected)
