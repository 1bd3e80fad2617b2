"""The controllers by name (the CLI's ``--controller`` values)."""

from __future__ import annotations

from typing import Any

from dynamics.errors import InvalidRequest
from dynamics.model import Arm
from servo.approximate import OpenLoop, PathExtrapolation, Paul, PaulInterval, PredictorCorrector
from servo.controllers import (
    Controller,
    Exact,
    ExactFast,
    FixedPoint,
    JointLocking,
    Linearised,
    PDGravity,
)
from servo.reference import Reference

CONTROLLERS: dict[str, type[Controller]] = {
    c.name: c for c in (Exact, ExactFast, Paul, PaulInterval, PredictorCorrector,
                        PathExtrapolation, PDGravity, Linearised, FixedPoint, JointLocking,
                        OpenLoop)
}


def names() -> list[str]:
    return list(CONTROLLERS)


def controller_class(name: str) -> type[Controller]:
    """The controller class called ``name``; raises InvalidRequest naming the known ones."""
    try:
        return CONTROLLERS[name]
    except KeyError:
        raise InvalidRequest(f"unknown controller {name!r}; known: {', '.join(CONTROLLERS)}",
                             pointer="/controller", controller=name,
                             known=list(CONTROLLERS)) from None


def make(name: str, arm: Arm, ref: Reference, **options: Any) -> Controller:
    """The controller called ``name`` for the believed ``arm`` along ``ref``."""
    return controller_class(name)(arm, ref, **options)


def available(name: str) -> bool:
    """Whether the controller can run here: ``exact-fast`` needs the C build
    of :mod:`dynamics.fast` (a C compiler); the others always can."""
    if name != "exact-fast":
        return name in CONTROLLERS
    from dynamics import fast, robots

    return fast.compiled(robots.get("puma560")).backend == "c"
