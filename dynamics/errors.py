"""The one exception hierarchy of phaseplan.

Library code (``dynamics``, ``planners``, ``servo``) raises these; only
``service/errors.py`` turns them into HTTP problems and ``service/cli.py`` into
one-line messages. Every exception carries a stable ``code`` (listed in the
README) and the offending values as attributes, so a caller never has to parse
the message.
"""

from __future__ import annotations

from typing import Any


class PhaseplanError(Exception):
    """Base class. ``code`` is stable; ``pointer`` is a JSON pointer into the
    request when the error is about one field; ``values`` holds the offending
    values (JSON-serialisable)."""

    code = "phaseplan_error"
    status = 400

    def __init__(self, message: str, *, pointer: str = "", **values: Any) -> None:
        super().__init__(message)
        self.message = message
        self.pointer = pointer
        self.values = values

    def __str__(self) -> str:
        return f"{self.message} (at {self.pointer})" if self.pointer else self.message


class InvalidModel(PhaseplanError):
    """An arm model is malformed: non-finite numbers, negative mass, an
    inertia that no rigid body can have, an unknown joint type, bad URDF."""

    code = "invalid_model"
    status = 422


class InvalidRequest(PhaseplanError):
    """A request is malformed or violates a limit (wrong length, NaN, a
    waypoint outside its position limits, ...)."""

    code = "invalid_request"
    status = 422


class LimitsExceedRobot(InvalidRequest):
    """A request's position, velocity or effort limit is wider than the robot's:
    those are the hardware's and a request may only tighten them."""

    code = "limits_exceed_robot"
    status = 422


class UnknownRobot(PhaseplanError):
    code = "unknown_robot"
    status = 404


class UnreachablePose(PhaseplanError):
    """No joint configuration reaches the hand pose (within joint limits)."""

    code = "unreachable_pose"
    status = 422


class SingularConfiguration(PhaseplanError):
    """The Jacobian is singular where an inverse is needed."""

    code = "singular_configuration"
    status = 422


class InfeasibleProblem(PhaseplanError):
    """The planning problem has no solution under its limits."""

    code = "infeasible_problem"
    status = 422


class SolverTimeout(PhaseplanError):
    code = "solver_timeout"
    status = 504
