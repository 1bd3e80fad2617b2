"""The one result shape every planning method returns.

A :class:`Plan` is a sequence of contiguous constant-acceleration segments:
segment k starts at ``starts[k]`` in state ``(q[k], qd[k])`` and runs
``durations[k]`` seconds with acceleration ``qdd[k]``;
``starts[k+1] = starts[k] + durations[k]`` and the state at the start of segment
k+1 is the exact constant-acceleration integration of segment k. The servo
needs nothing more: these are the paper's switching points. The plan is stored
as arrays (S segments, n joints); :attr:`Plan.segments` gives them as
:class:`Segment` objects.

Arrays are per joint, SI units (rad or m, /s, /s²; s; kg·m², N·m).
:func:`chain` builds such segments from a start state, durations and
accelerations (the exact constant-acceleration integration).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

Status = Literal["ok", "infeasible", "timeout", "failed", "not_run"]


@dataclass(frozen=True, eq=False)
class SegmentDynamics:
    """Paul's precomputed terms at one segment start: F = D q̈ + E.
    ``D`` (n, n) kg·m²; ``E`` (n,) N·m."""

    D: np.ndarray
    E: np.ndarray


@dataclass(eq=False, slots=True)
class Segment:
    """One constant-acceleration piece (see the module docstring). Treat it as
    immutable (``dataclasses.replace`` for a changed copy)."""

    t: float
    duration: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    dynamics: SegmentDynamics | None = None

    def state_at(self, tau: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) at local time ``tau`` (scalar or (m,)) -> (n,) or (m, n)."""
        tau = np.asarray(tau, dtype=float)[..., None]
        return (self.q + self.qd * tau + 0.5 * self.qdd * tau * tau,
                self.qd + self.qdd * tau)

    def end_state(self) -> tuple[np.ndarray, np.ndarray]:
        q, qd = self.state_at(self.duration)
        return np.asarray(q), np.asarray(qd)


def chain(q0: np.ndarray, qd0: np.ndarray, durations: np.ndarray, accels: np.ndarray,
          t0: float = 0.0) -> list[Segment]:
    """Contiguous constant-acceleration segments from the start state ``q0``, ``qd0``
    (n,), ``durations`` (S,) s and accelerations ``accels`` (S, n), starting at time
    ``t0`` s; each start state is the exact integration of the segment before.
    Zero-duration pieces are dropped and consecutive pieces with the same acceleration
    (to 1e-9 relative) merged: both leave the motion unchanged."""
    segs: list[Segment] = []
    q, qd, t = np.asarray(q0, float).copy(), np.asarray(qd0, float).copy(), float(t0)
    for h, a in zip(np.asarray(durations, float), np.asarray(accels, float), strict=True):
        if h <= 0.0:
            continue
        last = segs[-1] if segs else None
        if last is not None and np.all(np.abs(last.qdd - a) <= 1e-9 * (1 + np.abs(a))):
            # The same acceleration continues: one longer segment is the same motion.
            seg = Segment(last.t, last.duration + float(h), last.q, last.qd, last.qdd)
            segs[-1] = seg
        else:
            seg = Segment(t, float(h), q, qd, a.copy())
            segs.append(seg)
        q, qd = seg.end_state()
        t += float(h)
    return segs


@dataclass(frozen=True, eq=False)
class PlanTerms:
    """Paul's terms at every segment start: ``D`` (S, n, n) kg·m², ``E`` (S, n) N·m."""

    D: np.ndarray
    E: np.ndarray


