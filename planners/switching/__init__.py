"""The paper's phase-plane planner (method "switching"): bang-bang profiles per
joint, all joints synchronised, the plan given by its switching points.

``planner`` (plan: the via choice, then one compiled call), ``profile`` (one joint
in the (x, v²) plane: minimum time, gap, profile of a given duration),
``synchronize`` (the common duration of every joint and their profiles),
``segments`` (the union of switching times as constant-acceleration segments, the
distance from the polyline), ``freevia/`` (choosing free via velocities and
positions). Every inner loop is compiled with numba (``planners.jit``).
"""

from planners.methods import Capabilities, Context, Method
from planners.motion import Plan
from planners.problem import Problem
from planners.switching.planner import DEVIATION_SAMPLES, MERGE_TOL, plan, warm_up

__all__ = ["DEVIATION_SAMPLES", "MERGE_TOL", "METHOD", "plan", "warm_up"]


def _run(problem: Problem, context: Context) -> Plan:
    return plan(problem, time_limit=context.time_limit)


METHOD = Method("switching", "the paper's phase-plane planner: bang-bang profiles, all "
                "joints synchronised, free vias chosen", Capabilities(
                    torque_limits=True, free_vias=True, in_request=True,
                    uses_reference=False), _run)
