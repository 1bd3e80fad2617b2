"""The controllers by name (the CLI's ``--controller`` values).

``exact-fast`` is an alias of ``exact`` (which is compiled since issue 16); it is
accepted but not listed, so comparisons do not run the same controller twice.
"""

from __future__ import annotations

from typing import Any

from dynamics.errors import InvalidRequest
from dynamics.model import Arm
from servo import catalog
from servo.approximate import OpenLoop, PathExtrapolation, Paul, PaulInterval, PredictorCorrector
from servo.controllers import (
    Controller,
    Exact,
    ExactInterpreted,
    FixedPoint,
    JointLocking,
    KernelFixed,
    KernelFloat32,
    Linearised,
    PDGravity,
)
from servo.reference import Reference
from servo.typical import TypicalController

CONTROLLERS: dict[str, type[Controller]] = {
    c.name: c for c in (Exact, ExactInterpreted, TypicalController, Paul, PaulInterval,
                        PredictorCorrector, PathExtrapolation, PDGravity, Linearised, FixedPoint,
                        KernelFixed, KernelFloat32, JointLocking, OpenLoop)
}
ALIASES = catalog.ALIASES  # old names still accepted


def names() -> list[str]:
    """Every controller name (aliases excluded), in the order of the tables."""
    return list(CONTROLLERS)


def controller_class(name: str) -> type[Controller]:
    """The controller class called ``name``; raises InvalidRequest naming the known ones."""
    try:
        return CONTROLLERS[ALIASES.get(name, name)]
    except KeyError:
        raise InvalidRequest(f"unknown controller {name!r}; known: {', '.join(CONTROLLERS)}",
                             pointer="/controller", controller=name,
                             known=list(CONTROLLERS)) from None


def make(name: str, arm: Arm, ref: Reference, **options: Any) -> Controller:
    """The controller called ``name`` for the believed ``arm`` along ``ref``."""
    return controller_class(name)(arm, ref, **options)


def available(name: str) -> bool:
    """Whether ``name`` is a known controller that can run here: the exported
    kernels (``kernel-*``) need a C compiler; the others run everywhere (the
    compiled recurrence falls back to numpy where no C compiler is found)."""
    name = ALIASES.get(name, name)
    if name.startswith("kernel-"):
        from dynamics import fast

        return fast.compiler() is not None
    return name in CONTROLLERS