class Plan:
    """A plan from one method. ``status`` is "ok" or says why there is none
    (``reason``). ``info`` carries method-specific facts (solver status,
    iterations, build time, notes) as plain values. Built from :class:`Segment` s
    (``Plan(method, status, segments, waypoint_times, ...)``) or from arrays
    (:meth:`from_arrays`); treat it as immutable."""

    __slots__ = ("compute_time", "durations", "info", "method", "q", "qd", "qdd", "reason",
                 "starts", "status", "terms", "waypoint_times")

    def __init__(self, method: str, status: Status, segments: Sequence[Segment] = (),
                 waypoint_times: Sequence[float] | np.ndarray = (), compute_time: float = 0.0,
                 reason: str = "", info: dict[str, Any] | None = None) -> None:
        n = len(segments[0].q) if segments else 0

        def column(key: str) -> np.ndarray:
            return np.array([getattr(s, key) for s in segments], float).reshape(len(segments), n)

        dyn = [s.dynamics for s in segments]
        terms = (PlanTerms(np.array([d.D for d in dyn if d is not None]),
                           np.array([d.E for d in dyn if d is not None]))
                 if segments and all(d is not None for d in dyn) else None)
        self._set(method, status, np.array([s.t for s in segments], float),
                  np.array([s.duration for s in segments], float), column("q"),
                  column("qd"), column("qdd"), np.asarray(waypoint_times, float),
                  compute_time, reason, info, terms)

    def _set(self, method: str, status: Status, starts: np.ndarray, durations: np.ndarray,
             q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, waypoint_times: np.ndarray,
             compute_time: float, reason: str, info: dict[str, Any] | None,
             terms: PlanTerms | None = None) -> None:
        self.method, self.status, self.reason = method, status, reason
        self.starts, self.durations, self.q, self.qd, self.qdd = starts, durations, q, qd, qdd
        self.waypoint_times, self.compute_time = waypoint_times, float(compute_time)
        self.info: dict[str, Any] = {} if info is None else info
        self.terms: PlanTerms | None = terms

    @classmethod
    def from_arrays(cls, method: str, status: Status, starts: np.ndarray,
                    durations: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                    waypoint_times: np.ndarray, compute_time: float = 0.0, reason: str = "",
                    info: dict[str, Any] | None = None,
                    terms: PlanTerms | None = None) -> Plan:
        """A plan from its arrays: starts, durations (S,) s; q, qd, qdd (S, n);
        waypoint_times (W,) s (taken as they are, not copied)."""
        plan = cls.__new__(cls)
        plan._set(method, status, starts, durations, q, qd, qdd, waypoint_times,
                  compute_time, reason, info, terms)
        return plan

    @staticmethod
    def failed(method: str, status: Status, reason: str, compute_time: float = 0.0,
               **info: Any) -> Plan:
        return Plan(method, status, (), (), compute_time, reason, dict(info))

    def with_terms(self, terms: PlanTerms) -> Plan:
        """The same plan carrying Paul's terms at every segment start."""
        return Plan.from_arrays(self.method, self.status, self.starts, self.durations, self.q,
                                self.qd, self.qdd, self.waypoint_times, self.compute_time,
                                self.reason, self.info, terms)

    def with_status(self, status: Status, reason: str) -> Plan:
        """The same motion with another status and reason (e.g. a plan that failed
        its check, kept for inspection)."""
        return Plan.from_arrays(self.method, status, self.starts, self.durations, self.q,
                                self.qd, self.qdd, self.waypoint_times, self.compute_time,
                                reason, self.info, self.terms)

    def with_info(self, **info: Any) -> Plan:
        """The same plan with ``info`` entries added (or replaced)."""
        return Plan.from_arrays(self.method, self.status, self.starts, self.durations, self.q,
                                self.qd, self.qdd, self.waypoint_times, self.compute_time,
                                self.reason, {**self.info, **info}, self.terms)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def segment_count(self) -> int:
        return int(self.starts.shape[0])

    @property
    def dof(self) -> int:
        return int(self.q.shape[1])

    @property
    def duration(self) -> float:
        """Total duration (s); 0 for a plan without segments."""
        if not self.segment_count:
            return 0.0
        return float(self.starts[-1] + self.durations[-1])

    @property
    def segments(self) -> list[Segment]:
        """The segments as objects (built on each access: prefer the arrays in loops)."""
        terms = self.terms
        return [Segment(float(self.starts[k]), float(self.durations[k]), self.q[k], self.qd[k],
                        self.qdd[k], None if terms is None else
                        SegmentDynamics(terms.D[k], terms.E[k]))
                for k in range(self.segment_count)]

    def end_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) (n,) at the end of the last segment."""
        h = self.durations[-1]
        return (self.q[-1] + self.qd[-1] * h + 0.5 * self.qdd[-1] * h * h,
                self.qd[-1] + self.qdd[-1] * h)

    def trajectory(self) -> Trajectory:
        return Trajectory(self)


@dataclass(eq=False)
class Trajectory:
    """Evaluate a plan's piecewise-constant-acceleration motion at any time."""

    plan: Plan
    duration: float = field(init=False)

    def __post_init__(self) -> None:
        if not self.plan.segment_count:
            raise ValueError("a trajectory needs at least one segment")
        self.duration = self.plan.duration

    @property
    def dof(self) -> int:
        return self.plan.dof

    def segment_index(self, t: np.ndarray) -> np.ndarray:
        """Index of the segment containing each time (clipped to the plan)."""
        idx = np.searchsorted(self.plan.starts, np.asarray(t, dtype=float), side="right") - 1
        return np.clip(idx, 0, self.plan.segment_count - 1)

    def at_time(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qd, qdd) at time(s) t: (n,) each for scalar t, (m, n) for (m,).
        Before 0 the start state holds; after the end the final state holds
        with zero acceleration."""
        p = self.plan
        t_arr = np.asarray(t, dtype=float)
        scalar = t_arr.ndim == 0
        t_arr = np.atleast_1d(t_arr)
        k = self.segment_index(t_arr)
        tau = np.clip(t_arr - p.starts[k], 0.0, None)[:, None]
        qdd = p.qdd[k].copy()
        q = p.q[k] + p.qd[k] * tau + 0.5 * qdd * tau * tau
        qd = p.qd[k] + qdd * tau
        after = t_arr >= self.duration
        q_end, qd_end = p.end_state()
        q[after], qd[after], qdd[after] = q_end, qd_end, 0.0
        before = t_arr < 0
        q[before], qd[before], qdd[before] = p.q[0], p.qd[0], 0.0
        if scalar:
            return q[0], qd[0], qdd[0]
        return q, qd, qdd

    def sample(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Uniform samples every ``dt`` s, the final time included:
        (times (m,), q (m, n), qd (m, n), qdd (m, n))."""
        if not (dt > 0 and np.isfinite(dt)):
            raise ValueError(f"dt must be positive and finite, got {dt}")
        times = np.arange(0.0, self.duration, dt)
        # When the duration is a multiple of dt up to rounding, arange may end at
        # the duration itself (or a rounding error short of it): drop that point
        # so that the times stay strictly increasing.
        times = np.append(times[times < self.duration - 1e-9 * dt], self.duration)
        q, qd, qdd = self.at_time(times)
        return times, q, qd, qdd
