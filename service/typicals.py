"""Typical trajectories of stored plans: computed (in the request thread or the
job worker, where the plan is made) and kept in the store as their JSON.

``options.typical`` on POST /plans stores one for the first "ok" method of the
new plan; POST /plans/{id}/typical for any stored plan (``method``, ``spacing``).
The terms are :mod:`dynamics.typical`'s; their JSON is
:class:`service.schemas_servo.TypicalTerms`.
"""

from __future__ import annotations

from typing import Any

from pydantic_core import to_json

from dynamics import typical
from dynamics.errors import InvalidRequest
from dynamics.model import Arm
from service import codec


def first_ok(response: dict[str, Any], method: str | None = None) -> str:
    """The method whose plan to use: ``method`` if it is ok, else the first ok one."""
    plans = response.get("plans", {})
    if method is not None:
        if plans.get(method, {}).get("status") != "ok":
            raise InvalidRequest(f"the plan has no usable {method!r} result (query 'method')",
                                 pointer="/method", method=method,
                                 available=[m for m, p in plans.items() if p["status"] == "ok"])
        return method
    for m, p in plans.items():
        if p.get("status") == "ok" and p.get("segments"):
            return m
    raise InvalidRequest("no method produced a plan to store as typical", pointer="/plans",
                         statuses={m: p.get("status") for m, p in plans.items()})


def compute(arm: Arm, response: dict[str, Any], method: str | None = None,
            spacing: float = typical.SPACING) -> tuple[dict[str, Any], bytes]:
    """(summary, JSON of the full terms) of the typical trajectory of one method's
    plan in a plan ``response``."""
    m = first_ok(response, method)
    plan = codec.plan_from_dict(m, response["plans"][m])
    traj = plan.trajectory()
    terms = typical.along(arm, plan.duration, lambda t: traj.at_time(t)[:2], spacing)
    summary = {"plan_id": response["id"], "method": m, "robot": response["robot"],
               "arm_hash": terms.arm_hash, "dof": terms.dof, "knots": terms.knots,
               "spacing": terms.spacing, "duration": plan.duration,
               "radius_q": terms.radius_q, "radius_qd": terms.radius_qd,
               "url": f"/plans/{response['id']}/typical"}
    arrays = terms.to_arrays()
    return summary, to_json({**arrays, **summary})


def for_request(arm: Arm, wanted: bool, response: dict[str, Any]) -> bytes | None:
    """The typical terms' JSON when the request asked for ``options.typical``
    (``arm``: the arm the plan was made with, payload included)."""
    return compute(arm, response)[1] if wanted else None
