"""toppra, wrapped: the constraints and one time-optimal parametrization.

``toppra`` (which imports matplotlib) is imported on first use. The
constraints are joint velocity and acceleration and, with
``problem.torque_limits``, joint torque with the paper's recurrence as
``inv_dyn`` (batched). :func:`parametrize` returns the path velocities ṡ at
the gridpoints, or raises :class:`ToppFailure` with the status to report
(toppra's None, NaN and exceptions); :func:`grid_times` turns them into the
durations of the grid intervals under constant path acceleration. Only the
``seidel`` solver wrapper works in this environment. Units: SI.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dynamics import recurrence
from planners.motion import Status
from planners.problem import Problem

METHOD = "topp"
SOLVER = "seidel"


class ToppFailure(Exception):
    """A method-level failure with the status to report."""

    def __init__(self, status: Status, reason: str) -> None:
        super().__init__(reason)
        self.status: Status = status
        self.reason = reason


def toppra_module() -> Any:
    """Import toppra on first use (it imports matplotlib: ~1 s)."""
    import logging

    import toppra
    import toppra.algorithm
    import toppra.constraint

    logging.getLogger("toppra").setLevel(logging.ERROR)
    return toppra


def _constraints(problem: Problem) -> list[Any]:
    ta = toppra_module()
    lim = problem.limits
    out = [ta.constraint.JointVelocityConstraint(np.column_stack([lim.min_velocity,
                                                                  lim.max_velocity])),
           ta.constraint.JointAccelerationConstraint(np.column_stack([lim.min_acceleration,
                                                                      lim.max_acceleration]))]
    if problem.torque_limits:
        out.append(_torque_constraint(problem))
    return out


def _torque_constraint(problem: Problem) -> Any:
    """toppra's JointTorqueConstraint with our recurrence as ``inv_dyn``, evaluated
    in one batched call per coefficient instead of one call per gridpoint."""
    ta = toppra_module()
    arm = problem.arm

    def inv_dyn(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        return np.asarray(recurrence.torques(arm, q, qd, qdd))

    class BatchedTorque(ta.constraint.JointTorqueConstraint):  # type: ignore[misc,name-defined]
        def compute_constraint_params(self, path: Any, gridpoints: np.ndarray) -> Any:
            p, ps, pss = path.eval(gridpoints), path.evald(gridpoints), path.evaldd(gridpoints)
            zero = np.zeros_like(p)
            c = inv_dyn(p, zero, zero)
            a = inv_dyn(p, zero, ps) - c
            b = inv_dyn(p, ps, pss) - c
            dof = path.dof
            f = np.vstack([np.eye(dof), -np.eye(dof)])
            g = np.concatenate([self.tau_lim[:, 1], -self.tau_lim[:, 0]])
            return ta.constraint.canlinear_colloc_to_interpolate(
                a, b, c, f, g, None, None, gridpoints, identical=True)

    eff = problem.limits.max_effort
    return BatchedTorque(inv_dyn, np.column_stack([-eff, eff]), np.zeros(arm.dof))


def parametrize(problem: Problem, path: Any, grid: np.ndarray, sd_start: float,
                 sd_end: float) -> np.ndarray:
    """toppra's time-optimal path velocities ṡ at ``grid`` (raises ToppFailure)."""
    ta = toppra_module()
    try:
        algo = ta.algorithm.TOPPRA(_constraints(problem), path, gridpoints=grid,
                                   solver_wrapper=SOLVER)
        _, sd, _ = algo.compute_parameterization(sd_start, sd_end)
    except Exception as exc:  # toppra raises assorted errors on bad instances
        raise ToppFailure("failed", f"toppra raised {type(exc).__name__}: {exc}") from exc
    if sd is None or not np.all(np.isfinite(sd)):
        code = str(getattr(algo.problem_data.return_code, "value", "no parametrization"))
        status: Status = "infeasible" if "controllable" in code else "failed"
        raise ToppFailure(status, f"toppra: {code}")
    return np.clip(np.asarray(sd, float), 0.0, None)


def grid_times(grid: np.ndarray, sd: np.ndarray) -> np.ndarray:
    """Durations (N,) of the grid intervals under constant path acceleration."""
    ds = np.diff(grid)
    both = sd[:-1] + sd[1:]
    if np.any(both <= 0):
        raise ToppFailure("failed", "toppra returned zero path velocity on a whole interval")
    return 2 * ds / both
