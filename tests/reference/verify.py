"""The numpy statement of the independent verifier (``planners.checks.verify``
before its kernels were compiled, ``planners.checks.fast``), frozen here as the
test oracle: the same report (ok, the three errors, the torque ratio and joint,
beyond_effort, the messages) on every plan. The torques are the compiled C
recurrence's (``dynamics.fast``, ``Compiled.torques``) at sample states computed
with numpy, as before."""

from __future__ import annotations

import numpy as np

from dynamics import fast
from dynamics.model import Arm
from planners.checks.torque import DENSE, SPARSE
from planners.checks.verify import VerifyReport
from planners.motion import Plan
from planners.problem import Limits, Problem


def states_at(plan: Plan, fractions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, qd, qdd), each (S * F, n), at ``fractions`` (F,) of every segment."""
    tau = plan.durations[:, None] * np.asarray(fractions, float)[None, :]  # (S, F)
    t = tau[..., None]
    q = plan.q[:, None, :] + plan.qd[:, None, :] * t + 0.5 * plan.qdd[:, None, :] * t * t
    qd = plan.qd[:, None, :] + plan.qdd[:, None, :] * t
    qdd = np.broadcast_to(plan.qdd[:, None, :], q.shape)
    n = plan.dof
    return tuple(np.ascontiguousarray(a.reshape(-1, n), dtype=float)  # type: ignore[return-value]
                 for a in (q, qd, qdd))


def peak_ratio(arm: Arm, plan: Plan, effort: np.ndarray, samples: int = DENSE) -> np.ndarray:
    """Per joint (n,): the largest (|tau| + the h²/8 bound) / effort."""
    f = np.linspace(0.0, 1.0, samples)
    tau = np.asarray(fast.compiled(arm).torques(*states_at(plan, f)))
    tau = tau.reshape(plan.segment_count, samples, plan.dof)
    bend = (np.abs(tau[:, 2:] - 2.0 * tau[:, 1:-1] + tau[:, :-2]).max(axis=1) / 8.0
            if samples >= 3 else 0.0)
    return np.asarray((np.abs(tau).max(axis=1) + bend).max(axis=0) / effort)


def _arrays(plan: Plan) -> tuple[np.ndarray, ...]:
    return tuple(np.asarray(a, dtype=float)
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
    the largest torque ratio and readable descriptions."""
    msgs: list[str] = []
    if not plan.ok or not plan.segment_count:
        return VerifyReport(False, np.inf, np.inf, np.inf, [f"no plan: {plan.reason}"])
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
    pos_scale = np.maximum(1.0, lim.max_position - lim.min_position)
    vel_scale = np.maximum(-lim.min_velocity, lim.max_velocity)
    worst = _limit_excess(arrays, lim, pos_scale, tol, msgs)
    continuity = _continuity(arrays, pos_scale, vel_scale, tol, msgs)
    wp_err = _waypoints(plan, problem, arrays, pos_scale, vel_scale, tol, msgs)
    bad = max(worst, continuity, wp_err)
    ratio, joint, torque_ok, beyond = _torques(plan, problem, torque_tol, hard_effort, msgs)
    return VerifyReport(bool(bad <= tol) and torque_ok, worst, continuity, wp_err, msgs, ratio,
                        joint, beyond)


def _torques(plan: Plan, problem: Problem, tol: float, hard: bool, msgs: list[str]
             ) -> tuple[float, int, bool, tuple[int, float] | None]:
    """The largest |tau| / max_effort (dense under torque limits), its joint,
    whether it is within the allowed share of the effort, and (joint, ratio) beyond
    a known effort when ``hard`` (without torque limits the effort is hard where
    the robot's description gives it; a nominal one, ``effort_known`` False, is not)."""
    per = peak_ratio(problem.arm, plan, problem.limits.max_effort,
                     DENSE if problem.torque_limits else SPARSE)
    top = float(per.max())
    j = int(np.argmax(per))
    if problem.torque_limits and not top <= problem.effort_scaling * (1.0 + tol):
        msgs.append(f"torque of joint {j} reaches {top:.9g} of its max_effort, above the "
                    f"allowed {problem.effort_scaling:.9g} (effort_scaling)")
        return top, j, False, None
    known = np.array([jt.limits.effort_known for jt in problem.arm.joints])
    hard_per = np.where(known, per, 0.0)
    k = int(np.argmax(hard_per))
    if hard and not hard_per[k] <= 1.0 + tol:  # the arm cannot exert more
        msgs.append(f"torque of joint {k} reaches {hard_per[k]:.9g} of its max_effort: "
                    "beyond what the arm can exert (plan with options.torque_limits)")
        return top, j, False, (k, float(hard_per[k]))
    return top, j, True, None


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
