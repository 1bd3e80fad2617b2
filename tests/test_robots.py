"""Built-in and user arms: our URDF parser against Pinocchio's own URDF
parser, URDF rejection, and user DH tables with their error pointers."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from dynamics import kinematics, oracle, robots
from dynamics.errors import InvalidModel
from dynamics.robots import urdf, user
from tests.conftest import random_q

URDF_ARMS = {
    "ur5": (urdf.UR5_URDF, "tool0", []),
    "panda": (urdf.PANDA_URDF, "panda_hand_tcp", ["panda_finger_joint1", "panda_finger_joint2"]),
}


def pinocchio_from_urdf(name: str) -> tuple[pin.Model, str]:
    """Pinocchio's own parse of the same file, fingers locked at 0 (reduced model)."""
    path, tool, locked = URDF_ARMS[name]
    model = pin.buildModelFromUrdf(str(urdf.robots_dir() / path))
    if locked:
        ids = [model.getJointId(j) for j in locked]
        model = pin.buildReducedModel(model, ids, pin.neutral(model))
    return model, tool


def test_registry_has_the_four_builtins() -> None:
    assert {"puma560", "stanford", "ur5", "panda"} <= set(robots.names())
    assert robots.get("ur5").dof == 6 and robots.get("panda").dof == 7
    assert robots.get("ur5").source == "urdf" and not robots.get("panda").spherical_wrist


@pytest.mark.parametrize("name", sorted(URDF_ARMS))
def test_urdf_frames_match_pinocchio_urdf_parser(name: str, rng: np.random.Generator) -> None:
    arm = robots.get(name)
    model, tool = pinocchio_from_urdf(name)
    data = model.createData()
    assert model.nq == arm.dof
    assert [model.names[i] for i in range(1, model.njoints)] == arm.joint_names
    qs = random_q(arm, rng, 500)
    hands = kinematics.hand_frame(arm, qs)
    frames = kinematics.link_frames(arm, qs)
    tool_id = model.getFrameId(tool)
    for k, q in enumerate(qs):
        pin.framesForwardKinematics(model, data, q)
        err = np.abs(data.oMf[tool_id].homogeneous - hands[k]).max()
        assert err <= 1e-12, (name, q.tolist(), err)
        for i in range(arm.dof):  # link frame i = the joint's child link frame
            assert np.abs(data.oMi[i + 1].homogeneous - frames[k, i + 1]).max() <= 1e-12, (i, q)


@pytest.mark.parametrize("name", sorted(URDF_ARMS))
def test_urdf_inertias_match_pinocchio_urdf_parser(name: str, rng: np.random.Generator) -> None:
    """Masses, centres and rotated/merged inertias: joint torques and the mass
    matrix of our arm (through the oracle) equal Pinocchio's from the URDF."""
    arm = robots.get(name)
    model, _ = pinocchio_from_urdf(name)
    data = model.createData()
    orc = oracle.for_arm(arm)
    for q in random_q(arm, rng, 50):
        qd, qdd = rng.normal(size=arm.dof), rng.normal(size=arm.dof)
        tau = pin.rnea(model, data, q, qd, qdd)
        assert np.abs(tau - orc.rnea(q, qd, qdd)).max() <= 1e-9, (name, q.tolist())
        mass = pin.crba(model, data, q)
        assert np.abs(np.triu(mass) - np.triu(orc.crba(q))).max() <= 1e-10, q.tolist()


def test_urdf_limits_and_documented_accelerations() -> None:
    ur5, panda = robots.get("ur5"), robots.get("panda")
    assert np.allclose(ur5.max_velocity, [3.15, 3.15, 3.15, 3.2, 3.2, 3.2])
    assert np.allclose(ur5.max_effort, [150, 150, 150, 28, 28, 28])
    assert np.allclose(ur5.max_acceleration, urdf.UR5_ACCELERATION)
    assert np.allclose(panda.max_acceleration, urdf.PANDA_ACCELERATION)
    assert np.allclose(panda.min_position[[3, 5]], [-3.0718, -0.0175])
    # The hand (0.73 kg) and both fingers (0.015 kg each) ride on link 7 (0.735522 kg).
    assert panda.bodies[-1].mass == pytest.approx(0.735522 + 0.73 + 0.03, abs=1e-12)
    assert panda.tool[2, 3] == pytest.approx(0.107 + 0.1034)


def _link(name: str, mass: float = 1.0, extra: str = "") -> str:
    return (f'<link name="{name}"><inertial><origin xyz="0.1 0 0" rpy="0 0 0"/>'
            f'<mass value="{mass}"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" '
            f'izz="0.01"/></inertial>{extra}</link>')


