"""Choosing the chain of a branched URDF (a two-arm torso, a hand with mimic
fingers), base links, continuous joints: our arm against Pinocchio built
independently from the same text (its own parser; everything off the chain
locked by ``buildReducedModel``, frames taken relative to the base link)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from dynamics import kinematics, oracle
from dynamics.errors import InvalidModel
from dynamics.robots import urdf
from tests.conftest import random_q


def link(name: str, mass: float, xyz: str = "0.05 0.02 0.1", rpy: str = "0.2 -0.4 0.7") -> str:
    return (f'<link name="{name}"><inertial><origin xyz="{xyz}" rpy="{rpy}"/>'
            f'<mass value="{mass}"/><inertia ixx="0.03" ixy="0.002" ixz="-0.001" iyy="0.04" '
            f'iyz="0.003" izz="0.05"/></inertial><visual><geometry><mesh '
            f'filename="package://nowhere/{name}.stl"/></geometry></visual><collision>'
            f'<geometry><mesh filename="http://127.0.0.1:9/{name}.dae"/></geometry></collision>'
            '</link>')


def joint(name: str, parent: str, child: str, kind: str = "revolute", xyz: str = "0 0 0.3",
          rpy: str = "0.3 0.1 -0.2", axis: str = "0 0 1", extra: str = "",
          limit: str = 'lower="-2.5" upper="2.5"') -> str:
    lim = "" if kind == "fixed" else f'<limit {limit} velocity="1.5" effort="40"/>'
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f'{lim}{extra}</joint>')


def torso(l2_kind: str = "revolute", l2_limit: str = 'lower="-2.5" upper="2.5"') -> str:
    """pelvis -yaw-> torso (tilted); on the torso a left and a right 3-joint arm,
    each with a fixed hand; the left hand has two prismatic fingers, finger b
    mimicking finger a (multiplier -1, offset 0.01). Joint l_j2: ``l2_kind``."""
    parts = [link("pelvis", 8.0), link("torso", 5.0),
             joint("yaw", "pelvis", "torso", xyz="0.1 0 0.8", rpy="0.4 -0.3 0.2", axis="0 1 1")]
    for side, y in (("l", 0.2), ("r", -0.2)):
        prev = "torso"
        for k in range(1, 4):
            special = (side, k) == ("l", 2)
            parts += [link(f"{side}{k}", 1.5 - 0.3 * k),
                      joint(f"{side}_j{k}", prev, f"{side}{k}",
                            l2_kind if special else "revolute", xyz=f"0.05 {y} 0.25",
                            axis=("1 0 0", "0 1 0", "0 0.6 0.8")[k - 1],
                            limit=l2_limit if special else 'lower="-2.5" upper="2.5"')]
            prev = f"{side}{k}"
        parts += [link(f"{side}_hand", 0.4), joint(f"{side}_hand_fix", prev, f"{side}_hand",
                                                   "fixed", xyz="0 0 0.12", rpy="0 0.5 0")]
    parts += [link("fa", 0.05), link("fb", 0.05),
              joint("finger_a", "l_hand", "fa", "prismatic", xyz="0 0.02 0.05", axis="0 1 0",
                    limit='lower="0" upper="0.04"'),
              joint("finger_b", "l_hand", "fb", "prismatic", xyz="0 -0.02 0.05", axis="0 -1 0",
                    limit='lower="-0.03" upper="0.04"',
                    extra='<mimic joint="finger_a" multiplier="-1" offset="0.01"/>')]
    return '<?xml version="1.0"?><robot name="torso">' + "".join(parts) + "</robot>"


def pinocchio_chain(text: str, held: dict[str, float], base: str,
                    tool: str) -> tuple[pin.Model, int, int]:
    full = pin.buildModelFromXML(text)
    q_ref = pin.neutral(full)
    for name, value in held.items():
        q_ref[full.joints[full.getJointId(name)].idx_q] = value
    model = pin.buildReducedModel(full, [full.getJointId(n) for n in held], q_ref)
    return model, model.getFrameId(base), model.getFrameId(tool)


def pin_q(model: pin.Model, q: np.ndarray) -> np.ndarray:
    """Pinocchio's configuration: a continuous joint is (cos q, sin q)."""
    out: list[float] = []
    for i, qi in enumerate(q):
        out += [np.cos(qi), np.sin(qi)] if model.joints[i + 1].nq == 2 else [qi]
    return np.array(out)


