"""The one planning pipeline: problem -> every method asked -> verify ->
(dynamics) -> compare -> a typed :class:`PlanResult`.

The switching plan is made first whenever a method asked for uses a reference
(``Capabilities.uses_reference``: a warm start, the free via values): it is
cheap. Every ok plan is checked by the independent verifier; with
``options.dynamics`` each gets Paul's D and E at every segment start and its
peak torques. A method's failure is its plan's status, never an exception
(a planner bug is logged and reported as "failed"). Called by the service (in
the request for switching-only plans, in a job worker otherwise), the CLI, the
batch runners and the library entry point ``planners.plan``.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from dynamics import recurrence
from dynamics.errors import InfeasibleProblem, PhaseplanError, SolverTimeout
from planners import jit, methods
from planners.checks.compare import Comparison, compare
from planners.checks.torque import TORQUE_FRACTIONS, sampled_torques
from planners.checks.verify import VerifyReport, verify
from planners.motion import Plan, PlanTerms, Status
from planners.problem import PlanOptions, Problem

log = logging.getLogger("phaseplan.pipeline")


@dataclass(frozen=True, eq=False)
class TorqueSummary:
    """Peak |τ| per joint over ``TORQUE_FRACTIONS`` of every segment, the effort
    limit and their ratio, (n,) each (N·m or N)."""

    peak: np.ndarray
    max_effort: np.ndarray
    ratio: np.ndarray


@dataclass(frozen=True, eq=False)
class MethodResult:
    """One method's plan with its independent check and torque summary."""

    plan: Plan
    verification: VerifyReport | None = None
    torque: TorqueSummary | None = None


class Deferred:
    """A value computed once, on first use (thread-safe): the comparison of a
    result, which a library call that reads only the plans never pays for."""

    __slots__ = ("_fn", "_lock", "_value")

    def __init__(self, fn: Callable[[], Comparison]) -> None:
        self._fn: Callable[[], Comparison] | None = fn
        self._value: Comparison | None = None
        self._lock = threading.Lock()

    def get(self) -> Comparison:
        with self._lock:
            if self._fn is not None:
                self._value, self._fn = self._fn(), None
        assert self._value is not None
        return self._value

    def __reduce__(self) -> tuple[Any, tuple[Comparison]]:
        """Pickled (and copied) as its value, computed if it was not yet."""
        return _ready, (self.get(),)


def _ready(value: Comparison) -> Deferred:
    """A :class:`Deferred` holding ``value``."""
    return Deferred(lambda: value)


@dataclass(frozen=True, eq=False, init=False)
class PlanResult:
    """Every method's result for one problem, compared; ``compute_time`` in s
    (planning and verification; the comparison is computed when first read)."""

    problem: Problem
    results: dict[str, MethodResult]
    compute_time: float
    _comparison: Deferred

    def __init__(self, problem: Problem, results: dict[str, MethodResult],
                 comparison: Comparison | Callable[[], Comparison],
                 compute_time: float) -> None:
        """``comparison``: the :class:`Comparison`, or a function computing it (called
        once, when ``comparison`` is first read)."""
        setattr_ = object.__setattr__  # a frozen dataclass's own __init__ does the same
        setattr_(self, "problem", problem)
        setattr_(self, "results", results)
        setattr_(self, "compute_time", compute_time)
        setattr_(self, "_comparison", Deferred(
            comparison if callable(comparison) else lambda: comparison))

    @property
    def comparison(self) -> Comparison:
        """The methods side by side (``checks.compare``), computed on first use."""
        return self._comparison.get()

    @property
    def plans(self) -> dict[str, Plan]:
        return {m: r.plan for m, r in self.results.items()}

    @property
    def robot(self) -> str:
        return self.problem.arm.name

    @property
    def joint_names(self) -> list[str]:
        return self.problem.arm.joint_names


def warm_up() -> str:
    """Compile or load every compiled kernel of the pipeline's methods and checks, and
    the built-in arms' compiled recurrence (torque-limited plans, torque checks);
    returns ``jit.BACKEND``. Called once per process before the first plan."""
    from dynamics import fast, robots

    methods.get("switching")
    from planners.checks import deviation  # noqa: F401  (registers its warm-up)

    backend = jit.warm_up()
    for name in robots.builtin_names():
        fast.compiled(robots.get(name))
    return backend


def run_method(name: str, problem: Problem, context: methods.Context) -> Plan:
    """One method's plan; a failure becomes a non-ok Plan, never an exception."""
    start = time.perf_counter()
    try:
        return methods.get(name).run(problem, context)
    except PhaseplanError as exc:
        status: Status = ("infeasible" if isinstance(exc, InfeasibleProblem)
                          else "timeout" if isinstance(exc, SolverTimeout) else "failed")
        return Plan.failed(name, status, f"{exc.code}: {exc}", time.perf_counter() - start)
    except Exception:  # a planner bug must not take the others down
        log.exception("planner %s crashed", name)
        return Plan.failed(name, "failed", f"the {name} planner failed unexpectedly "
                           "(an internal error, logged with its traceback)",
                           time.perf_counter() - start)