def _joint(name: str, parent: str, child: str, kind: str = "revolute",
           xyz: str = "0 0 0", axis: str = "0 0 1") -> str:
    limit = '<limit lower="-3" upper="3" velocity="2" effort="10"/>'
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="0 0 0"/><axis xyz="{axis}"/>'
            f'{limit}</joint>')


def planar_urdf(extra: str = "") -> str:
    mesh = '<visual><geometry><mesh filename="package://x/y.stl"/></geometry></visual>'
    return ('<?xml version="1.0"?><robot name="planar">' + _link("base") + _link("l1", 2.0, mesh)
            + _link("l2") + _link("tip", 0.5) + _joint("j1", "base", "l1")
            + _joint("j2", "l1", "l2", xyz="0.7 0 0") + _joint("tipj", "l2", "tip", "fixed",
                                                            "0.4 0 0") + extra + "</robot>")


def test_user_urdf_planar_arm_by_hand(rng: np.random.Generator) -> None:
    arm = urdf.arm_from_urdf_string("planar", planar_urdf(), tool_link="tip")
    q = rng.uniform(-3, 3, size=(100, 2))
    p = kinematics.hand_frame(arm, q)[:, :3, 3]
    expect_x = 0.7 * np.cos(q[:, 0]) + 0.4 * np.cos(q.sum(1))
    expect_y = 0.7 * np.sin(q[:, 0]) + 0.4 * np.sin(q.sum(1))
    assert np.abs(p[:, 0] - expect_x).max() < 1e-14 and np.abs(p[:, 1] - expect_y).max() < 1e-14
    # The fixed tip (0.5 kg at x = 0.4 + 0.1 in l2) is folded into link 2.
    assert arm.bodies[1].mass == pytest.approx(1.5)
    assert arm.bodies[1].com[0] == pytest.approx((1.0 * 0.1 + 0.5 * 0.5) / 1.5)
    # Without a tool link the hand is the last moving joint's child link.
    bare = urdf.arm_from_urdf_string("planar", planar_urdf())
    assert np.allclose(bare.tool, np.eye(4))


BOMB = ('<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol">'
        '<!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">]><robot name="x">&lol2;</robot>')
EXTERNAL = ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY e SYSTEM "file:///etc/passwd">]>'
            '<robot name="x"><link name="a">&e;</link></robot>')


@pytest.mark.parametrize(("text", "pointer", "words"), [
    (BOMB, "/urdf", "rejected"),
    (EXTERNAL, "/urdf", "rejected"),
    ("<robot><link", "/urdf", "well-formed"),
    ("<robut/>", "/urdf", "<robot>"),
    (planar_urdf(_joint("j3", "l1", "side", "revolute") + _link("side")), "/tool_link",
     "serial"),
    (planar_urdf(_joint("f", "l2", "x", "floating") + _link("x")), "/urdf/joints/f/type",
     "floating"),
    (planar_urdf(_joint("p", "l2", "x", "planar") + _link("x")), "/urdf/joints/p/type", "planar"),
    (planar_urdf(_joint("j9", "base", "l2")), "/urdf/joints/j9", "kinematic loop"),
    (planar_urdf(_joint("j9", "base", "nowhere")), "/urdf/joints/j9/child", "unknown"),
    (planar_urdf(_link("orphan")), "/urdf/links", "root"),
    (planar_urdf().replace('<mass value="2.0"/>', '<mass value="-2"/>'), "/urdf/links/l1/mass",
     "mass"),
    (planar_urdf().replace('<mass value="2.0"/>', '<mass value="nan"/>'), "/urdf/links/l1/mass",
     "finite"),
    (planar_urdf().replace('velocity="2"', 'velocity="0"', 1), "/urdf/joints/j1/limit",
     "max_velocity"),
    (planar_urdf().replace('ixx="0.01"', 'ixx="0.05"', 1), "/urdf/links/base/inertia",
     "triangle"),
])
def test_bad_urdf_is_rejected(text: str, pointer: str, words: str) -> None:
    with pytest.raises(InvalidModel) as err:
        urdf.arm_from_urdf_string("bad", text, tool_link=None)
    assert err.value.pointer.startswith(pointer), (err.value.pointer, str(err.value))
    assert words in str(err.value), str(err.value)