def assert_matches_pinocchio(arm: urdf.Arm, text: str, held: dict[str, float], base: str,
                             tool: str, rng: np.random.Generator) -> None:
    model, base_id, tool_id = pinocchio_chain(text, held, base, tool)
    data, orc = model.createData(), oracle.for_arm(arm)
    assert [model.names[i] for i in range(1, model.njoints)] == arm.joint_names
    for q in random_q(arm, rng, 40):
        pin.framesForwardKinematics(model, data, pin_q(model, q))
        ref = (data.oMf[base_id].inverse() * data.oMf[tool_id]).homogeneous
        err = np.abs(kinematics.hand_frame(arm, q) - ref).max()
        assert err <= 1e-12, (q.tolist(), err)
        qd, qdd = rng.normal(size=arm.dof), rng.normal(size=arm.dof)
        tau = pin.rnea(model, data, pin_q(model, q), qd, qdd)
        err = np.abs(orc.rnea(q, qd, qdd) - tau).max()
        assert err <= 1e-9, (q.tolist(), qd.tolist(), qdd.tolist(), err)


LEFT = ("l_j1", "l_j2", "l_j3")
RIGHT = {"r_j1": 0.3, "r_j2": -0.7, "r_j3": 1.1}


def test_left_arm_from_the_pelvis_locks_what_rides_on_the_torso(rng: np.random.Generator
                                                                 ) -> None:
    """From the pelvis the torso yaw moves the right arm too: it must be locked; the
    fingers ride on the left hand: finger_a locked, finger_b follows (mimic)."""
    text = torso()
    with pytest.raises(InvalidModel, match="r_j1") as err:
        urdf.arm_from_urdf_string("t", text, tool_link="l_hand",
                                  locked_joints={"finger_a": 0.01})
    assert err.value.pointer == "/locked_joints/r_j1"
    arm, chain = urdf.load("t", text, tool_link="l_hand",
                           locked_joints={**RIGHT, "finger_a": 0.015})
    assert chain.moving == ("yaw", *LEFT) and chain.held["finger_b"] == pytest.approx(-0.005)
    held = {**RIGHT, "finger_a": 0.015, "finger_b": -0.005}
    assert_matches_pinocchio(arm, text, held, "pelvis", "l_hand", rng)


def test_left_arm_on_the_torso_ignores_the_right_arm(rng: np.random.Generator) -> None:
    """With base_link = torso the yaw (above the base) must be locked and sets the
    direction of gravity in the torso frame; the right arm hangs off the base and
    changes nothing, whatever Pinocchio holds it at."""
    text = torso()
    with pytest.raises(InvalidModel, match="between the root") as err:
        urdf.arm_from_urdf_string("t", text, base_link="torso", tool_link="l_hand",
                                  locked_joints={"finger_a": 0.0})
    assert err.value.pointer == "/locked_joints/yaw"
    arm = urdf.arm_from_urdf_string("t", text, base_link="torso", tool_link="l_hand",
                                    locked_joints={"yaw": 0.7, "finger_a": 0.0})
    assert arm.joint_names == list(LEFT)
    assert not np.allclose(arm.gravity, [0, 0, -9.81]) and np.linalg.norm(arm.gravity) == \
        pytest.approx(9.81)
    for right in (RIGHT, {"r_j1": -1.0, "r_j2": 2.0, "r_j3": 0.0}):
        held = {"yaw": 0.7, **right, "finger_a": 0.0, "finger_b": 0.01}
        assert_matches_pinocchio(arm, text, held, "torso", "l_hand", rng)


def test_default_tool_needs_a_single_branch() -> None:
    text = torso()
    with pytest.raises(InvalidModel, match="not a single serial chain") as err:
        urdf.arm_from_urdf_string("t", text)
    assert err.value.pointer == "/tool_link"
    arm, chain = urdf.load("t", text, base_link="torso", locked_joints={"yaw": 0, **RIGHT,
                                                                        "finger_a": 0.0})
    assert chain.tool_link == "l3" and arm.joint_names == list(LEFT)  # the last moving joint


@pytest.mark.parametrize(("kwargs", "pointer", "words"), [
    ({"tool_link": "r_hand", "base_link": "l1", "locked_joints": {"yaw": 0.0}}, "/tool_link",
     "not below"),
    ({"tool_link": "nope"}, "/tool_link", "unknown tool link"),
    ({"tool_link": "l_hand", "base_link": "nope"}, "/base_link", "unknown base link"),
    ({"tool_link": "l_hand", "locked_joints": {"nope": 0.0}}, "/locked_joints/nope", "unknown"),
    ({"tool_link": "l_hand", "locked_joints": {"l_hand_fix": 0.0}}, "/locked_joints/l_hand_fix",
     "fixed"),
    ({"tool_link": "l_hand", "locked_joints": {"l_j1": 3.0}}, "/locked_joints/l_j1", "outside"),
    ({"tool_link": "l_hand", "locked_joints": {"l_j1": float("nan")}}, "/locked_joints/l_j1",
     "outside"),
    ({"tool_link": "l_hand", "locked_joints": {**RIGHT, "finger_a": 0.0, "finger_b": 0.0}},
     "/locked_joints/finger_b", "mimics"),
    ({"tool_link": "fb", "locked_joints": RIGHT}, "/locked_joints/finger_b", "mimic"),
    ({"tool_link": "torso", "base_link": "torso"}, "/tool_link", "no moving joint"),
    ({"tool_link": "l_hand", "base_link": "torso", "locked_joints": {"yaw": 0, "finger_a": 0},
      "max_dof": 2}, "/urdf", "more than the limit 2"),
    ({"tool_link": "l_hand", "base_link": "torso", "locked_joints": {"yaw": 0, "finger_a": 0},
      "accelerations": [1.0, 2.0]}, "/max_acceleration", "3 joints"),
    ({"tool_link": "l_hand", "base_link": "torso", "locked_joints": {"yaw": 0, "finger_a": 0},
      "accelerations": {"r_j1": 2.0}}, "/max_acceleration/r_j1", "not a moving joint"),
])
def test_bad_chain_choices_name_the_field(kwargs: dict[str, object], pointer: str,
                                          words: str) -> None:
    with pytest.raises(InvalidModel) as err:
        urdf.arm_from_urdf_string("t", torso(), **kwargs)  # type: ignore[arg-type]
    assert err.value.pointer == pointer, (kwargs, err.value.pointer, str(err.value))
    assert words in str(err.value), str(err.value)


