"""An independent checker for any plan: integrates the segments exactly and
measures every limit, the continuity and the waypoints.

It shares no logic with ``phase.py``/``switching.py``: it only reads the
plan's segments (t, duration, q, qd, qdd) and the problem's limits and
waypoints. Positions are checked at both ends of every segment and at the
interior turning point where qd crosses 0 (the only place a quadratic in
time has an interior extremum); velocities are linear on a segment, so its
ends suffice; accelerations are constant.

Relative errors: a velocity or acceleration excess is divided by the bound
it exceeds (|max| or |min|); a position excess, a continuity jump, a
waypoint miss or a time gap by a scale ``max(1, position range)`` for
positions, ``max(|min_velocity|, max_velocity)`` for velocities, and
``max(1, duration)`` for times.

The errors are computed by compiled kernels (``planners.checks.fast``: the same
formulas element by element, so the same numbers) and the torques at the sample
states by one call of the compiled C recurrence; a plan the kernels do not pass
is checked again by the numpy statement here, which words the report. The numpy
statement as it was is the test oracle ``tests/reference/verify.py``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dynamics.cache import arm_cache
from dynamics.model import Arm
from planners.checks import fast as kernels
from planners.checks.torque import DENSE, SPARSE, peak_ratio
from planners.motion import Plan
from planners.problem import Limits, Problem


@dataclass
class VerifyReport:
    """``max_torque_ratio``: the largest |tau_j| / max_effort_j along the plan (dense
    samples with a bound between them under torque limits, ``checks.torque``);
    with torque limits ``ok`` needs it within ``effort_scaling`` (+ the tolerance)."""

    ok: bool
    max_violation: float
    continuity_error: float
    waypoint_error: float
    violations: list[str] = field(default_factory=list)
    max_torque_ratio: float | None = None
    #: The joint of ``max_torque_ratio``.
    max_torque_joint: int | None = None
    #: (joint, ratio) where a plan checked with ``hard_effort`` asks more than a
    #: joint's known effort (the robot's, or the request's tighter one); else None.
    beyond_effort: tuple[int, float] | None = None


def _arrays(plan: Plan) -> tuple[np.ndarray, ...]:
    """starts, durations (S,), q, qd, qdd (S, n): C-contiguous float arrays."""
    return tuple(np.ascontiguousarray(a, dtype=float)
                 for a in (plan.starts, plan.durations, plan.q, plan.qd, plan.qdd))


def _excess(values: np.ndarray, lo: np.ndarray, hi: np.ndarray,
            scale_lo: np.ndarray, scale_hi: np.ndarray) -> np.ndarray:
    """Relative amount by which values (m, n) leave [lo, hi] (0 inside)."""
    return np.maximum(np.maximum(values - hi, 0.0) / scale_hi,
                      np.maximum(lo - values, 0.0) / scale_lo)


def _states(t: np.ndarray, dur: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
            when: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(q, qd), (W, n) each, at times ``when`` (W,) by exact integration of the
    segment holding each time (the first or last segment outside the plan)."""
    k = np.clip(np.searchsorted(t, when, side="right") - 1, 0, len(t) - 1)
    tau = np.minimum(np.maximum(when - t[k], 0.0), dur[k])[:, None]
    return q[k] + qd[k] * tau + 0.5 * qdd[k] * tau * tau, qd[k] + qdd[k] * tau


def verify(plan: Plan, problem: Problem, tol: float = 1e-9,
           torque_tol: float = 1e-6, hard_effort: bool = False) -> VerifyReport:
    """Check ``plan`` against ``problem``; ``ok`` when every relative error is
    at most ``tol`` and, with ``problem.torque_limits``, every joint's torque
    within ``effort_scaling`` x max_effort x (1 + ``torque_tol``); with
    ``hard_effort`` (what the pipeline answers) within max_effort x (1 +
    ``torque_tol``) without torque limits too: the arm cannot exert more. Returns the
    worst limit violation, the worst continuity error, the worst waypoint error,
    the largest torque ratio and readable descriptions.

    The kinematic errors are computed by the compiled kernels (``checks.fast``);
    a plan they do not pass is checked again by the numpy statement below, which
    words the report (the same numbers)."""
    if not plan.ok or not plan.segment_count:
        return VerifyReport(False, np.inf, np.inf, np.inf, [f"no plan: {plan.reason}"])
    errors = _compiled_errors(plan, problem, tol)
    if errors is None:
        return _verify_numpy(plan, problem, tol, torque_tol, hard_effort)
    msgs: list[str] = []
    ratio, joint, torque_ok, beyond = _torques(plan, problem, torque_tol, hard_effort, msgs)
    return VerifyReport(torque_ok, errors[0], errors[1], errors[2], msgs, ratio, joint, beyond)


