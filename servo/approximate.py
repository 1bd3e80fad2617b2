"""Controllers that avoid evaluating the equations at every step.

- :class:`OpenLoop` — precomputation of all forces along the plan, no feedback
  (the paper: "open loop: errors grow").
- :class:`Paul` — partial precomputation, F = D q̈_cmd + E with D, E taken at
  the planned states (per segment, or per ``interval`` of time); no dynamics
  in the loop, small errors corrected through the accelerations.
- :class:`PredictorCorrector` — an exact evaluation at the actual state at the
  start of each constant-acceleration segment; D, E predicted along the path
  length the arm actually travels towards their values at the planned segment
  end; a new exact evaluation whenever the tracking error exceeds
  ``threshold``.
- :class:`PathExtrapolation` — D, E extrapolated linearly in path length from
  the last two exact evaluations (every ``every`` ticks) of the same segment
  (q̈ jumps between segments, so history does not cross a switching point).

Path length here is the arc length ∫‖q̇‖ dt travelled in joint space.
"""

from __future__ import annotations

import numpy as np

from dynamics.model import Arm
from servo.controllers import Controller, Gains
from servo.dyn import Backend
from servo.reference import Reference


def _segment_knots(ref: Reference) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segment-start times (K+1,) and planned states there, the end included."""
    segs = ref.plan.segments
    q_end, qd_end = segs[-1].end_state()
    times = np.array([s.t for s in segs] + [ref.duration])
    q = np.stack([s.q for s in segs] + [q_end])
    qd = np.stack([s.qd for s in segs] + [np.zeros_like(qd_end)])
    return times, q, qd


class OpenLoop(Controller):
    """All forces precomputed at every tick from the plan; no feedback."""

    name = "open-loop"

    def prepare(self) -> None:
        r = self.ref
        self.table = self.dyn.torques_batch(r.q, r.qd, r.qdd)
        self.precomputed = r.steps

    def torque(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return self.table[self.ref.tick(t)]


class Paul(Controller):
    """Partial precomputation (Paul 1971). With ``interval=None`` D and E are
    the plan's per-segment terms (``Segment.dynamics`` from the service, or
    computed here at the segment starts); otherwise they are precomputed at
    the planned state every ``interval`` seconds."""

    name = "paul"
    needs_dynamics = True

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "fast", interval: float | None = None) -> None:
        self.interval = interval
        super().__init__(arm, ref, gains=gains, backend=backend)

    def prepare(self) -> None:
        r = self.ref
        if self.interval is None:
            times, q, qd = _segment_knots(r)
            d, e = self.dyn.terms_batch(q, qd)
            for i, s in enumerate(r.plan.segments):
                if s.dynamics is not None:  # the service's precomputation wins
                    d[i], e[i] = s.dynamics.D, s.dynamics.E
        else:
            times = np.arange(0.0, r.duration, self.interval)
            times = np.append(times, r.duration)
            q, qd, _ = r.plan.trajectory().at_time(times)
            qd[-1] = 0.0
            d, e = self.dyn.terms_batch(q, qd)
        self.D, self.E = d, e
        self.precomputed = len(times)
        self.knot = np.clip(np.searchsorted(times, r.times + 1e-12, side="right") - 1,
                            0, len(times) - 1)

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        i = self.knot[k]
        return self.D[i] @ qdd + self.E[i]


class PaulInterval(Paul):
    """Paul's precomputation every 10 ms of the plan."""

    name = "paul-interval"

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "fast", interval: float | None = 0.01) -> None:
        super().__init__(arm, ref, gains=gains, backend=backend, interval=interval)


class _PathTracker(Controller):
    """Shared state: path length travelled and the segment of the last tick."""

    def prepare(self) -> None:
        self.s = 0.0
        self.last_segment = -1
        self.last_k = -1

    def advance(self, k: int, qd: np.ndarray) -> bool:
        """Accumulate path length; True when tick k starts a new segment."""
        if self.last_k >= 0:
            self.s += float(np.linalg.norm(qd)) * self.ref.dt * (k - self.last_k)
        self.last_k = k
        seg = int(self.ref.segment[k])
        new = seg != self.last_segment
        self.last_segment = seg
        return new


class PredictorCorrector(_PathTracker):
    """Exact terms at each segment start and whenever max |e| > ``threshold``
    (rad or m), at most once every ``cooldown`` ticks; in between, D and E
    move linearly with the path length travelled towards their planned
    values at the segment end. (With ``cooldown=1`` a model error that keeps
    the error above the threshold turns it into the exact controller.)"""

    name = "predictor-corrector"

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "fast", threshold: float = 2e-3,
                 cooldown: int = 1) -> None:
        self.threshold = threshold
        self.cooldown = cooldown
        super().__init__(arm, ref, gains=gains, backend=backend)

    def prepare(self) -> None:
        super().prepare()
        r = self.ref
        _, q, qd = _segment_knots(r)
        self.D_end, self.E_end = self.dyn.terms_batch(q[1:], qd[1:])
        self.D_end = np.concatenate([self.D_end, self.D_end[-1:]])
        self.E_end = np.concatenate([self.E_end, self.E_end[-1:]])
        self.precomputed = len(q) - 1
        seg = r.segment
        self.end_tick = np.searchsorted(seg, seg, side="right") - 1  # last tick of its segment
        self.recomputes = 0
        self.anchored = -(10**9)

    def anchor(self, k: int, q: np.ndarray, qd: np.ndarray) -> None:
        self.anchored = k
        self.D0, self.E0 = self.dyn.terms(q, qd)
        self.s0 = self.s
        r = self.ref
        self.span = float(r.path_length[self.end_tick[k]] - r.path_length[k])

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        new = self.advance(k, qd)
        if new:
            self.anchor(k, q, qd)
        elif (k - self.anchored >= self.cooldown
              and np.max(np.abs(self.ref.q[k] - q)) > self.threshold):
            self.anchor(k, q, qd)
            self.recomputes += 1
        seg = int(self.ref.segment[k])
        f = 0.0 if self.span <= 1e-12 else min(max((self.s - self.s0) / self.span, 0.0), 1.0)
        d = self.D0 + f * (self.D_end[seg] - self.D0)
        e = self.E0 + f * (self.E_end[seg] - self.E0)
        return d @ qdd + e


class PathExtrapolation(_PathTracker):
    """D and E extrapolated in path length from the last two exact
    evaluations (one every ``every`` ticks) within the current segment."""

    name = "extrapolation"

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "fast", every: int = 10) -> None:
        self.every = every
        super().__init__(arm, ref, gains=gains, backend=backend)

    def prepare(self) -> None:
        super().prepare()
        self.history: list[tuple[float, np.ndarray, np.ndarray]] = []
        self.last_eval = -(10**9)

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        if self.advance(k, qd):
            self.history.clear()
        if not self.history or k - self.last_eval >= self.every:
            d, e = self.dyn.terms(q, qd)
            self.history = [*self.history[-1:], (self.s, d, e)]
            self.last_eval = k
        s1, d1, e1 = self.history[-1]
        if len(self.history) == 2:
            s0, d0, e0 = self.history[0]
            if s1 - s0 > 1e-9:
                w = (self.s - s1) / (s1 - s0)
                d1, e1 = d1 + w * (d1 - d0), e1 + w * (e1 - e0)
        return d1 @ qdd + e1
