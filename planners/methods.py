"""The planning methods and the one registry of their names.

A :class:`Method` has a name, what it can do (:class:`Capabilities`) and a
``run(problem, context) -> Plan`` that never raises for a valid problem (a
method that cannot plan returns a non-ok status with the reason). Every caller
(the pipeline, the HTTP schema's method names, the CLI's choices, the docs)
reads :data:`NAMES` and :func:`get`; the methods themselves live in their
subpackages (``planners.switching``, ``planners.optimal``, ``planners.topp``),
each exporting ``METHOD``, imported on first use (the baselines import casadi
and toppra, which cost a second).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from dynamics.errors import InvalidRequest
from planners.motion import Plan
from planners.problem import PlanOptions, Problem

_MODULES = {"switching": "planners.switching", "optimal": "planners.optimal",
            "topp": "planners.topp"}
#: Every method's name, in the order plans are made and reported.
NAMES: tuple[str, ...] = tuple(_MODULES)


@dataclass(frozen=True)
class Capabilities:
    """What a method can do. ``torque_limits``: honours ``Problem.torque_limits``;
    ``free_vias``: chooses free via components itself (otherwise it takes them from
    the reference plan); ``in_request``: cheap and thread-safe, so it may run in a
    service request (otherwise in a job worker process); ``uses_reference``: is
    given the switching plan (a warm start, or the free via values).
    ``tolerance``: the verifier's relative tolerance on kinematic limits,
    continuity and waypoints, and ``torque_tolerance`` on the effort (relative),
    under which the method's plans are "ok" (docs/service.md lists them)."""

    torque_limits: bool
    free_vias: bool
    in_request: bool
    uses_reference: bool
    tolerance: float = 1e-9
    torque_tolerance: float = 1e-6


@dataclass(frozen=True, eq=False)
class Context:
    """What a method gets beside the problem: its time limit (s), the reference
    plan (the switching plan, when ok) and the request's options."""

    time_limit: float
    reference: Plan | None
    options: PlanOptions


@dataclass(frozen=True, eq=False)
class Method:
    name: str
    description: str
    capabilities: Capabilities
    run: Callable[[Problem, Context], Plan]


def get(name: str, pointer: str = "/methods") -> Method:
    """The method called ``name``; raises InvalidRequest naming the known ones."""
    module = _MODULES.get(name) if isinstance(name, str) else None
    if module is None:
        raise InvalidRequest(f"unknown method {name!r} (known: {', '.join(NAMES)})",
                             pointer=pointer, value=repr(name), known=list(NAMES))
    method: Method = importlib.import_module(module).METHOD
    return method


def check(names: Sequence[str]) -> tuple[str, ...]:
    """``names`` validated: known, at least one, no repeats (InvalidRequest at
    /methods/i); returned in the registry's order."""
    if isinstance(names, str) or not names:
        raise InvalidRequest("methods must be a non-empty list of method names",
                             pointer="/methods", value=repr(names)[:80], known=list(NAMES))
    seen: set[str] = set()
    for i, name in enumerate(names):
        get(name, f"/methods/{i}")
        if name in seen:
            raise InvalidRequest(f"method {name!r} is asked for twice",
                                 pointer=f"/methods/{i}", value=name)
        seen.add(name)
    return tuple(m for m in NAMES if m in seen)
