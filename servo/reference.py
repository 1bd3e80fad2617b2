"""The plan as the servo sees it: the reference sampled at every control tick.

Tick k is at ``t_k = k·dt``. The feed-forward acceleration of tick k is the
plan's *average* acceleration over the control period,
``(q̇_plan(t_{k+1}) − q̇_plan(t_k)) / dt``: under a zero-order hold this puts
the planned velocity exactly right at the next tick even when a switching
point falls inside the period (using q̈_plan(t_k) instead leaves a velocity
error of up to |Δq̈|·dt at each switch, which the feedback then drags out
into ~1e-4 rad of position error).

After the plan ends the final state is held (``hold`` seconds), so that
"final error" measures settling. ``path_length[k]`` is the planned arc length
∫‖q̇_plan‖ dt in joint space (rad or m) up to tick k.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planners.motion import Plan


@dataclass(frozen=True, eq=False)
class Reference:
    plan: Plan
    dt: float
    times: np.ndarray  # (m,) s
    q: np.ndarray  # (m, n)
    qd: np.ndarray  # (m, n)
    qdd: np.ndarray  # (m, n) average over [t_k, t_k + dt)
    segment: np.ndarray  # (m,) int, segment containing t_k (len(segments) after the end)
    path_length: np.ndarray  # (m,)

    @property
    def steps(self) -> int:
        return int(self.times.shape[0])

    @property
    def dof(self) -> int:
        return int(self.q.shape[1])

    @property
    def duration(self) -> float:
        return self.plan.duration

    def tick(self, t: float) -> int:
        """The tick index of time ``t`` (clipped to the reference)."""
        return min(max(round(t / self.dt), 0), self.steps - 1)


def sample(plan: Plan, dt: float = 1e-3, hold: float = 0.2) -> Reference:
    """Sample ``plan`` every ``dt`` s from 0 to its end plus ``hold`` s."""
    if not plan.segments:
        raise ValueError(f"plan {plan.method!r} has no segments (status {plan.status})")
    traj = plan.trajectory()
    m = int(np.ceil((plan.duration + hold) / dt)) + 1
    times = np.arange(m) * dt
    q, qd, _ = traj.at_time(times)
    _, qd_next, _ = traj.at_time(times + dt)
    qdd = (qd_next - qd) / dt
    seg = np.asarray(traj.segment_index(times))
    seg = np.where(times >= plan.duration, len(plan.segments), seg)
    speed = np.linalg.norm(qd, axis=1)
    path = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * dt)])
    return Reference(plan, dt, times, q, qd, qdd, seg, path)
