"""Small helpers shared by the routes: app state access and error answers."""

from __future__ import annotations

from typing import Any

from fastapi import Request

from service.errors import CODES, ServiceError
from service.schemas import Problem


def state(request: Request) -> Any:
    return request.app.state


def not_found(kind: str, ident: str, pointer: str = "") -> ServiceError:
    return ServiceError("not_found", f"no {kind} with id {ident!r}", pointer=pointer, id=ident)


def problems(*codes: str) -> dict[int | str, dict[str, Any]]:
    """OpenAPI ``responses`` entries for the given error codes."""
    out: dict[int | str, dict[str, Any]] = {}
    for code in codes:
        status = CODES[code][0]
        entry = out.setdefault(status, {"model": Problem, "description": "",
                                        "content": {"application/problem+json": {}}})
        entry["description"] = ", ".join(filter(None, [entry["description"], code]))
    return out
