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


PANDA_WAYPOINTS = [
    [0.007, 0.27, -0.214, -1.302, -0.113, 1.821, 0.197],
    [-0.054, 0.03, -0.283, -1.419, 0.023, 1.765, 0.173],
    [-0.118, -0.028, -0.22, -1.629, -0.178, 1.725, 0.15],
    [-0.132, -0.009, 0.288, -1.294, 0.135, 1.892, -0.134],
    [-0.204, 0.282, 0.01, -1.801, 0.074, 2.034, 0.068],
    [0.25, -0.276, 0.017, -1.595, -0.263, 1.952, 0.212],
    [0.056, -0.144, 0.204, -1.565, 0.007, 2.019, -0.211],
    [0.192, 0.11, 0.172, -1.756, 0.181, 1.682, -0.251]]


def slow_optimal() -> dict[str, Any]:
    """A minimum-time plan with rigid-body torque limits, Panda, 8 waypoints: about
    20 s of IPOPT here (measured), so it is certainly still running when a test
    cancels it or a 1 s hard limit kills it."""
    return {"robot": "panda", "waypoints": [{"q": q} for q in PANDA_WAYPOINTS],
            "methods": ["optimal"],
            "options": {"torque_limits": True, "allowed_planning_time": 60.0}}
