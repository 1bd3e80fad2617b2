"""Small helpers shared by the routes: app state access and error answers."""

from __future__ import annotations

from typing import Any

from fastapi import Request

from dynamics import robots
from dynamics.errors import UnknownRobot
from dynamics.model import Arm
from service import userarms
from service.errors import CODES, ServiceError
from service.schemas import ProblemDetails


def state(request: Request) -> Any:
    return request.app.state


def arm(request: Request, name: str) -> Arm:
    """The arm called ``name``: built-in, registered in this process, or stored by
    another service process (registered here on first use). Raises UnknownRobot."""
    try:
        return robots.get(name)
    except UnknownRobot:
        definition = state(request).robot_defs(name)
        if definition is None:
            raise
        return userarms.register(definition)


def not_found(kind: str, ident: str, pointer: str = "") -> ServiceError:
    return ServiceError("not_found", f"no {kind} with id {ident!r}", pointer=pointer, id=ident)


def problems(*codes: str) -> dict[int | str, dict[str, Any]]:
    """OpenAPI ``responses`` entries for the given error codes."""
    out: dict[int | str, dict[str, Any]] = {}
    for code in codes:
        status = CODES[code][0]
        entry = out.setdefault(status, {"model": ProblemDetails, "description": "",
                                        "content": {"application/problem+json": {}}})
        entry["description"] = ", ".join(filter(None, [entry["description"], code]))
    return out
