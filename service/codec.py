"""The JSON of plans: the library's typed results as the HTTP response's shape,
and back (for the stored plans' trajectory, plots and views).

:func:`plan_response` writes every field of ``schemas.PlanResponse`` (and of
``MethodPlan``, ``SegmentOut``) in the models' order, with None where absent, so
pydantic's JSON of the dict equals the validated model's JSON and the response
can be serialised once (tests/test_service_api.py checks the bytes). JSON exists
only in service/.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Collection, Mapping
from typing import Any

import numpy as np

from dynamics import ik_branch
from planners.checks.compare import Comparison
from planners.checks.verify import VerifyReport
from planners.motion import Plan, PlanTerms
from planners.pipeline import MethodResult, PlanResult, TorqueSummary
from planners.problem import LIMIT_KEYS, Limits


def jsonable(value: Any) -> Any:
    """``value`` made safe for strict JSON: mappings (keys as str), lists/tuples,
    dataclasses, numpy arrays and scalars become plain Python; NaN/±inf become the
    strings "nan"/"inf"/"-inf"; anything else unknown becomes its ``str``."""
    kind = type(value)
    if kind is str or kind is int or kind is bool or value is None:
        return value  # the common leaves first: isinstance(_, Mapping) is slow
    if kind is float:
        return value if math.isfinite(value) else str(value)
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray | np.generic):
        return jsonable(value.tolist())
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return jsonable({f.name: getattr(value, f.name) for f in dataclasses.fields(value)})
    if isinstance(value, float):
        return value if np.isfinite(value) else str(value)
    if isinstance(value, bool | int | str):
        return value
    return str(value)


def _floats(a: np.ndarray) -> list[Any]:
    if type(a) is np.ndarray and a.dtype == np.float64:
        return a.tolist()  # the usual case: asarray would double the cost
    return np.asarray(a, dtype=float).tolist()


def _segments(plan: Plan) -> list[dict[str, Any]]:
    starts, durs = plan.starts.tolist(), plan.durations.tolist()
    q, qd, qdd = plan.q.tolist(), plan.qd.tolist(), plan.qdd.tolist()
    terms = plan.terms
    dyn: list[Any] = ([None] * len(starts) if terms is None else
                      [{"D": d, "E": e} for d, e in zip(terms.D.tolist(), terms.E.tolist(),
                                                        strict=True)])
    return [{"t": t, "duration": d, "q": a, "qd": b, "qdd": c, "dynamics": y}
            for t, d, a, b, c, y in zip(starts, durs, q, qd, qdd, dyn, strict=True)]


def _torque(summary: TorqueSummary | None) -> dict[str, list[float]] | None:
    if summary is None:
        return None
    return {"peak": _floats(summary.peak), "max_effort": _floats(summary.max_effort),
            "ratio": _floats(summary.ratio)}


def verification(report: VerifyReport | None) -> dict[str, Any] | None:
    return None if report is None else jsonable(dataclasses.asdict(report))


def method_plan(result: MethodResult) -> dict[str, Any]:
    """One method's entry of the plan response (``schemas.MethodPlan``'s fields).
    A method without a plan (status not "ok") has ``duration`` None: the library's
    0.0 is no duration."""
    plan = result.plan
    solver_status = plan.info.get("solver_status")
    return {
        "status": plan.status, "reason": plan.reason,
        "duration": plan.duration if plan.ok else None,
        "waypoint_times": _floats(plan.waypoint_times), "segments": _segments(plan),
        "compute_time": float(plan.compute_time),
        "solver_status": None if solver_status is None else str(solver_status),
        "verification": verification(result.verification), "torque": _torque(result.torque),
        "info": jsonable(plan.info)}


def comparison(comp: Comparison) -> dict[str, Any]:
    return {"rows": [jsonable(r) for r in comp.rows], "best": comp.best,
            "best_duration": comp.best_duration}


def limits(lim: Limits) -> dict[str, list[float]]:
    return {k: _floats(getattr(lim, k)) for k in LIMIT_KEYS}


def _nullable(a: np.ndarray) -> list[float | None]:
    return [None if math.isnan(x) else x for x in a.tolist()]


def waypoints(result: PlanResult, hand: Collection[int] = ()) -> list[dict[str, Any]]:
    """What was decided at every waypoint (``schemas.WaypointOut``'s fields): q and qd
    as planned, read from the switching plan (else the first ok plan) at its
    waypoint_times; the components the planner chose (free in the problem); the IK
    branch of the hand waypoints (indices ``hand``) of an arm with branches."""
    problem = result.problem
    ok = [m for m, r in result.results.items() if r.plan.ok and r.plan.segment_count]
    source = "switching" if "switching" in ok else (ok[0] if ok else None)
    states: list[tuple[float | None, list[Any], list[Any]]]
    if source is None:
        states = [(None, _nullable(w.q), _nullable(w.qd)) for w in problem.waypoints]
    else:
        plan = result.results[source].plan
        times = plan.waypoint_times
        q, qd, _ = plan.trajectory().at_time(times)
        states = [(float(t), a.tolist(), b.tolist()) for t, a, b in zip(times, q, qd,
                                                                         strict=True)]
    out = []
    for i, (w, (t, q_i, qd_i)) in enumerate(zip(problem.waypoints, states, strict=True)):
        branch = ik_branch.classify(problem.arm, w.q) if i in hand else None
        out.append({"t": t, "q": q_i, "qd": qd_i,
                    "free_q": np.flatnonzero(w.free_q).tolist(),
                    "free_qd": np.flatnonzero(w.free_qd).tolist(), "hand": i in hand,
                    "branch": None if branch is None else branch.as_dict(), "method": source})
    return out


def plan_response(result: PlanResult, plan_id: str,
                  hand: Collection[int] = ()) -> dict[str, Any]:
    """The plan response (``schemas.PlanResponse``'s fields, JSON-ready); ``hand``:
    the indices of the request's hand waypoints."""
    return {"id": plan_id, "robot": result.robot, "joint_names": result.joint_names,
            "plans": {m: method_plan(r) for m, r in result.results.items()},
            "comparison": comparison(result.comparison),
            "limits": limits(result.problem.limits), "waypoints": waypoints(result, hand)}


def plan_from_dict(method: str, d: Mapping[str, Any]) -> Plan:
    """The :class:`Plan` of one JSON plan entry (verification and torque dropped)."""
    segs = d["segments"]
    n = len(segs[0]["q"]) if segs else 0

    def column(key: str) -> np.ndarray:
        return np.array([s[key] for s in segs], dtype=float).reshape(len(segs), n)

    terms = None
    if segs and all(s.get("dynamics") is not None for s in segs):
        terms = PlanTerms(np.array([s["dynamics"]["D"] for s in segs], dtype=float),
                          np.array([s["dynamics"]["E"] for s in segs], dtype=float))
    return Plan.from_arrays(method, d["status"], np.array([s["t"] for s in segs], dtype=float),
                            np.array([s["duration"] for s in segs], dtype=float),
                            column("q"), column("qd"), column("qdd"),
                            np.asarray(d["waypoint_times"], dtype=float),
                            float(d["compute_time"]), d.get("reason", ""),
                            dict(d.get("info", {})), terms)
