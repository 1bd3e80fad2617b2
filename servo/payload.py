"""The payload experiment: an object the controller does not know.

Mid-plan (at the rest point ending the first move) the hand picks up an
object; the true plant becomes ``arm.with_payload(obj)`` while the exact
controller still believes the bare arm, so the tracking error grows. Then,
as the paper proposes, the payload is *discovered*: at the pick pose (and a
few wrist poses) small canonical forces (5 % of the effort limit) are applied
at the joints near the hand — the wrist and the elbow: with the wrist alone
the payload's mass is poorly conditioned on the Puma 560, whose wrist axes
meet at the last frame's origin (measured: mass error up to 0.6 kg of 2 kg
at 0.05 rad/s² noise, against 0.05 kg with the elbow kicked too) — the
accelerations are observed (the true Pinocchio dynamics of the loaded arm
plus Gaussian noise of ``noise`` rad/s²) and least squares
(:func:`dynamics.payload.identify`) gives the object's inertial parameters;
J_hand is updated at ``update_time`` and the error recovers.

The cheaper routes are run on the same plan: J updated from the mass and
longest dimension (:func:`dynamics.payload.from_dimensions`, a block model,
centre of mass at the known grip offset), the object ignored, and — the
reference — the controller told the exact payload at the pick.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics import oracle, payload
from dynamics.model import Arm, Body
from servo import methods, simulate
from servo.controllers import Controller
from servo.plant import PlantOptions
from servo.reference import Reference


class Switched(Controller):
    """``before`` until ``t_switch``, then ``after`` (the model update)."""

    def __init__(self, before: Controller, after: Controller, t_switch: float) -> None:
        self.before, self.after, self.t_switch = before, after, t_switch
        self.name = f"{before.name}+update"  # type: ignore[misc]
        self.arm, self.ref, self.precomputed = before.arm, before.ref, 0

    @property
    def evaluations(self) -> int:
        return self.before.evaluations + self.after.evaluations

    def torque(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        ctl = self.after if t >= self.t_switch - 1e-12 else self.before
        return ctl.torque(t, q, qd)


@dataclass(frozen=True)
class Identified:
    body: Body
    mass_error: float  # kg
    com_error: float  # m
    samples: int


def wrist_poses(arm: Arm, q: np.ndarray, count: int = 6, spread: float = 1.0,
                seed: int = 0) -> np.ndarray:
    """``count`` poses (count, n): ``q`` and wrist variations of ±``spread`` rad."""
    rng = np.random.default_rng(seed)
    poses = np.repeat(q[None, :], count, axis=0)
    wrist = slice(max(arm.dof - 3, 0), arm.dof)
    poses[1:, wrist] += rng.uniform(-spread, spread, (count - 1, arm.dof - wrist.start))
    return np.clip(poses, arm.min_position, arm.max_position)


def discover(arm: Arm, true_payload: Body, q: np.ndarray, noise: float,
             seed: int = 0, joints: tuple[int, ...] | None = None) -> Identified:
    """Identify the payload held at pose ``q`` (see module doc)."""
    loaded = oracle.for_arm(arm.with_payload(true_payload))
    rng = np.random.default_rng(seed)
    joints = tuple(range(max(arm.dof - 4, 0), arm.dof)) if joints is None else joints

    def observe(qq: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        return loaded.aba(qq, qd, tau) + rng.normal(0.0, noise, arm.dof)

    samples = payload.excitation(arm, wrist_poses(arm, q, seed=seed), observe, joints=joints)
    body = payload.identify(arm, samples.q, samples.qd, samples.qdd, samples.tau)
    return Identified(body, abs(body.mass - true_payload.mass),
                      float(np.linalg.norm(body.com - true_payload.com)), len(samples.q))


def _windows(log: simulate.Log, t_pick: float, t_update: float) -> dict[str, float]:
    err = np.abs(log.error).max(axis=1)
    t = log.times

    def rms(mask: np.ndarray) -> float:
        return float(np.sqrt(np.mean(err[mask] ** 2))) if mask.any() else 0.0

    return {"rms_before_pick": rms(t < t_pick),
            "rms_unknown": rms((t >= t_pick) & (t < t_update)),
            "rms_after_update": rms(t >= t_update), "max_after_update": float(
                err[t >= t_update].max()), "final": float(err[-1])}


def experiment(arm: Arm, ref: Reference, obj: Body, *, t_pick: float, t_update: float,
               longest_dimension: float, noise: float = 0.05, light: Body | None = None,
               controller: str = "exact") -> dict[str, Any]:
    """Run the routes on one plan; JSON-ready windows of max-joint error.
    With ``light``, also the paper's "ignore a light object" on that object."""
    q_pick = ref.q[ref.tick(t_pick)]
    ident = discover(arm, obj, q_pick, noise)
    dims = payload.from_dimensions(obj.mass, longest_dimension, "block", com=obj.com)
    models = {"unknown": None, "identified": ident.body, "from-dimensions": dims,
              "told": obj}
    options = PlantOptions(payload=obj, payload_time=t_pick)
    out: dict[str, Any] = {"mass": obj.mass, "com": obj.com.tolist(),
                           "identified": {"mass": ident.body.mass,
                                          "com": ident.body.com.tolist(),
                                          "mass_error": ident.mass_error,
                                          "com_error": ident.com_error,
                                          "samples": ident.samples, "noise": noise},
                           "negligible": payload.negligible(arm, obj), "routes": {}}
    for route, model in models.items():
        ctl = methods.make(controller, arm, ref)
        if model is not None:
            switch = t_pick if route == "told" else t_update
            ctl = Switched(ctl, methods.make(controller, arm.with_payload(model), ref), switch)
        log = simulate.simulate(arm, ctl, options)
        out["routes"][route] = _windows(log, t_pick, t_update)
    if light is not None:
        log = simulate.simulate(arm, methods.make(controller, arm, ref),
                                PlantOptions(payload=light, payload_time=t_pick))
        out["light"] = {"mass": light.mass, "negligible": payload.negligible(arm, light),
                        "torque_change": payload.torque_change(arm, light),
                        "ignored": _windows(log, t_pick, t_update)}
    return out
