"""The TOPP baseline: toppra along a fixed geometric path through the waypoints
(method "topp"). ``planner`` (plan, the fixed waypoints), ``paths`` (the linear and
spline paths), ``adapter`` (toppra's constraints and parametrization, imported on
first use)."""

from planners.topp.adapter import METHOD, SOLVER, ToppFailure
from planners.topp.planner import PATHS, fixed_waypoints, plan

__all__ = ["METHOD", "PATHS", "SOLVER", "ToppFailure", "fixed_waypoints", "plan"]
