"""Run one controller on one plant along one reference, at the control rate.

At each tick k the controller sees the measured state and returns a torque,
which the plant holds for ``dt`` (zero-order hold) while integrating the true
dynamics. The log keeps the true state (for the statistics), the commands,
saturation flags and the controller's own time per call.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dynamics.model import Arm
from servo.controllers import Controller
from servo.plant import Plant, PlantOptions


@dataclass(frozen=True, eq=False)
class Log:
    """A run: arrays over the m control ticks (true state at tick start)."""

    controller: str
    times: np.ndarray  # (m,) s
    q: np.ndarray  # (m, n) true positions
    qd: np.ndarray  # (m, n) true velocities
    q_ref: np.ndarray  # (m, n)
    tau: np.ndarray  # (m, n) commanded
    saturated: np.ndarray  # (m, n) bool
    controller_seconds: np.ndarray  # (m,) wall time of each torque() call
    wall_seconds: float  # the whole loop, plant included
    evaluations: int  # full dynamics evaluations inside the loop
    precomputed: int  # full dynamics evaluations made beforehand
    motion_seconds: float  # plan duration + hold
    extra: dict[str, float]

    @property
    def error(self) -> np.ndarray:
        """Tracking error q_ref − q (m, n)."""
        return self.q_ref - self.q


def run(arm_true_plant: Plant, controller: Controller,
        on_tick: Callable[[int, Plant], None] | None = None) -> Log:
    """Simulate ``controller`` on the plant over its whole reference."""
    ref = controller.ref
    plant = arm_true_plant
    m, n, dt = ref.steps, ref.dof, ref.dt
    qs, qds, taus = np.empty((m, n)), np.empty((m, n)), np.empty((m, n))
    sat = np.zeros((m, n), dtype=bool)
    ctl = np.empty(m)
    clock = time.perf_counter
    start = clock()
    for k in range(m):
        if on_tick is not None:
            on_tick(k, plant)
        qs[k], qds[k] = plant.q, plant.qd
        qm, qdm = plant.measure()
        c0 = clock()
        tau = controller.torque(k * dt, qm, qdm)
        ctl[k] = clock() - c0
        taus[k] = tau
        plant.step(tau, dt)
        sat[k] = plant.saturated
    wall = clock() - start
    extra = {key: float(getattr(controller, key))
             for key in ("recomputes", "locked_ticks", "fallbacks", "overflows")
             if hasattr(controller, key)}
    distances = getattr(controller, "distances", None)
    if distances:  # the typical controller: state distance to its nearest knot
        extra["distance_median"] = float(np.median(distances))
        extra["distance_max"] = float(np.max(distances))
    return Log(controller.name, ref.times.copy(), qs, qds, ref.q, taus, sat, ctl, wall,
               controller.evaluations, controller.precomputed, float(ref.times[-1] + dt), extra)


def simulate(arm: Arm, controller: Controller, options: PlantOptions | None = None,
             true_arm: Arm | None = None) -> Log:
    """Build the plant (the true arm, default ``arm``) at the plan's start and run."""
    ref = controller.ref
    plant = Plant(true_arm or arm, ref.q[0], ref.qd[0], options)
    return run(plant, controller)
