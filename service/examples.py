"""Request examples of the OpenAPI spec (``openapi_examples`` of every request
body): Swagger UI's "Try it out" offers them, and tests/test_openapi_examples.py
posts each one to a fresh service and expects a 2xx answer.

SI units. The hand pose of ``PLAN_HAND`` is the Puma 560's hand at
q = (0.7, 0.5, -1.3, 0.3, 0.4, 0.6) rounded to 0.1 mm / 0.1 mrad, reached on
the branch right/down/flip.
"""

from __future__ import annotations

from typing import Any

Example = dict[str, Any]

START = [0.0, 0.8, -1.6, 0.0, 0.6, 0.0]
GOAL = [1.0, 0.4, -1.2, 0.5, 0.2, 1.0]
HAND = {"position": [0.6342, 0.338, 1.1651], "angles": [0.3944, 0.1783, 1.5889]}

PLAN: dict[str, Example] = {
    "joint": {"summary": "rest to rest in joint coordinates (0.9 s, the README's)",
              "value": {"robot": "puma560", "waypoints": [{"q": START}, {"q": GOAL}],
                        "methods": ["switching"]}},
    "free": {"summary": "a via with free components (null) and free velocity",
             "value": {"robot": "puma560",
                       "waypoints": [{"q": START}, {"q": [0.6, None, -1.2, 0.3, None, 0.5]},
                                     {"q": GOAL}]}},
    "hand": {"summary": "a via in hand coordinates on a chosen IK branch",
             "value": {"robot": "puma560",
                       "waypoints": [{"q": START},
                                     {"hand": HAND,
                                      "branch": {"arm": "right", "elbow": "down",
                                                 "wrist": "flip"}},
                                     {"q": GOAL}],
                       "options": {"dynamics": True}}},
    "hand_near": {"summary": "a via in hand coordinates nearest given joint values",
                  "value": {"robot": "puma560",
                            "waypoints": [{"q": START},
                                          {"hand": HAND,
                                           "near": [0.7, 0.7, -1.7, 0.2, 0.6, 0.7]},
                                          {"q": GOAL}]}},
    "torque_limits": {"summary": "torque limits: IPOPT keeps |tau| within 80 % of max_effort "
                                 "(a job: 202, poll /jobs/{id})",
                      "value": {"robot": "puma560", "waypoints": [{"q": START}, {"q": GOAL}],
                                "methods": ["switching", "optimal"],
                                "options": {"torque_limits": True, "effort_scaling": 0.8,
                                            "dynamics": True}}},
    "limits": {"summary": "tighter limits and half the acceleration",
               "value": {"robot": "ur5",
                         "waypoints": [{"q": [0.0, -1.2, 1.0, -0.5, 0.3, 0.0]},
                                       {"q": [0.8, -0.9, 0.6, -0.9, 0.5, 0.4]}],
                         "limits": {"max_velocity": [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]},
                         "options": {"acceleration_scaling": 0.5}}},
}

TWO_LINK_DH = {"rows": [
    {"a": 0.5, "mass": 1.0, "com": [-0.25, 0.0, 0.0], "inertia": [0.01, 0.02, 0.02],
     "max_velocity": 2.0, "max_effort": 20.0},
    {"a": 0.4, "mass": 0.5, "com": [-0.2, 0.0, 0.0], "inertia": [0.01, 0.01, 0.01],
     "max_velocity": 2.0, "max_effort": 10.0}]}

TWO_LINK_URDF = (
    '<robot name="two_link"><link name="base"/>'
    '<link name="upper"><inertial><origin xyz="0.25 0 0"/><mass value="1.0"/>'
    '<inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>'
    '<link name="fore"><inertial><origin xyz="0.2 0 0"/><mass value="0.5"/>'
    '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>'
    '<link name="hand"/>'
    '<joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>'
    '<axis xyz="0 0 1"/><limit lower="-2.5" upper="2.5" velocity="2.0" effort="20"/></joint>'
    '<joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>'
    '<origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>'
    '<limit lower="-2.5" upper="2.5" velocity="2.0" effort="10"/></joint>'
    '<joint name="tool" type="fixed"><parent link="fore"/><child link="hand"/>'
    '<origin xyz="0.4 0 0"/></joint></robot>')

ROBOT: dict[str, Example] = {
    "dh": {"summary": "a planar two-link arm as a DH table",
           "value": {"name": "example_dh", "dh": TWO_LINK_DH}},
    "urdf": {"summary": "the same arm as URDF, hand at the tool link, accelerations given",
             "value": {"name": "example_urdf", "urdf": TWO_LINK_URDF, "tool_link": "hand",
                       "max_acceleration": {"shoulder": 8.0, "elbow": 8.0}}},
}

ROBOT_REPLACE: dict[str, Example] = {
    "dh": {"summary": "a DH table (the POST body without name)", "value": {"dh": TWO_LINK_DH}},
}

FORWARD: dict[str, Example] = {
    "puma": {"summary": "hand pose and velocity of the Puma 560",
             "value": {"robot": "puma560", "q": [0.7, 0.5, -1.3, 0.3, 0.4, 0.6],
                       "qd": [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]}},
}

INVERSE: dict[str, Example] = {
    "puma": {"summary": "every joint solution of a hand pose, nearest 'near' first",
             "value": {"robot": "puma560", "hand": HAND,
                       "near": [0.7, 0.5, -1.3, 0.3, 0.4, 0.6]}},
}

DYNAMICS: dict[str, Example] = {
    "recurrence": {"summary": "joint torques by the paper's recurrence",
                   "value": {"robot": "puma560", "q": [0.0, 0.8, -1.6, 0.0, 0.6, 0.0],
                             "qd": [0.5, 0.0, 0.2, 0.0, 0.0, 0.0],
                             "qdd": [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]}},
    "payload": {"summary": "with a 1.5 kg payload, by Uicker/Kahn (Lagrange)",
                "value": {"robot": "puma560", "q": [0.0, 0.8, -1.6, 0.0, 0.6, 0.0],
                          "qd": [0.0] * 6, "qdd": [0.0] * 6, "method": "lagrange",
                          "payload": {"mass": 1.5, "com": [0.0, 0.0, 0.04],
                                      "inertia": [2e-3, 2e-3, 1e-3]}}},
}

#: (HTTP method, path) -> the examples of its body
BY_ROUTE: dict[tuple[str, str], dict[str, Example]] = {
    ("post", "/plans"): PLAN, ("post", "/robots"): ROBOT,
    ("put", "/robots/{name}"): ROBOT_REPLACE, ("post", "/kinematics/forward"): FORWARD,
    ("post", "/kinematics/inverse"): INVERSE, ("post", "/dynamics/inverse"): DYNAMICS,
}


def install(spec: dict[str, Any]) -> None:
    """Put every route's body examples into the OpenAPI document ``spec`` (OpenAPI 3.1
    ``examples`` of the request body's media type; Swagger UI lists them)."""
    for (method, path), examples in BY_ROUTE.items():
        body = spec["paths"][path][method]["requestBody"]["content"]["application/json"]
        body["examples"] = {k: dict(v) for k, v in examples.items()}
