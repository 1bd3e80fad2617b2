"""The one result shape every planning method returns.

A :class:`Plan` is a list of contiguous :class:`Segment` s on each of which
every joint's acceleration is constant: segment k starts at ``t_k`` in state
``(q_k, qd_k)`` and runs ``duration_k`` seconds with acceleration ``qdd_k``.
``t_{k+1} = t_k + duration_k`` and the state at the start of segment k+1 is
the exact constant-acceleration integration of segment k. The servo needs
nothing more: these are the paper's switching points.

Arrays are per joint (n,), SI units (rad or m, /s, /s²; s).
:func:`chain` builds such a list from a start state, durations and
accelerations (the exact constant-acceleration integration).
:func:`plan_from_dict` reads a plan back from its JSON shape (written by
``planners.solve.plan_to_dict``; the service's ``plans`` entries);
:func:`jsonable` makes any info/values tree strict-JSON-ready.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

Status = Literal["ok", "infeasible", "timeout", "failed", "not_run"]


@dataclass(frozen=True, eq=False)
class SegmentDynamics:
    """Paul's precomputed terms at the segment start: F = D q̈ + E.
    ``D`` (n, n) kg·m²; ``E`` (n,) N·m."""

    D: np.ndarray
    E: np.ndarray


@dataclass(eq=False, slots=True)
class Segment:
    """One constant-acceleration piece (see the module docstring). Treat it as
    immutable (``dataclasses.replace`` for a changed copy); it is not declared
    frozen because a frozen dataclass costs ~1.2 µs more to build, about a
    third of a 2-point plan's time."""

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


@dataclass(eq=False)
class Plan:
    """A plan from one method. ``status`` is "ok" or says why there is none
    (``reason``). ``info`` carries method-specific facts (solver status,
    iterations, build time, notes) as JSON-ready values."""

    method: str
    status: Status
    segments: list[Segment] = field(default_factory=list)
    waypoint_times: list[float] = field(default_factory=list)
    compute_time: float = 0.0
    reason: str = ""
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def duration(self) -> float:
        if not self.segments:
            return 0.0
        last = self.segments[-1]
        return float(last.t + last.duration)

    def trajectory(self) -> Trajectory:
        return Trajectory(self.segments)

    @staticmethod
    def failed(method: str, status: Status, reason: str, compute_time: float = 0.0,
               **info: Any) -> Plan:
        return Plan(method, status, [], [], compute_time, reason, dict(info))


class Trajectory:
    """Evaluate a plan's piecewise-constant-acceleration motion at any time."""

    def __init__(self, segments: list[Segment]) -> None:
        if not segments:
            raise ValueError("a trajectory needs at least one segment")
        self.segments = segments
        self._t0 = np.array([s.t for s in segments])
        self._q = np.stack([s.q for s in segments])
        self._qd = np.stack([s.qd for s in segments])
        self._qdd = np.stack([s.qdd for s in segments])
        last = segments[-1]
        self.duration = float(last.t + last.duration)
        self._q_end, self._qd_end = last.end_state()

    @property
    def dof(self) -> int:
        return int(self._q.shape[1])

    def segment_index(self, t: np.ndarray) -> np.ndarray:
        """Index of the segment containing each time (clipped to the plan)."""
        idx = np.searchsorted(self._t0, np.asarray(t, dtype=float), side="right") - 1
        return np.clip(idx, 0, len(self.segments) - 1)

    def at_time(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qd, qdd) at time(s) t: (n,) each for scalar t, (m, n) for (m,).
        Before 0 the start state holds; after the end the final state holds
        with zero acceleration."""
        t_arr = np.asarray(t, dtype=float)
        scalar = t_arr.ndim == 0
        t_arr = np.atleast_1d(t_arr)
        k = self.segment_index(t_arr)
        tau = np.clip(t_arr - self._t0[k], 0.0, None)[:, None]
        qdd = self._qdd[k].copy()
        q = self._q[k] + self._qd[k] * tau + 0.5 * qdd * tau * tau
        qd = self._qd[k] + qdd * tau
        after = t_arr >= self.duration
        q[after], qd[after], qdd[after] = self._q_end, self._qd_end, 0.0
        before = t_arr < 0
        q[before], qd[before], qdd[before] = self._q[0], self._qd[0], 0.0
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


def plan_from_dict(method: str, d: dict[str, Any]) -> Plan:
    """The :class:`Plan` of one JSON plan entry (``planners.solve.plan_to_dict``'s
    shape; verification and torque are dropped)."""
    segs = []
    for s in d["segments"]:
        dyn = s.get("dynamics")
        segs.append(Segment(float(s["t"]), float(s["duration"]), np.asarray(s["q"], float),
                            np.asarray(s["qd"], float), np.asarray(s["qdd"], float),
                            None if dyn is None else SegmentDynamics(
                                np.asarray(dyn["D"], float), np.asarray(dyn["E"], float))))
    return Plan(method, d["status"], segs, [float(t) for t in d["waypoint_times"]],
                float(d["compute_time"]), d.get("reason", ""), dict(d.get("info", {})))


def jsonable(value: Any) -> Any:
    """``value`` made safe for strict JSON: mappings (keys as str), lists/tuples,
    numpy arrays and scalars become plain Python; NaN/±inf become the strings
    "nan"/"inf"/"-inf"; anything else unknown becomes its ``str``."""
    kind = type(value)
    if kind is str or kind is int or kind is bool or value is None:
        return value  # the common leaves first: isinstance(_, Mapping) is slow
    if kind is float:
        return value if math.isfinite(value) else str(value)
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, (np.ndarray, np.generic)):
        return jsonable(value.tolist())
    if isinstance(value, float):
        return value if np.isfinite(value) else str(value)
    if value is None or isinstance(value, (bool, int, str)):
        return value
    return str(value)
