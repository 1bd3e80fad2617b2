"""The TOPP baseline: toppra along a fixed geometric path through the waypoints
(method "topp"). ``planner`` (plan, the fixed waypoints), ``paths`` (the linear and
spline paths), ``adapter`` (toppra's constraints and parametrization, imported on
first use)."""

from planners.methods import Capabilities, Context, Method
from planners.motion import Plan
from planners.problem import Problem
from planners.topp.adapter import METHOD as NAME
from planners.topp.adapter import SOLVER, ToppFailure
from planners.topp.planner import PATHS, fixed_waypoints, plan

#: The verifier's kinematic tolerance for toppra's plans (relative): its limits hold
#: at the gridpoints; between them the polyline path exceeded velocity by up to
#: 6.2e-8 of the bound (benchmarks/results.md); a larger excess is not ok.
TOLERANCE = 1e-7

__all__ = ["METHOD", "PATHS", "SOLVER", "ToppFailure", "fixed_waypoints", "plan"]


def _run(problem: Problem, context: Context) -> Plan:
    return plan(problem, reference=context.reference, path=context.options.topp_path,
                gridpoints=context.options.topp_gridpoints)


METHOD = Method(NAME, "time-optimal parametrization by toppra along a fixed path through "
                "the waypoints (free components from the switching plan)", Capabilities(
                    torque_limits=True, free_vias=False, in_request=False,
                    uses_reference=True, tolerance=TOLERANCE), _run)