def _compiled_errors(plan: Plan, problem: Problem, tol: float
                     ) -> tuple[float, float, float] | None:
    """(worst limit excess, continuity, waypoint error) by the compiled kernels when
    all are within ``tol``; None otherwise (a violation, a non-finite number, a shape
    or waypoint count that does not fit: the numpy statement reports it)."""
    t, dur, q, qd, qdd = _arrays(plan)
    times = np.ascontiguousarray(plan.waypoint_times, dtype=float)
    if q.shape[1:] != (problem.dof,) or times.shape != (len(problem.waypoints),):
        return None
    lim, (want_q, want_qd) = problem.limits, _wanted(problem)
    errors = kernels.errors(t, dur, q, qd, qdd, times, want_q, want_qd, lim.min_position,
                            lim.max_position, lim.min_velocity, lim.max_velocity,
                            lim.min_acceleration, lim.max_acceleration, tol)
    return errors if max(errors) <= tol else None


def _verify_numpy(plan: Plan, problem: Problem, tol: float, torque_tol: float,
                  hard_effort: bool) -> VerifyReport:
    """:func:`verify` by numpy, with the report's messages."""
    msgs: list[str] = []
    arrays = _arrays(plan)
    n = problem.dof
    if arrays[2].shape[1:] != (n,):
        return VerifyReport(False, np.inf, np.inf, np.inf, [f"segments are not {n}-joint"])
    times = np.asarray(plan.waypoint_times, dtype=float)
    if not all(np.isfinite(a).all() for a in (*arrays, times)):
        # NaN compares False with every bound, so it would pass the checks below
        return VerifyReport(False, np.inf, np.inf, np.inf,
                            ["a segment or waypoint time holds a non-finite number"])
    lim = problem.limits
    pos_scale, vel_scale = _scales(problem)
    worst = _limit_excess(arrays, lim, pos_scale, tol, msgs)
    continuity = _continuity(arrays, pos_scale, vel_scale, tol, msgs)
    wp_err = _waypoints(plan, problem, arrays, pos_scale, vel_scale, tol, msgs)
    bad = max(worst, continuity, wp_err)
    ratio, joint, torque_ok, beyond = _torques(plan, problem, torque_tol, hard_effort, msgs)
    return VerifyReport(bool(bad <= tol) and torque_ok, worst, continuity, wp_err, msgs, ratio,
                        joint, beyond)


def _scales(problem: Problem) -> tuple[np.ndarray, np.ndarray]:
    """The position scale max(1, range) and velocity scale max(|min|, max), (n,) each."""
    lim = problem.limits
    return (np.maximum(1.0, lim.max_position - lim.min_position),
            np.maximum(-lim.min_velocity, lim.max_velocity))


def _wanted(problem: Problem) -> tuple[np.ndarray, np.ndarray]:
    """The waypoints' q and qd (W, n), NaN where free."""
    return (np.array([wp.q for wp in problem.waypoints], dtype=float),
            np.array([wp.qd for wp in problem.waypoints], dtype=float))


def _torques(plan: Plan, problem: Problem, tol: float, hard: bool, msgs: list[str]
             ) -> tuple[float, int, bool, tuple[int, float] | None]:
    """The largest |tau| / max_effort (dense under torque limits), its joint,
    whether it is within the allowed share of the effort, and (joint, ratio) beyond
    a known effort when ``hard`` (without torque limits the effort is hard where
    the robot's description gives it; a nominal one, ``effort_known`` False, is not)."""
    per = peak_ratio(problem.arm, plan, problem.limits.max_effort,
                     DENSE if problem.torque_limits else SPARSE)
    values = per.tolist()
    if any(v != v for v in values):  # NaN: numpy's max and argmax (the first NaN)
        top, j = float(per.max()), int(np.argmax(per))
    else:
        top = max(values)
        j = values.index(top)
    if problem.torque_limits and not top <= problem.effort_scaling * (1.0 + tol):
        msgs.append(f"torque of joint {j} reaches {top:.9g} of its max_effort, above the "
                    f"allowed {problem.effort_scaling:.9g} (effort_scaling)")
        return top, j, False, None
    hard_per = np.where(_effort_known(problem.arm), per, 0.0)
    k = int(np.argmax(hard_per))
    if hard and not hard_per[k] <= 1.0 + tol:  # the arm cannot exert more
        msgs.append(f"torque of joint {k} reaches {hard_per[k]:.9g} of its max_effort: "
                    "beyond what the arm can exert (plan with options.torque_limits)")
        return top, j, False, (k, float(hard_per[k]))
    return top, j, True, None


@arm_cache(64)
def _effort_known(arm: Arm) -> np.ndarray:
    """Whether the description gives each joint's effort limit (n,) bool."""
    return np.array([jt.limits.effort_known for jt in arm.joints])


