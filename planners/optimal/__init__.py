"""The exact time-optimal baseline: the request as a free-time NLP solved by CasADi +
IPOPT (method "optimal").

``planner`` (plan: warm start, solves, result), ``nlp`` (decision vector, constraints,
bounds, the built solver), ``solver`` (per-process cache by problem shape, prebuild,
one deadline-bounded solve), ``starts`` (initial points), ``polish`` (exact
re-integration of the answer), ``process`` (a solve in a killable subprocess).
"""

from planners.methods import Capabilities, Context, Method
from planners.motion import Plan
from planners.optimal.nlp import (
    IPOPT_OPTIONS,
    KINEMATIC_OPTIONS,
    TORQUE_FRACTIONS,
    TORQUE_HULL,
    TORQUE_SEGMENTS,
    Layout,
)
from planners.optimal.planner import METHOD as NAME
from planners.optimal.planner import (
    TORQUE_BETWEEN_CHECKS,
    TORQUE_BETWEEN_CHECKS_MAX,
    TORQUE_TOLERANCE,
    check_time_limit,
    plan,
)
from planners.optimal.polish import polish
from planners.optimal.process import plan_in_subprocess
from planners.optimal.solver import WALL_BUCKETS, prebuild, solve_once, wall_bucket
from planners.problem import Problem

__all__ = [
    "IPOPT_OPTIONS",
    "KINEMATIC_OPTIONS",
    "METHOD",
    "TORQUE_BETWEEN_CHECKS",
    "TORQUE_BETWEEN_CHECKS_MAX",
    "TORQUE_FRACTIONS",
    "TORQUE_HULL",
    "TORQUE_SEGMENTS",
    "TORQUE_TOLERANCE",
    "WALL_BUCKETS",
    "Layout",
    "check_time_limit",
    "plan",
    "plan_in_subprocess",
    "polish",
    "prebuild",
    "solve_once",
    "wall_bucket",
]


def _run(problem: Problem, context: Context) -> Plan:
    return plan(problem, warm_start=context.reference, time_limit=context.time_limit)


METHOD = Method(NAME, "the exact time-optimal baseline: a free-time NLP solved by "
                "CasADi + IPOPT, warm-started from the switching plan", Capabilities(
                    torque_limits=True, free_vias=True, in_request=False,
                    uses_reference=True, torque_tolerance=TORQUE_TOLERANCE), _run)
