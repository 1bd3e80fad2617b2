"""The one planning pipeline: request -> problem -> every method -> verify ->
(dynamics) -> compare.

``solve(arm, request)`` is called by the HTTP service (in the request thread
for switching-only plans, in a job worker process otherwise), by the CLI
(``phaseplan plan`` / ``batch``) and by dask workers. ``request`` is a plan
request as a plain dict (the JSON shape of ``service.schemas.PlanRequest``).
The JSON codec of plans (``plan_to_dict`` here, ``plan_from_dict`` in
``planners.plan``, re-exported) is shared, so every caller writes and reads the
same shape.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from dynamics import recurrence
from dynamics.errors import InfeasibleProblem, PhaseplanError, SolverTimeout
from dynamics.model import Arm
from planners import jit, optimal, problem, switching, topp
from planners.checks import compare, verify
from planners.plan import Plan, SegmentDynamics, Status, jsonable, plan_from_dict

log = logging.getLogger("phaseplan.solve")

__all__ = ["METHODS", "MethodResult", "PlanResult", "attach_dynamics", "build_problem",
           "plan_from_dict", "plan_to_dict", "solve", "warm_up"]

METHODS = ("switching", "optimal", "topp")


@dataclass
class MethodResult:
    """One method's plan with its independent check and torque summary."""

    plan: Plan
    verification: dict[str, Any] | None = None
    torque: dict[str, list[float]] | None = None


@dataclass
class PlanResult:
    robot: str
    joint_names: list[str]
    results: dict[str, MethodResult]
    comparison: dict[str, Any] = field(default_factory=dict)
    limits: dict[str, list[float]] = field(default_factory=dict)
    compute_time: float = 0.0

    def to_dict(self, plan_id: str = "") -> dict[str, Any]:
        """The plan response (JSON-ready)."""
        return {"id": plan_id, "robot": self.robot, "joint_names": self.joint_names,
                "plans": {m: plan_to_dict(r.plan, r.verification, r.torque)
                          for m, r in self.results.items()},
                "comparison": self.comparison, "limits": self.limits}


def warm_up() -> str:
    """Compile or load every compiled kernel this pipeline uses (this module imports
    each kernel module, so all are registered with ``planners.jit``); returns
    ``jit.BACKEND``. Called once per process before the first solve."""
    return jit.warm_up()


def _floats(a: np.ndarray) -> list[Any]:
    if type(a) is np.ndarray and a.dtype == np.float64:
        return a.tolist()  # the usual case: asarray would double the cost (141 per plan)
    return np.asarray(a, dtype=float).tolist()


def plan_to_dict(plan: Plan, verification: dict[str, Any] | None = None,
                 torque: dict[str, list[float]] | None = None) -> dict[str, Any]:
    """One method's entry of the plan response: every field of
    ``service.schemas.MethodPlan`` (and ``SegmentOut``) in the model's order, None
    where absent, so the dict's JSON is the validated model's JSON."""
    segs = []
    for s in plan.segments:
        dyn = None if s.dynamics is None else {"D": _floats(s.dynamics.D),
                                               "E": _floats(s.dynamics.E)}
        segs.append({"t": float(s.t), "duration": float(s.duration), "q": _floats(s.q),
                     "qd": _floats(s.qd), "qdd": _floats(s.qdd), "dynamics": dyn})
    solver_status = plan.info.get("solver_status")
    return {
        "status": plan.status, "reason": plan.reason, "duration": plan.duration,
        "waypoint_times": [float(t) for t in plan.waypoint_times], "segments": segs,
        "compute_time": float(plan.compute_time),
        "solver_status": None if solver_status is None else str(solver_status),
        "verification": verification, "torque": torque, "info": jsonable(plan.info)}


def build_problem(arm: Arm, request: dict[str, Any]) -> problem.Problem:
    opts = request.get("options") or {}
    return problem.build(arm, list(request["waypoints"]), request.get("limits"),
                         velocity_scaling=float(opts.get("velocity_scaling", 1.0)),
                         acceleration_scaling=float(opts.get("acceleration_scaling", 1.0)),
                         torque_limits=bool(opts.get("torque_limits", False)))


