"""The three real URDFs of tests/data/urdf (unmodified example-robot-data files)
uploaded over HTTP with their tool link, base link and locked fingers, checked
against Pinocchio built independently from the same file (its own URDF parser,
the locked joints removed by ``buildReducedModel``): forward kinematics of the
tool link and inverse dynamics to 1e-9 on seeded random states (the failing
input is printed), then a multi-waypoint plan through hand waypoints, verified
by the service's verifier and checked with Pinocchio at the waypoint times."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from service.app import create_app
from service.settings import Settings

DATA = Path(__file__).resolve().parent / "data" / "urdf"


@dataclass(frozen=True)
class Case:
    """One upload: the file, the chain options, and what Pinocchio must lock."""

    file: str
    root: str  # the file's root link: the default base link
    tool_link: str
    base_link: str | None = None
    locked: dict[str, float] = field(default_factory=dict)  # as uploaded
    held: dict[str, float] = field(default_factory=dict)  # every joint Pinocchio locks
    extra: dict[str, Any] = field(default_factory=dict)

    def body(self, name: str) -> dict[str, Any]:
        out: dict[str, Any] = {"name": name, "urdf": (DATA / self.file).read_text(),
                               "tool_link": self.tool_link, **self.extra}
        if self.base_link is not None:
            out["base_link"] = self.base_link
        if self.locked:
            out["locked_joints"] = self.locked
        return out


CASES = {
    "my_ur5": Case("ur5_robot.urdf", "world", "tool0"),
    "my_ur5_gripper": Case("ur5_gripper.urdf", "world", "tool0", base_link="base_link",
                           extra={"max_acceleration": {"shoulder_pan_joint": 4.0}}),
    # finger 2 mimics finger 1: locking finger 1 holds both (Pinocchio locks both)
    "my_panda": Case("panda.urdf", "panda_link0", "panda_hand_tcp",
                     locked={"panda_finger_joint1": 0.02},
                     held={"panda_finger_joint1": 0.02, "panda_finger_joint2": 0.02}),
}


@dataclass
class Reference:
    """Pinocchio's model of the chain, built from the file by Pinocchio itself."""

    model: pin.Model
    data: pin.Data
    base: int
    tool: int

    def hand(self, q: np.ndarray) -> np.ndarray:
        """The tool link's frame in the base link's frame, 4x4."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return (self.data.oMf[self.base].inverse() * self.data.oMf[self.tool]).homogeneous

    def tau(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        return np.asarray(pin.rnea(self.model, self.data, q, qd, qdd))


def reference(case: Case) -> Reference:
    full = pin.buildModelFromXML((DATA / case.file).read_text())
    q_ref = pin.neutral(full)
    for name, value in case.held.items():
        q_ref[full.joints[full.getJointId(name)].idx_q] = value
    model = pin.buildReducedModel(full, [full.getJointId(n) for n in case.held], q_ref)
    return Reference(model, model.createData(), model.getFrameId(case.base_link or case.root),
                     model.getFrameId(case.tool_link))


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("urdf") / "db.sqlite3"
    with TestClient(create_app(Settings(db_path=db, start_workers=False))) as c:
        for name, case in CASES.items():
            r = c.post("/robots", json=case.body(name))
            assert r.status_code == 201, r.text[:500]
        yield c


def _q(info: dict[str, Any], rng: np.random.Generator, spread: float = 1.0) -> np.ndarray:
    lo = np.array([j["min_position"] for j in info["joints"]])
    hi = np.array([j["max_position"] for j in info["joints"]])
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    return mid + spread * half * rng.uniform(-1, 1, size=len(lo))


@pytest.mark.parametrize("name", sorted(CASES))
def test_resource_describes_the_chain(api: TestClient, name: str) -> None:
    case, ref = CASES[name], reference(CASES[name])
    info = api.get(f"/robots/{name}").json()
    names = [ref.model.names[i] for i in range(1, ref.model.njoints)]
    assert [j["name"] for j in info["joints"]] == names and info["dof"] == ref.model.nq
    assert info["origin"] == "urdf" and info["hand"]["link"] == case.tool_link
    assert info["base_link"] == (case.base_link or case.root)
    assert info["locked_joints"] == case.held
    np.testing.assert_allclose([j["max_velocity"] for j in info["joints"]],
                               ref.model.velocityLimit, rtol=1e-15)
    np.testing.assert_allclose([j["max_effort"] for j in info["joints"]],
                               ref.model.effortLimit, rtol=1e-15)
    np.testing.assert_allclose([j["min_position"] for j in info["joints"]],
                               ref.model.lowerPositionLimit, rtol=1e-15)
    for j in info["joints"]:  # URDF position, velocity and effort limits are the robot's
        assert j["hard"] == {"position": True, "velocity": True, "acceleration": False,
                             "effort": True}, j
    if name == "my_ur5_gripper":
        assert info["joints"][0]["max_acceleration"] == 4.0
        assert info["joints"][1]["max_acceleration"] == pytest.approx(3.15 / 0.25)


@pytest.mark.parametrize("name", sorted(CASES))
def test_forward_kinematics_match_pinocchio(api: TestClient, name: str,
                                            rng: np.random.Generator) -> None:
    ref = reference(CASES[name])
    info = api.get(f"/robots/{name}").json()
    for _ in range(15):
        q = _q(info, rng)
        r = api.post("/kinematics/forward", json={"robot": name, "q": q.tolist()})
        assert r.status_code == 200, r.text
        err = np.abs(np.array(r.json()["transform"]) - ref.hand(q)).max()
        assert err <= 1e-9, (name, q.tolist(), err)


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("method", ["recurrence", "lagrange"])
def test_inverse_dynamics_match_pinocchio(api: TestClient, name: str, method: str,
                                          rng: np.random.Generator) -> None:
    ref = reference(CASES[name])
    info = api.get(f"/robots/{name}").json()
    for _ in range(10):
        q, qd, qdd = _q(info, rng), rng.normal(size=info["dof"]), rng.normal(size=info["dof"])
        r = api.post("/dynamics/inverse", json={"robot": name, "q": q.tolist(),
                                                "qd": qd.tolist(), "qdd": qdd.tolist(),
                                                "method": method})
        assert r.status_code == 200, r.text
        err = np.abs(np.array(r.json()["tau"]) - ref.tau(q, qd, qdd)).max()
        assert err <= 1e-9, (name, method, q.tolist(), qd.tolist(), qdd.tolist(), err)


def _pose(t: np.ndarray) -> dict[str, list[float]]:
    """Hand pose (position, (phi, theta, psi) with R = Rz(psi) Ry(theta) Rx(phi))."""
    psi, theta, phi = Rotation.from_matrix(t[:3, :3]).as_euler("ZYX")
    return {"position": t[:3, 3].tolist(), "angles": [phi, theta, psi]}


@pytest.mark.parametrize("name", sorted(CASES))
def test_plan_through_hand_waypoints_is_verified(api: TestClient, name: str) -> None:
    ref = reference(CASES[name])
    info = api.get(f"/robots/{name}").json()
    rng = np.random.default_rng(sum(map(ord, name)))
    qs = [_q(info, rng, 0.3) for _ in range(5)]
    targets = {1: ref.hand(qs[1]), 3: ref.hand(qs[3])}
    waypoints = [{"hand": _pose(targets[k])} if k in targets else {"q": q.tolist()}
                 for k, q in enumerate(qs)]
    r = api.post("/plans", json={"robot": name, "waypoints": waypoints})
    assert r.status_code == 201, (name, [q.tolist() for q in qs], r.text[:800])
    body = r.json()
    assert body["robot_hash"] == info["content_hash"]
    plan = body["plans"]["switching"]
    assert plan["status"] == "ok" and plan["verification"]["ok"], (name, plan["verification"])
    for k, target in targets.items():
        tw = plan["waypoint_times"][k]
        seg = next(s for s in plan["segments"] if abs(s["t"] - tw) < 1e-12)
        err = np.abs(ref.hand(np.array(seg["q"])) - target).max()
        assert err <= 1e-6, (name, k, [q.tolist() for q in qs], err)


def test_uploaded_ur5_with_tool0_is_the_builtin_ur5(api: TestClient) -> None:
    """The same file, hand frame and accelerations give the built-in's content hash
    (the hash ignores the name); without tool_link the hand is wrist_3_link."""
    from dynamics.robots import urdf

    text = (DATA / "ur5_robot.urdf").read_text()
    same = {"name": "ur5_copy", "urdf": text, "tool_link": "tool0",
            "max_acceleration": list(urdf.UR5_ACCELERATION)}
    assert api.post("/robots", json=same).status_code == 201
    assert api.get("/robots/ur5_copy").json()["content_hash"] == \
        api.get("/robots/ur5").json()["content_hash"]
    bare = api.post("/robots", json={"name": "ur5_bare", "urdf": text}).json()
    assert bare["hand"]["link"] == "wrist_3_link"
    np.testing.assert_array_equal(bare["hand"]["transform"], np.eye(4))