def _ends(arrays: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(q, qd) (S, n) at the end of every segment, by exact integration."""
    _, dur, q, qd, qdd = arrays
    h = dur[:, None]
    return q + qd * h + 0.5 * qdd * h * h, qd + qdd * h


def _limit_excess(arrays: tuple[np.ndarray, ...], lim: Limits, pos_scale: np.ndarray,
                  tol: float, msgs: list[str]) -> float:
    """The worst relative excess of position (segment ends and the interior turning
    point where qd crosses 0), velocity (ends) and acceleration over their limits."""
    _, dur, q, qd, qdd = arrays
    q_end, qd_end = _ends(arrays)
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = np.where(qdd != 0.0, -qd / qdd, -1.0)
    inside = (tau > 0.0) & (tau < dur[:, None])
    q_turn = np.where(inside, q + qd * tau + 0.5 * qdd * tau * tau, q)
    checks = {
        "position": (np.concatenate([q, q_end, q_turn]), lim.min_position, lim.max_position,
                     pos_scale, pos_scale),
        "velocity": (np.concatenate([qd, qd_end]), lim.min_velocity, lim.max_velocity,
                     -lim.min_velocity, lim.max_velocity),
        "acceleration": (qdd, lim.min_acceleration, lim.max_acceleration,
                         -lim.min_acceleration, lim.max_acceleration),
    }
    worst = 0.0
    for name, (vals, lo, hi, slo, shi) in checks.items():
        exc = _excess(vals, lo, hi, slo, shi)
        top = float(exc.max(initial=0.0))
        worst = max(worst, top)
        if top > tol:
            r, j = np.unravel_index(int(np.argmax(exc)), exc.shape)
            msgs.append(f"{name} of joint {j} is {vals[r, j]:.12g}, outside "
                        f"[{lo[j]:.12g}, {hi[j]:.12g}] (relative {exc[r, j]:.3g})")
    if (dur < 0).any():  # (non-finite numbers were rejected before)
        worst = max(worst, np.inf)
        msgs.append("a segment has a negative or non-finite duration")
    return worst


def _continuity(arrays: tuple[np.ndarray, ...], pos_scale: np.ndarray, vel_scale: np.ndarray,
                tol: float, msgs: list[str]) -> float:
    """The worst relative jump of time, position and velocity between segments."""
    t, dur, q, qd, _ = arrays
    time_scale = max(1.0, float(t[-1] + dur[-1]))
    q_end, qd_end = _ends(arrays)
    cont = [abs(float(t[0])) / time_scale]
    if len(t) > 1:
        cont.append(float(np.abs(t[1:] - (t[:-1] + dur[:-1])).max()) / time_scale)
        cont.append(float((np.abs(q[1:] - q_end[:-1]) / pos_scale).max()))
        cont.append(float((np.abs(qd[1:] - qd_end[:-1]) / vel_scale).max()))
    continuity = max(cont)
    if continuity > tol:
        msgs.append(f"segments are not continuous (relative jump {continuity:.3g})")
    return continuity


def _waypoints(plan: Plan, problem: Problem, arrays: tuple[np.ndarray, ...],
               pos_scale: np.ndarray, vel_scale: np.ndarray, tol: float,
               msgs: list[str]) -> float:
    """Worst relative miss of a specified waypoint component (and the final state)."""
    t, dur, q, qd, qdd = arrays
    wps = problem.waypoints
    times = list(plan.waypoint_times)
    if len(times) != len(wps):
        msgs.append(f"{len(times)} waypoint times for {len(wps)} waypoints")
        return np.inf
    end = float(t[-1] + dur[-1])
    if abs(times[0]) > tol or abs(times[-1] - end) > tol * max(1.0, end) or np.any(
            np.diff(times) < 0):
        msgs.append("waypoint times do not run from 0 to the plan's end in order")
        return np.inf
    x, v = _states(t, dur, q, qd, qdd, np.asarray(times, dtype=float))
    want_q = np.array([wp.q for wp in wps])
    want_qd = np.array([wp.qd for wp in wps])
    ex = np.where(np.isnan(want_q), 0.0, np.abs(x - want_q) / pos_scale)
    ev = np.where(np.isnan(want_qd), 0.0, np.abs(v - want_qd) / vel_scale)
    err = np.maximum(ex.max(axis=1), ev.max(axis=1))
    for i in np.flatnonzero(err > tol):
        j = int(np.argmax(np.maximum(ex[i], ev[i])))
        msgs.append(f"waypoint {i} missed at t = {times[i]:.9g}: joint {j} at "
                    f"({x[i, j]:.12g}, {v[i, j]:.12g}), wanted ({want_q[i, j]:.12g}, "
                    f"{want_qd[i, j]:.12g})")
    return float(err.max())