def attach_dynamics(problem: Problem, plan: Plan) -> tuple[Plan, TorqueSummary]:
    """D, E at every segment start (one batched call) and the peak |τ| per joint
    at ``TORQUE_FRACTIONS`` of every segment, against the problem's max_effort."""
    d_mat, e_vec = recurrence.terms(problem.arm, plan.q, plan.qd)
    tau = sampled_torques(problem.arm, plan, TORQUE_FRACTIONS)
    peak = np.max(np.abs(tau), axis=0)
    effort = problem.limits.max_effort
    summary = TorqueSummary(peak, effort, peak / effort)
    return plan.with_terms(PlanTerms(np.asarray(d_mat), np.asarray(e_vec))), summary


def _check(name: str, plan: Plan, problem: Problem) -> VerifyReport | None:
    """The independent check of an ok plan under the method's tolerances, the
    effort hard (None for a plan without segments or not ok)."""
    if not (plan.ok and plan.segment_count):
        return None
    caps = methods.get(name).capabilities
    return verify(plan, problem, caps.tolerance, caps.torque_tolerance, hard_effort=True)


def _over_effort(problem: Problem, report: VerifyReport | None) -> dict[str, Any] | None:
    """Where a kinematic plan asks more than the arm's known effort (the robot's,
    or the request's tighter, max_effort: a hard limit), as {joint, ratio}; else
    None."""
    if problem.torque_limits or report is None or report.beyond_effort is None:
        return None
    joint, ratio = report.beyond_effort
    return {"joint": joint, "ratio": ratio}


def _plans(problem: Problem, names: tuple[str, ...], options: PlanOptions
           ) -> tuple[Problem, dict[str, Plan], dict[str, VerifyReport | None]]:
    """Each method's plan, the switching plan first (and checked) when another
    uses it. Where the kinematic switching plan exceeds the arm's effort, every
    method plans with torque limits instead (the effort is hard): the problem
    planned is returned with the plans and the checks made."""
    plans: dict[str, Plan] = {}
    checked: dict[str, VerifyReport | None] = {}
    reference: Plan | None = None
    if "switching" in names or any(methods.get(m).capabilities.uses_reference for m in names):
        first = run_method("switching", problem, methods.Context(
            options.allowed_planning_time, None, options))
        report = _check("switching", first, problem)
        over = _over_effort(problem, report)
        if over is not None:
            problem = replace(problem, torque_limits=True)
            first = run_method("switching", problem, methods.Context(
                options.allowed_planning_time, None, options))
            first = first.with_info(effort={**first.info.get("effort", {}), "enforced": over})
            report = _check("switching", first, problem)
        reference = first if first.ok else None
        if "switching" in names:
            plans["switching"], checked["switching"] = first, report
    for m in names:
        if m != "switching":
            plans[m] = run_method(m, problem, methods.Context(
                options.allowed_planning_time, reference, options))
    return problem, plans, checked


def run(problem: Problem, names: Sequence[str] = ("switching",),
        options: PlanOptions | None = None) -> PlanResult:
    """Plan ``problem`` with every method in ``names`` (validated: InvalidRequest
    for an unknown or repeated one), verify and compare the plans. The result's
    problem has ``torque_limits`` set where the kinematic plan exceeded the arm's
    effort (``info["effort"]["enforced"]`` on the switching plan says where)."""
    start = time.perf_counter()
    opts = options if options is not None else PlanOptions()
    asked = methods.check(names)
    results: dict[str, MethodResult] = {}
    reports: dict[str, VerifyReport] = {}
    problem, plans, checked = _plans(problem, asked, opts)
    for m, p in plans.items():
        report = checked[m] if m in checked else _check(m, p, problem)
        if report is None:
            results[m] = MethodResult(p)
            continue
        reports[m] = report
        if not reports[m].ok:  # "ok" means verified: the plan is kept, for inspection
            p = p.with_status("failed", "the independent check failed: "
                              + "; ".join(reports[m].violations[:3]))
        torque = None
        if opts.dynamics:
            p, torque = attach_dynamics(problem, p)
        results[m] = MethodResult(p, reports[m], torque)
    return result(problem, results, reports, time.perf_counter() - start)


def result(problem: Problem, results: dict[str, MethodResult],
           reports: dict[str, VerifyReport], compute_time: float) -> PlanResult:
    """The :class:`PlanResult` of ``results``, its comparison deferred to first use."""
    plans = {m: r.plan for m, r in results.items()}
    return PlanResult(problem, results, lambda: compare(plans, problem, reports), compute_time)