def _run_method(method: str, prob: problem.Problem, warm: Plan | None,
                opts: dict[str, Any]) -> Plan:
    """One planner; a failure becomes a non-ok Plan, never an exception."""
    start = time.perf_counter()
    try:
        if method == "switching":
            return switching.plan(prob)
        if method == "optimal":
            return optimal.plan(prob, warm_start=warm,
                                time_limit=float(opts.get("allowed_planning_time", 10.0)))
        return topp.plan(prob, reference=warm, path=str(opts.get("topp_path", "linear")),
                         gridpoints=int(opts.get("topp_gridpoints", 100)))
    except PhaseplanError as exc:
        status: Status = ("infeasible" if isinstance(exc, InfeasibleProblem)
                          else "timeout" if isinstance(exc, SolverTimeout) else "failed")
        return Plan.failed(method, status, f"{exc.code}: {exc}",
                           time.perf_counter() - start)
    except Exception as exc:  # a planner bug must not take the others down
        log.exception("planner %s crashed", method)
        return Plan.failed(method, "failed", f"{type(exc).__name__}: {exc}",
                           time.perf_counter() - start)


def attach_dynamics(arm: Arm, plan: Plan, max_effort: np.ndarray | None = None
                    ) -> tuple[Plan, dict[str, list[float]]]:
    """D, E at every segment start (one batched call) and the peak |τ| per
    joint at ``compare.TORQUE_FRACTIONS`` of every segment, against ``max_effort``
    (N·m or N, shape (n,); the problem's limit, the arm's when None)."""
    q = np.stack([s.q for s in plan.segments])
    qd = np.stack([s.qd for s in plan.segments])
    d_mat, e_vec = recurrence.terms(arm, q, qd)
    segs = [replace(s, dynamics=SegmentDynamics(np.asarray(d_mat[k]), np.asarray(e_vec[k])))
            for k, s in enumerate(plan.segments)]
    tau = compare.sampled_torques(arm, plan, compare.TORQUE_FRACTIONS)
    peak = np.max(np.abs(np.asarray(tau)), axis=0)
    effort = arm.max_effort if max_effort is None else np.asarray(max_effort, dtype=float)
    torque = {"peak": _floats(peak), "max_effort": _floats(effort),
              "ratio": _floats(peak / effort)}
    return replace(plan, segments=segs), torque


def solve(arm: Arm, request: dict[str, Any],
          prebuilt: problem.Problem | None = None) -> PlanResult:
    """Plan ``request`` (a plan-request dict) on ``arm`` with every method asked.

    Raises the library's errors for a bad problem (before any method runs);
    a method that fails reports a non-ok status instead. ``prebuilt``:
    ``build_problem(arm, request)`` if the caller already built it (used
    unless the request carries a payload, which changes the arm)."""
    start = time.perf_counter()
    opts = request.get("options") or {}
    payload = opts.get("payload")
    if payload:
        from dynamics import payload as payload_mod

        arm = arm.with_payload(payload_mod.from_inertia(
            float(payload["mass"]), np.asarray(payload.get("com", [0, 0, 0]), dtype=float),
            np.asarray(payload.get("inertia", [0, 0, 0]), dtype=float),
            pointer="/options/payload"))
    prob = (prebuilt if prebuilt is not None and not payload
            else build_problem(arm, request))
    methods = [m for m in METHODS if m in request.get("methods", ["switching"])]
    plans: dict[str, Plan] = {}
    # switching always runs: it is cheap and warm-starts / guides the baselines.
    first = _run_method("switching", prob, None, opts)
    warm = first if first.ok else None
    if "switching" in methods:
        plans["switching"] = first
    for m in methods:
        if m != "switching":
            plans[m] = _run_method(m, prob, warm, opts)
    results: dict[str, MethodResult] = {}
    reports: dict[str, verify.VerifyReport] = {}
    for m, p in plans.items():
        res = MethodResult(p)
        if p.ok and p.segments:
            reports[m] = verify.verify(p, prob)
            res.verification = jsonable(reports[m].to_dict())
            if opts.get("dynamics"):
                res.plan, res.torque = attach_dynamics(arm, p, prob.limits.max_effort)
        results[m] = res
    comparison = jsonable(compare.compare({m: r.plan for m, r in results.items()}, prob,
                                           reports))
    lim = prob.limits
    limits = {k: _floats(getattr(lim, k)) for k in problem.LIMIT_KEYS}
    return PlanResult(arm.name, arm.joint_names, results, comparison, limits,
                      time.perf_counter() - start)
