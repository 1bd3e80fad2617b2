"""The exact time-optimal baseline: the request as a free-time NLP solved by CasADi +
IPOPT (method "optimal").

``planner`` (plan: warm start, solves, result), ``nlp`` (decision vector, constraints,
bounds, the built solver), ``solver`` (per-process cache by problem shape, prebuild,
one deadline-bounded solve), ``starts`` (initial points), ``polish`` (exact
re-integration of the answer), ``process`` (a solve in a killable subprocess).
"""

from planners.optimal.nlp import (
    IPOPT_OPTIONS,
    KINEMATIC_OPTIONS,
    TORQUE_FRACTIONS,
    TORQUE_HULL,
    TORQUE_SEGMENTS,
    Layout,
)
from planners.optimal.planner import (
    METHOD,
    TORQUE_BETWEEN_CHECKS,
    TORQUE_BETWEEN_CHECKS_MAX,
    check_time_limit,
    plan,
)
from planners.optimal.polish import polish
from planners.optimal.process import plan_in_subprocess
from planners.optimal.solver import WALL_BUCKETS, prebuild, solve_once, wall_bucket

__all__ = ["IPOPT_OPTIONS", "KINEMATIC_OPTIONS", "METHOD", "TORQUE_BETWEEN_CHECKS",
           "TORQUE_BETWEEN_CHECKS_MAX", "TORQUE_FRACTIONS", "TORQUE_HULL", "TORQUE_SEGMENTS",
           "WALL_BUCKETS", "Layout", "check_time_limit", "plan", "plan_in_subprocess", "polish",
           "prebuild", "solve_once", "wall_bucket"]
