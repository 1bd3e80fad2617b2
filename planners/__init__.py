"""phaseplan's planners: time-optimal motions through partially specified waypoints.

The library entry point is :func:`plan`; docs/library.md shows it at work. The
pieces, one idea each: ``problem`` (Limits, Waypoint, Problem, PlanOptions),
``request`` (a validated Problem from a request), ``limits`` (the limits in
force, hard and soft), ``motion`` (Plan, Segment, Trajectory), ``methods`` (the
registry of methods), ``pipeline`` (methods -> verify -> compare), and the
methods' subpackages ``switching/``, ``optimal/``, ``topp/`` with the
independent ``checks/``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from dynamics.model import Arm
from planners.motion import Plan, Segment, Trajectory
from planners.pipeline import MethodResult, PlanResult
from planners.problem import Limits, PlanOptions, Problem, Waypoint

__all__ = ["Limits", "MethodResult", "Plan", "PlanOptions", "PlanResult", "Problem",
           "Segment", "Trajectory", "Waypoint", "plan"]


def plan(robot: str | Arm, waypoints: Sequence[Mapping[str, Any]],
         limits: Mapping[str, Any] | None = None, methods: Sequence[str] = ("switching",),
         **options: Any) -> PlanResult:
    """Plan a motion of ``robot`` (a built-in name or an :class:`~dynamics.model.Arm`)
    through ``waypoints`` with each of ``methods`` ("switching", "optimal", "topp").

    ``waypoints``: mappings as in the HTTP request: ``{"q": [...], "qd": [...]}``
    (lists or numpy arrays; ``None`` = a free component at a via; ``qd`` omitted:
    rest at the start and goal, free at a via) or ``{"hand": {"position": [...],
    "angles": [...]}}``. ``limits``: overrides by their HTTP names (``max_velocity``,
    ...; a robot's position, velocity and effort limits may only be tightened).
    ``options``: :class:`~planners.problem.PlanOptions` fields
    (``torque_limits=True``, ``velocity_scaling=0.5``, ...).
    Returns a :class:`~planners.pipeline.PlanResult`: ``.plans["switching"]`` has
    ``.status``, ``.duration`` (s), ``.segments``. Raises the library's errors
    (``dynamics.errors``: InvalidRequest, UnknownRobot, UnreachablePose,
    InfeasibleProblem, ...) for a bad request, each naming the field."""
    from dynamics import robots
    from planners import pipeline, quick, request

    arm = robot if isinstance(robot, Arm) else robots.get(robot)
    opts = request.options_from_mapping(options) if options else quick.DEFAULT_OPTIONS
    if limits is None and quick.plain(opts):  # the common request: checked in one pass
        problem = quick.problem(arm, waypoints)
        if problem is not None:
            return pipeline.run(problem, methods, opts)
    problem = request.build(arm, list(waypoints), limits, options=opts)
    return pipeline.run(problem, methods, opts)
