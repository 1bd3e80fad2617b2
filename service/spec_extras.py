"""What the OpenAPI spec says beyond the routes' own declarations.

* Answers every route may give before its own code runs: 400 ``malformed_json`` and
  413 ``body_too_large`` where there is a body, 405 ``method_not_allowed`` (a method the
  path does not answer) with its ``Allow`` header.
* Links (OpenAPI 3.1 ``links``): where a created plan, job or robot can be read, used
  and deleted, with the id from the answer's body, so clients and stateful fuzzers
  (schemathesis, tests/test_schemathesis.py) can follow them.
"""

from __future__ import annotations

from typing import Any

from service import errors

#: (operationId, status) -> {link name: (target operationId, parameter, body field)}
LINKS: dict[tuple[str, str], dict[str, tuple[str, str, str]]] = {
    ("create_plan", "201"): {
        "GetPlan": ("get_plan", "plan_id", "id"),
        "GetTrajectory": ("trajectory", "plan_id", "id"),
        "GetPlotPng": ("plot_png", "plan_id", "id"),
        "GetView": ("view", "plan_id", "id"),
        "StoreTypical": ("store_typical", "plan_id", "id"),
        "DeletePlan": ("delete_plan", "plan_id", "id")},
    ("create_plan", "202"): {
        "GetJob": ("get_job", "job_id", "id"),
        "CancelJob": ("cancel_job", "job_id", "id")},
    ("create_robot", "201"): {
        "GetRobot": ("get_robot", "name", "name"),
        "GetDefinition": ("get_definition", "name", "name"),
        "DeleteRobot": ("delete_robot", "name", "name")},
}


def framework_errors(spec: dict[str, Any]) -> None:
    """Add the 400/413 (with a body) and 405 answers to every operation of ``spec``."""
    ref = {"$ref": "#/components/schemas/ProblemDetails"}
    content = {errors.MEDIA_TYPE: {"schema": ref}}
    for item in spec.get("paths", {}).values():
        for op in item.values():
            responses = op.setdefault("responses", {})
            if "requestBody" in op:
                responses.setdefault("400", {"description": "malformed_json",
                                             "content": content})
                responses.setdefault("413", {"description": "body_too_large",
                                             "content": content})
            responses.setdefault("405", {
                "description": "method_not_allowed (a method this path does not answer)",
                "headers": {"Allow": {"description": "the methods this path answers",
                                      "schema": {"type": "string"}}},
                "content": content})


def links(spec: dict[str, Any]) -> None:
    """Add ``LINKS`` to the answers they start from."""
    for item in spec.get("paths", {}).values():
        for op in item.values():
            for status, resp in op.get("responses", {}).items():
                for name, (target, param, field) in LINKS.get(
                        (op.get("operationId", ""), status), {}).items():
                    resp.setdefault("links", {})[name] = {
                        "operationId": target,
                        "parameters": {param: f"$response.body#/{field}"}}


def install(spec: dict[str, Any]) -> None:
    """Both of the above."""
    framework_errors(spec)
    links(spec)