def test_oversize_urdf_and_unknown_tool_link() -> None:
    with pytest.raises(InvalidModel, match="limit") as err:
        urdf.arm_from_urdf_string("big", planar_urdf() + " " * 2000, max_bytes=1000)
    assert err.value.values["limit"] == 1000
    with pytest.raises(InvalidModel, match="tool link") as err:
        urdf.arm_from_urdf_string("x", planar_urdf(), tool_link="nope")
    assert err.value.pointer == "/tool_link"


def test_continuous_joint_gets_finite_box() -> None:
    text = planar_urdf().replace('name="j1" type="revolute"', 'name="j1" type="continuous"')
    arm = urdf.arm_from_urdf_string("c", text)
    assert arm.min_position[0] == -2 * np.pi and arm.max_position[0] == 2 * np.pi


def _puma_like_rows() -> list[dict[str, object]]:
    h = np.pi / 2
    return [
        {"d": 0.6, "alpha": h, "mass": 3.0, "inertia": [0.1, 0.1, 0.1]},
        {"a": 0.43, "mass": 10.0, "com": [-0.2, 0, 0.1], "inertia": [0.1, 0.4, 0.4]},
        {"a": 0.02, "d": 0.15, "alpha": -h, "mass": 4.0, "inertia": [0.06, 0.08, 0.02]},
        {"d": 0.43, "alpha": h, "mass": 1.0, "inertia": [[2e-3, 0, 0], [0, 1e-3, 0], [0, 0, 2e-3]]},
        {"alpha": -h, "mass": 0.3, "inertia": [3e-4, 4e-4, 3e-4]},
        {"type": "revolute", "mass": 0.1, "com": [0, 0, 0.03], "inertia": [1e-4, 1e-4, 5e-5],
         "min_position": -4.0, "max_position": 4.0, "max_velocity": 3.0,
         "max_acceleration": 9.0, "max_effort": 20.0, "name": "flange"},
    ]


def test_user_dh_table_matches_dh_model_and_detects_the_wrist() -> None:
    rows = _puma_like_rows()
    arm = user.arm_from_dh_table("mine", rows, gravity=(0, 0, -9.81), tool=[0, 0, 0.1])
    assert arm.spherical_wrist and arm.dof == 6 and arm.joint_names[-1] == "flange"
    assert arm.max_acceleration[-1] == 9.0 and arm.max_acceleration[0] == 5.0  # default
    assert arm.hand_point.tolist() == [0, 0, 0.1, 1]
    q = np.array([0.3, -0.2, 0.5, 1.0, -0.7, 0.4])
    # FK by hand from the DH product Rz(q) Tz(d) Tx(a) Rx(alpha).
    t = np.eye(4)
    for qi, row in zip(q, rows, strict=True):
        a, d, al = (float(row.get(k, 0.0)) for k in ("a", "d", "alpha"))  # type: ignore[arg-type]
        c, s, ca, sa = np.cos(qi), np.sin(qi), np.cos(al), np.sin(al)
        t = t @ np.array([[c, -s * ca, s * sa, a * c], [s, c * ca, -c * sa, a * s],
                          [0, sa, ca, d], [0, 0, 0, 1]])
    assert np.abs(kinematics.link_frames(arm, q)[-1] - t).max() < 1e-14
    no_wrist = [*rows[:5], {**rows[5], "a": 0.05}]
    no_wrist[4] = {**rows[4], "d": 0.1}
    assert not user.arm_from_dh_table("mine2", no_wrist).spherical_wrist
    prismatic = user.arm_from_dh_table("p", [{"type": "prismatic"}])
    assert prismatic.max_position[0] == 1.0 and prismatic.prismatic[0]


@pytest.mark.parametrize(("row", "change", "pointer"), [
    (2, {"mass": float("nan")}, "/links/2/mass"),
    (1, {"mass": -1.0}, "/links/1/mass"),
    (3, {"inertia": [1.0, -0.5, 1.0]}, "/links/3/inertia"),
    (3, {"inertia": [1.0, 0.1, 0.1]}, "/links/3/inertia"),  # triangle inequality (strict)
    (4, {"inertia": [[1, 0.2, 0], [0, 1, 0], [0, 0, 1]]}, "/links/4/inertia"),
    (0, {"type": "spherical"}, "/links/0/type"),
    (5, {"min_position": 1.0, "max_position": -1.0}, "/links/5/min_position"),
    (5, {"max_velocity": 0.0}, "/links/5/max_velocity"),
    (5, {"max_effort": float("inf")}, "/links/5/max_effort"),
    (2, {"com": [0.0, 1.0]}, "/links/2/com"),
    (2, {"a": "0.1"}, "/links/2/a"),
    (2, {"alpha": True}, "/links/2/alpha"),
    (2, {"colour": "red"}, "/links/2/colour"),
    (1, {"name": "joint1"}, "/links/1/name"),
])
def test_user_dh_table_errors_point_at_the_field(row: int, change: dict[str, object],
                                                 pointer: str) -> None:
    rows = _puma_like_rows()
    rows[row] = {**rows[row], **change}
    with pytest.raises(InvalidModel) as err:
        user.arm_from_dh_table("bad", rows)
    assert err.value.pointer == pointer, (change, err.value.pointer, str(err.value))


