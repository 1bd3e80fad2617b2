"""The servo client: fetch a plan from the service, execute it, report.

``run(url, robot, controller, request)`` POSTs the plan request (adding
``options.dynamics`` when the controller uses Paul's D/E), fetches the stored
plan back by id (GET /plans/{id}), runs the simulated arm along it at 1 kHz
with the chosen controller and returns a JSON-ready report.
``compare(url, robot, request)`` runs every controller on the same plan.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dynamics import robots, typical
from dynamics.errors import InvalidRequest, PhaseplanError
from dynamics.model import Arm
from dynamics.typical import TypicalTerms
from planners.motion import Plan, PlanTerms
from servo import audit, catalog, methods, report, simulate
from servo.reference import sample
from servo.transport import Transport

METHOD_PREFERENCE = ("switching", "topp", "optimal")


DEFAULT_MOTION = catalog.DEFAULT_MOTION


def default_request(arm: Arm, seed: int = 0) -> dict[str, Any]:
    """A seeded rest-to-rest request around the middle of the joint ranges
    (:data:`DEFAULT_MOTION`)."""
    rng = np.random.default_rng(seed)
    mid = 0.5 * (arm.min_position + arm.max_position)
    half = 0.5 * (arm.max_position - arm.min_position)
    q0 = mid + rng.uniform(-0.2, 0.2, arm.dof) * half
    q1 = np.clip(q0 + rng.uniform(-0.5, 0.5, arm.dof), arm.min_position, arm.max_position)
    return {"robot": arm.name, "waypoints": [{"q": q0.tolist()}, {"q": q1.tolist()}],
            "methods": ["switching"]}


def plan_from_json(body: dict[str, Any], method: str) -> Plan:
    """A :class:`Plan` from one entry of a plan response's ``plans`` (the wire
    shape of docs/service.md: segments with t, duration, q, qd, qdd, dynamics)."""
    segs = body["segments"]
    arrays = {k: np.array([s[k] for s in segs], dtype=float)
              for k in ("t", "duration", "q", "qd", "qdd")}
    dyn = [s.get("dynamics") for s in segs]
    terms = (PlanTerms(np.array([d["D"] for d in dyn], dtype=float),
                       np.array([d["E"] for d in dyn], dtype=float))
             if segs and all(d is not None for d in dyn) else None)
    return Plan.from_arrays(method, body["status"], arrays["t"], arrays["duration"],
                            arrays["q"], arrays["qd"], arrays["qdd"],
                            np.asarray(body["waypoint_times"], dtype=float),
                            float(body["compute_time"]), body.get("reason", ""),
                            dict(body.get("info", {})), terms)


def fetch_plan(url: str, robot: str, request: dict[str, Any] | None,
               dynamics: bool, store_typical: bool = False,
               arm: Arm | None = None) -> tuple[Plan, str]:
    """POST the request (with ``options.dynamics`` / ``options.typical`` if asked),
    GET it back by id; the first "ok" plan and the id. ``arm``: the robot
    (default: the built-in called ``robot``)."""
    arm = arm or robots.get(robot)
    req = dict(request) if request is not None else default_request(arm)
    named = req.setdefault("robot", robot)
    if named != robot:
        raise InvalidRequest(f"the request is for robot {named!r} but the servo was asked "
                             f"to run {robot!r}", pointer="/robot", request=named, robot=robot)
    for option, wanted in (("dynamics", dynamics), ("typical", store_typical)):
        if wanted:
            req["options"] = {**req.get("options", {}), option: True}
    with Transport(url) as http:
        plan_id = str(http.post_plan(req)["id"])
        stored = http.get_plan(plan_id)
    plans = stored.get("plans", {})
    for name in (*METHOD_PREFERENCE, *plans):
        body = plans.get(name)
        if body and body.get("status") == "ok" and body.get("segments"):
            return plan_from_json(body, name), plan_id
    raise PhaseplanError(f"the service returned no usable plan for {robot} (plan {plan_id})",
                         pointer="/plans", plan_id=plan_id,
                         statuses={k: v.get("status") for k, v in plans.items()})


def fetch_typical(url: str, plan_id: str) -> TypicalTerms:
    """The typical trajectory stored for plan ``plan_id`` (GET /plans/{id}/typical)."""
    with Transport(url) as http:
        return typical.from_arrays(http.get_typical(plan_id))


def _plan_info(plan: Plan, plan_id: str) -> dict[str, Any]:
    return {"id": plan_id, "method": plan.method, "duration": plan.duration,
            "segments": len(plan.segments),
            "has_dynamics": all(s.dynamics is not None for s in plan.segments)}


def execute(arm: Arm, plan: Plan, names: list[str],
            terms: TypicalTerms | None = None) -> list[tuple[simulate.Log, dict[str, Any]]]:
    """Run each named controller on the perfect plant along ``plan``; each log
    with its torque error against the exact recurrence (:mod:`servo.audit`).
    ``terms``: the stored typical trajectory for the typical controller."""
    ref = sample(plan)
    out = []
    for name in names:
        options = {"typical": terms} if methods.controller_class(name).needs_typical else {}
        ctl = methods.make(name, arm, ref, **options)
        rec = audit.audited(ctl)
        log = simulate.simulate(arm, ctl)
        out.append((log, audit.torque_error(ctl, rec)))
    return out


def _typical_info(terms: TypicalTerms, plan_id: str) -> dict[str, Any]:
    return {"plan_id": plan_id, "knots": terms.knots, "spacing": terms.spacing,
            "radius_q": terms.radius_q, "radius_qd": terms.radius_qd}


def run(url: str, robot: str, controller: str, request: dict[str, Any] | None = None, *,
        plot: str | None = None, typical_plan: str | None = None,
        arm: Arm | None = None) -> dict[str, Any]:
    """Fetch a plan, execute it with ``controller``, return the JSON report. The
    ``typical`` controller uses the typical trajectory stored for plan
    ``typical_plan`` (default: the plan itself, stored with ``options.typical``).
    ``arm``: the robot called ``robot`` on the service (default: the built-in)."""
    cls = methods.controller_class(controller)  # before any request
    arm = arm or robots.get(robot)
    own = cls.needs_typical and typical_plan is None
    plan, plan_id = fetch_plan(url, robot, request, cls.needs_dynamics, store_typical=own,
                               arm=arm)
    terms = fetch_typical(url, typical_plan or plan_id) if cls.needs_typical else None
    ((log, terr),) = execute(arm, plan, [controller], terms)
    out: dict[str, Any] = {"robot": robot, "plan": _plan_info(plan, plan_id),
                           "report": {**report.summarize(log), **terr}}
    if terms is not None:
        out["typical"] = _typical_info(terms, typical_plan or plan_id)
    if plot:
        out["plot"] = report.plot([log], plot)
    return out


def compare(url: str, robot: str, request: dict[str, Any] | None = None, *,
            plot: str | None = None, typical_plan: str | None = None,
            arm: Arm | None = None) -> dict[str, Any]:
    """Every controller on the same plan: rows and the markdown table."""
    arm = arm or robots.get(robot)
    plan, plan_id = fetch_plan(url, robot, request, True,
                               store_typical=typical_plan is None, arm=arm)
    terms = fetch_typical(url, typical_plan or plan_id)
    names = [n for n in methods.names() if methods.available(n)]
    runs = execute(arm, plan, names, terms)
    rows = [{**report.summarize(log), **terr} for log, terr in runs]
    out = {"robot": robot, "plan": _plan_info(plan, plan_id), "controllers": rows,
           "typical": _typical_info(terms, typical_plan or plan_id),
           "table": report.table(rows)}
    if plot:
        out["plot"] = report.plot([log for log, _ in runs], plot)
    return out
