"""Plan requests shared by the service tests (hand-checkable cases)."""

from __future__ import annotations

from typing import Any

Q0 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
Q1 = [0.5, 0.2, -0.3, 0.0, 0.1, 0.0]
Q2 = [0.8, 0.4, -0.6, 0.3, 0.2, -0.2]


def switching(robot: str = "puma560", **options: Any) -> dict[str, Any]:
    return {"robot": robot, "waypoints": [{"q": Q0}, {"q": Q1}, {"q": Q2}],
            "methods": ["switching"], "options": options}


def five_waypoints(robot: str = "puma560") -> dict[str, Any]:
    qs = [Q0, Q1, Q2, [0.4, 0.6, -0.9, 0.1, -0.3, 0.5], [0.0, 0.3, -0.2, -0.2, 0.0, 0.1]]
    return {"robot": robot, "waypoints": [{"q": q} for q in qs], "methods": ["switching"]}


def optimal(robot: str = "puma560") -> dict[str, Any]:
    return {"robot": robot, "waypoints": [{"q": Q0}, {"q": Q1}],
            "methods": ["switching", "optimal"], "options": {"allowed_planning_time": 20.0}}


def slow_optimal() -> dict[str, Any]:
    """An optimal plan with rigid-body torque limits: seconds to build (stack-notes)."""
    qs = [Q0, Q1, Q2, [0.4, 0.6, -0.9, 0.1, -0.3, 0.5], [0.0, 0.3, -0.2, -0.2, 0.0, 0.1]]
    return {"robot": "ur5", "waypoints": [{"q": q} for q in qs],
            "methods": ["optimal"],
            "options": {"torque_limits": True, "allowed_planning_time": 60.0}}