def test_user_dh_table_shape_errors() -> None:
    for rows, pointer in (([], "/links"), (["x"], "/links/0"), ([{}] * 40, "/links")):
        with pytest.raises(InvalidModel) as err:
            user.arm_from_dh_table("bad", rows)
        assert err.value.pointer == pointer
    with pytest.raises(InvalidModel) as err:
        user.arm_from_dh_table("bad", [{}], gravity=(0, float("nan"), 0))
    assert err.value.pointer == "/gravity"
    with pytest.raises(InvalidModel) as err:
        user.arm_from_dh_table("bad", [{}], tool=np.ones((4, 4)))
    assert err.value.pointer == "/tool"
    with pytest.raises(InvalidModel) as err:
        user.arm_from_dh_table("bad", [{"mass": -1}], pointer_prefix="/dh/rows")
    assert err.value.pointer == "/dh/rows/0/mass"


def rich_urdf() -> str:
    """Rotated inertials, unnormalised axes, a prismatic joint, a massive link
    fixed mid-chain, an off-chain fixed sensor and a fixed tool."""
    def link(name: str, m: float, rpy: str, xyz: str) -> str:
        return (f'<link name="{name}"><inertial><origin xyz="{xyz}" rpy="{rpy}"/>'
                f'<mass value="{m}"/><inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.04" '
                f'iyz="0.003" izz="0.05"/></inertial></link>')

    def joint(name: str, kind: str, parent: str, child: str, xyz: str, rpy: str,
              axis: str = "0 0 1") -> str:
        return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
                f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
                '<limit lower="-2" upper="2" velocity="1" effort="50"/></joint>')

    return ('<robot name="rich">' + link("base", 5, "0 0 0", "0 0 0")
            + link("a", 2.0, "0.3 -0.2 0.9", "0.1 0.02 -0.05")
            + link("mid", 1.5, "1.1 0.4 -0.3", "0 0.1 0.2")
            + link("b", 1.2, "-0.5 0.7 0.2", "0.05 -0.1 0.3")
            + link("sensor", 0.4, "0.2 0.2 0.2", "0.01 0.02 0.03")
            + link("c", 0.8, "0.1 1.2 -0.8", "-0.02 0.04 0.1") + link("tcp", 0.0, "0 0 0", "0 0 0")
            + joint("j1", "revolute", "base", "a", "0 0 0.3", "0.1 0.2 0.3")
            + joint("fix", "fixed", "a", "mid", "0.2 0 0.1", "0.5 -0.4 0.3")
            + joint("j2", "prismatic", "mid", "b", "0 0.1 0.2", "-0.3 0.2 0.1", "1 1 0")
            + joint("sens", "fixed", "b", "sensor", "0.1 0.1 0", "0 0 1.0")
            + joint("j3", "revolute", "b", "c", "0.3 0 0", "1.2 0 -0.6", "0 2 1")
            + joint("tool", "fixed", "c", "tcp", "0 0 0.15", "0.3 0.3 0.3") + "</robot>")


def test_rich_user_urdf_matches_pinocchio(rng: np.random.Generator) -> None:
    text = rich_urdf()
    arm = urdf.arm_from_urdf_string("rich", text, tool_link="tcp")
    model = pin.buildModelFromXML(text)
    data = model.createData()
    orc = oracle.for_arm(arm)
    assert arm.dof == model.nq == 3 and arm.prismatic.tolist() == [False, True, False]
    tcp = model.getFrameId("tcp")
    for q in random_q(arm, rng, 200):
        pin.framesForwardKinematics(model, data, q)
        err = np.abs(data.oMf[tcp].homogeneous - kinematics.hand_frame(arm, q)).max()
        assert err <= 1e-12, (q.tolist(), err)
        qd, qdd = rng.normal(size=3), rng.normal(size=3)
        tau = pin.rnea(model, data, q, qd, qdd)
        assert np.abs(tau - orc.rnea(q, qd, qdd)).max() <= 1e-10, q.tolist()
