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
    """The arm called ``name``: built-in, or the user robot stored now (any service
    process may have stored or replaced it; built once per content hash).
    Raises UnknownRobot."""
    if name in robots.builtin_names():
        return robots.get(name)
    store = state(request).store
    version = store.robot_version(name)
    hit = None if version is None else userarms.lookup(name, *version)
    if hit is not None:
        return hit.arm
    stored = store.robot(name)
    if stored is None:
        raise unknown_robot(request, name)
    return userarms.cached(stored).arm


def unknown_robot(request: Request, name: str, pointer: str = "/robot") -> UnknownRobot:
    """404 ``unknown_robot`` listing the known names (and a case variant of ``name``)."""
    known = robots.builtin_names() + state(request).store.robot_names()
    like = [k for k in known if k.lower() == name.lower()]
    hint = f" (did you mean {like[0]!r}?)" if like else ""
    return UnknownRobot(f"unknown robot {name!r}{hint}; known: {', '.join(known)}",
                        pointer=pointer, robot=name, known=known)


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