@pytest.mark.parametrize(("locked", "pointer"), [
    ({}, "/locked_joints/l_j3"),  # coupled joints on the chain
    ({"l_j3": 0.1}, "/locked_joints/l_j3"),  # held while its leader moves
])
def test_mimic_joint_on_the_chain_is_refused(locked: dict[str, float], pointer: str) -> None:
    text = torso().replace('<child link="l3"/>', '<child link="l3"/><mimic joint="l_j2"/>')
    kw = {"base_link": "torso", "tool_link": "l_hand"}
    with pytest.raises(InvalidModel, match="mimics 'l_j2'") as err:
        urdf.arm_from_urdf_string("t", text, **kw,  # type: ignore[arg-type]
                                  locked_joints={"yaw": 0.0, "finger_a": 0.0, **locked})
    assert err.value.pointer == pointer
    arm = urdf.arm_from_urdf_string("t", text, **kw,  # type: ignore[arg-type]
                                    locked_joints={"yaw": 0.0, "finger_a": 0.0, "l_j2": 0.4})
    assert arm.joint_names == ["l_j1"]  # l_j3 follows the locked l_j2


def test_accelerations_given_by_name_and_by_default() -> None:
    arm = urdf.arm_from_urdf_string("t", torso(), base_link="torso", tool_link="l_hand",
                                    locked_joints={"yaw": 0, "finger_a": 0},
                                    accelerations={"l_j2": 7.0})
    assert arm.max_acceleration.tolist() == [1.5 / 0.25, 7.0, 1.5 / 0.25]


def test_continuous_joints_have_soft_position_limits(rng: np.random.Generator) -> None:
    text = torso("continuous")
    kw = {"base_link": "torso", "tool_link": "l_hand",
          "locked_joints": {"yaw": 0.2, "finger_a": 0.0}}
    arm = urdf.arm_from_urdf_string("t", text, **kw)  # type: ignore[arg-type]
    assert [j.limits.continuous for j in arm.joints] == [False, True, False]
    assert arm.joints[1].limits.hard()["position"] is False
    assert arm.joints[0].limits.hard() == {"position": True, "velocity": True,
                                           "acceleration": False, "effort": True}
    assert arm.max_position[1] == 2 * np.pi
    box = f'lower="{-2 * np.pi!r}" upper="{2 * np.pi!r}"'
    revolute = urdf.arm_from_urdf_string("t", torso("revolute", box), **kw)  # type: ignore[arg-type]
    assert revolute.max_position[1] == 2 * np.pi and not revolute.joints[1].limits.continuous
    assert revolute.content_hash != arm.content_hash  # same motion, different hard limits
    held = {"yaw": 0.2, **RIGHT, "finger_a": 0.0, "finger_b": 0.01}
    assert_matches_pinocchio(arm, text, held, "torso", "l_hand", rng)


def cycle(extra: str) -> str:
    return ('<robot name="c">' + link("a", 1) + link("b", 1) + link("c", 1)
            + joint("ab", "a", "b") + extra + "</robot>")


@pytest.mark.parametrize(("text", "pointer"), [
    (cycle(joint("bc", "b", "c") + joint("ca", "c", "a")), "/urdf/links"),  # no root
    (cycle(joint("ac", "a", "c") + joint("bc", "b", "c")), "/urdf/joints/bc"),  # two parents
    ('<robot name="c">' + link("a", 1) + link("b", 1) + link("c", 1) + link("d", 1)
     + joint("ab", "a", "b") + joint("cd", "c", "d") + joint("dc", "d", "c") + "</robot>",
     "/urdf/links"),  # a loop beside the tree
])
def test_kinematic_loops_are_refused(text: str, pointer: str) -> None:
    with pytest.raises(InvalidModel, match="kinematic loop") as err:
        urdf.arm_from_urdf_string("c", text)
    assert err.value.pointer.startswith(pointer), err.value.pointer
