"""The one bridge to Pinocchio: an independent model of an :class:`Arm`.

Only this module imports ``pinocchio``. It builds a ``pin.Model`` from the
arm's parameters (placements, axes, masses, centres of mass, inertias) without
using any phaseplan kinematics or dynamics code, so tests, the servo's plant
and the benchmarks can use it as the independent oracle.

Frames: Pinocchio's joint i frame is F_i = W_{i-1} · placement_i · Motion_i(q);
our link frame is W_i = F_i · after_i. The inertia of link i (given in W_i) is
moved into F_i by ``after_i``. A frame ``hand`` sits at ``after_n · tool``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dynamics.cache import arm_cache
from dynamics.model import Arm, Body


def _se3(t: np.ndarray) -> pin.SE3:
    return pin.SE3(np.ascontiguousarray(t[:3, :3]), np.ascontiguousarray(t[:3, 3]))


def _inertia(body: Body) -> pin.Inertia:
    return pin.Inertia(body.mass, body.com.copy(), body.inertia.copy())


@dataclass(frozen=True, eq=False)
class Oracle:
    """A Pinocchio model and data for one arm. Not thread-safe (one ``data``)."""

    arm: Arm
    model: pin.Model
    data: pin.Data
    hand_frame_id: int
    link_frame_ids: tuple[int, ...]

    def rnea(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Joint forces (n,) for one state (N·m / N)."""
        return np.array(pin.rnea(self.model, self.data, _v(q), _v(qd), _v(qdd)))

    def crba(self, q: np.ndarray) -> np.ndarray:
        """Joint-space inertia matrix D(q), (n, n), both triangles filled."""
        m = np.array(pin.crba(self.model, self.data, _v(q)))
        return np.triu(m) + np.triu(m, 1).T

    def nle(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Velocity and gravity terms E(q, q̇), (n,)."""
        return np.array(pin.nonLinearEffects(self.model, self.data, _v(q), _v(qd)))

    def gravity(self, q: np.ndarray) -> np.ndarray:
        return np.array(pin.computeGeneralizedGravity(self.model, self.data, _v(q)))

    def aba(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Forward dynamics q̈ (n,)."""
        return np.array(pin.aba(self.model, self.data, _v(q), _v(qd), _v(tau)))

    def aba_raw(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """:meth:`aba` without the argument conversions: q, q̇, τ must already be
        contiguous float64 (n,) arrays (the plant's inner loop)."""
        return pin.aba(self.model, self.data, q, qd, tau)

    def link_frames(self, q: np.ndarray) -> np.ndarray:
        """W_1 .. W_n as (n, 4, 4) homogeneous matrices."""
        pin.framesForwardKinematics(self.model, self.data, _v(q))
        return np.stack([self.data.oMf[f].homogeneous for f in self.link_frame_ids])

    def hand_transform(self, q: np.ndarray) -> np.ndarray:
        pin.framesForwardKinematics(self.model, self.data, _v(q))
        return np.array(self.data.oMf[self.hand_frame_id].homogeneous)

    def hand_jacobian(self, q: np.ndarray) -> np.ndarray:
        """(6, n): hand point linear velocity and angular velocity, base frame."""
        pin.computeJointJacobians(self.model, self.data, _v(q))
        pin.updateFramePlacements(self.model, self.data)
        jac = pin.getFrameJacobian(self.model, self.data, self.hand_frame_id,
                                   pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        return np.array(jac)


def _v(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=float)


def build(arm: Arm) -> Oracle:
    """A fresh Pinocchio model of ``arm`` (see module doc for the frames)."""
    model = pin.Model()
    model.name = arm.name
    model.gravity = pin.Motion(np.asarray(arm.gravity, float), np.zeros(3))
    parent, prev_after = 0, arm.base
    link_frames = []
    for i, (joint, body) in enumerate(zip(arm.joints, arm.bodies, strict=True)):
        if joint.revolute:
            jmodel = pin.JointModelRevoluteUnaligned(joint.axis.copy())
        else:
            jmodel = pin.JointModelPrismaticUnaligned(joint.axis.copy())
        lim = joint.limits
        jid = model.addJoint(parent, jmodel, _se3(prev_after @ joint.placement), joint.name,
                             np.array([lim.max_effort]), np.array([lim.max_velocity]),
                             np.array([lim.min_position]), np.array([lim.max_position]))
        after = _se3(joint.after)
        model.appendBodyToJoint(jid, _inertia(body).se3Action(after), pin.SE3.Identity())
        link_frames.append(model.addFrame(
            pin.Frame(f"link{i + 1}", jid, 0, after, pin.FrameType.OP_FRAME)))
        parent, prev_after = jid, joint.after
    hand = model.addFrame(pin.Frame("hand", parent, 0, _se3(prev_after @ arm.tool),
                                    pin.FrameType.OP_FRAME))
    return Oracle(arm, model, model.createData(), hand, tuple(link_frames))


@arm_cache(64)
def for_arm(arm: Arm) -> Oracle:
    """A cached oracle per arm (by its content)."""
    return build(arm)
