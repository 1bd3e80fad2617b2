"""The CLI with user robots: ``--robot-file`` (URDF with tool link and locks, or
a POST /robots JSON body) on plan, batch and servo, and ``--url`` (the robots a
real service stores). Hand waypoints are checked with Pinocchio built from the
same file; errors are one line with a non-zero exit."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation

from tests.service_fixtures import ROOT, Server, server

__all__ = ["server"]
DATA = Path(__file__).resolve().parent / "data" / "urdf"
PANDA = ["--robot-file", str(DATA / "panda.urdf"), "--tool-link", "panda_hand_tcp",
         "--lock", "panda_finger_joint1=0.02", "--lock", "panda_finger_joint2=0.02"]
Q_START = [0.0, 0.2, 0.0, -1.5, 0.0, 1.8, 0.2]
Q_HAND = [0.3, 0.1, -0.2, -1.3, 0.1, 1.7, 0.1]
Q_GOAL = [0.5, 0.0, -0.3, -1.2, 0.2, 1.6, 0.0]


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "service.cli", *args], cwd=ROOT, text=True,
                          capture_output=True, timeout=300)


def _one_line_error(out: subprocess.CompletedProcess[str], code: str) -> None:
    assert out.returncode == 2, (out.returncode, out.stdout[:300], out.stderr)
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"phaseplan: {code}: "), out.stderr


def panda_hand(q: list[float]) -> np.ndarray:
    """Pinocchio's panda_hand_tcp frame at q, fingers at 0.02 m (its own parse)."""
    full = pin.buildModelFromXML((DATA / "panda.urdf").read_text())
    ids = [full.getJointId(n) for n in ("panda_finger_joint1", "panda_finger_joint2")]
    q_ref = pin.neutral(full)
    q_ref[[full.joints[i].idx_q for i in ids]] = 0.02
    model = pin.buildReducedModel(full, ids, q_ref)
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.asarray(q))
    return np.asarray(data.oMf[model.getFrameId("panda_hand_tcp")].homogeneous)


def panda_request(name: str = "panda") -> dict[str, Any]:
    t = panda_hand(Q_HAND)
    psi, theta, phi = Rotation.from_matrix(t[:3, :3]).as_euler("ZYX")
    hand = {"position": t[:3, 3].tolist(), "angles": [phi, theta, psi]}
    return {"robot": name, "waypoints": [{"q": Q_START}, {"hand": hand}, {"q": Q_GOAL}],
            "options": {"dynamics": True}}


def _check_panda_plan(body: dict[str, Any]) -> None:
    plan = body["plans"]["switching"]
    assert plan["status"] == "ok" and plan["verification"]["ok"], plan["verification"]
    tw = plan["waypoint_times"][1]
    seg = next(s for s in plan["segments"] if abs(s["t"] - tw) < 1e-12)
    assert np.abs(panda_hand(seg["q"]) - panda_hand(Q_HAND)).max() <= 1e-6


def test_plan_with_a_urdf_robot_file(tmp_path: Path) -> None:
    req = tmp_path / "req.json"
    req.write_text(json.dumps(panda_request()))  # the file's robot is called panda
    out = _cli("plan", str(req), *PANDA, "--plot", str(tmp_path / "p.png"))
    assert out.returncode == 0, out.stderr
    body = json.loads(out.stdout)
    _check_panda_plan(body)
    assert body["robot"] == "panda" and (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    from dynamics import robots

    # fingers at 0.02 m, not the built-in's 0: another arm than the built-in panda
    assert body["robot_hash"] != robots.get("panda").content_hash
    _one_line_error(_cli("plan", str(req), "--robot-file", str(DATA / "panda.urdf")),
                    "invalid_model")  # the fingers branch: name a tool link, lock them
    _one_line_error(_cli("plan", str(req), *PANDA, "--robot-name", "other"), "invalid_request")
    _one_line_error(_cli("plan", str(req), *PANDA[:4], "--lock", "panda_finger_joint1"),
                    "invalid_request")
    _one_line_error(_cli("plan", str(req), "--tool-link", "x"), "invalid_request")
    _one_line_error(_cli("plan", str(req), "--robot-file", str(tmp_path / "none.urdf")),
                    "invalid_request")


def two_link_body(name: str, a1: float = 0.5) -> dict[str, Any]:
    return {"name": name, "dh": {"rows": [
        {"a": a1, "mass": 1.0, "com": [-a1 / 2, 0, 0], "inertia": [0.01, 0.02, 0.02]},
        {"a": 0.4, "mass": 0.5, "com": [-0.2, 0, 0], "inertia": [0.01, 0.01, 0.01]}]}}


def _line(robot: str, goal: list[float]) -> str:
    return json.dumps({"robot": robot, "waypoints": [{"q": [0.0] * len(goal)}, {"q": goal}]})


def _end(body: dict[str, Any]) -> np.ndarray:
    s = body["plans"]["switching"]["segments"][-1]
    return (np.array(s["q"]) + np.array(s["qd"]) * s["duration"]
            + 0.5 * np.array(s["qdd"]) * s["duration"] ** 2)


def test_batch_with_a_json_robot_file(tmp_path: Path) -> None:
    robot = tmp_path / "arm.json"
    robot.write_text(json.dumps(two_link_body("ignored")))
    lines = [_line("mine", [0.5, -0.4]), _line("puma560", [0.1] * 6), _line("nobody", [0.1])]
    inp = tmp_path / "in.jsonl"
    inp.write_text("\n".join(lines) + "\n")
    out = _cli("batch", str(inp), "-o", str(tmp_path / "out.jsonl"), "--workers", "1",
               "--robot-file", str(robot), "--robot-name", "mine")
    assert out.returncode == 2, out.stderr  # line 3 names an unknown robot: bad input
    res = [json.loads(x) for x in (tmp_path / "out.jsonl").read_text().splitlines()]
    assert [r["status"] for r in res] == ["ok", "ok", "error"], res
    np.testing.assert_allclose(_end(res[0]["response"]), [0.5, -0.4], atol=1e-9)
    assert res[2]["error"]["code"] == "unknown_robot"


def test_plan_and_batch_with_the_robots_of_a_service(server: Server, tmp_path: Path) -> None:
    r = httpx.post(server.url + "/robots", json=two_link_body("stored", 0.7))
    assert r.status_code == 201, r.text
    req = tmp_path / "req.json"
    req.write_text(_line("stored", [0.6, 0.3]))
    out = _cli("plan", str(req), "--url", server.url)
    assert out.returncode == 0, out.stderr
    body = json.loads(out.stdout)
    assert body["robot_hash"] == r.json()["content_hash"]
    np.testing.assert_allclose(_end(body), [0.6, 0.3], atol=1e-9)
    inp = tmp_path / "in.jsonl"
    inp.write_text(_line("stored", [0.2, 0.1]) + "\n" + _line("elsewhere", [0.1, 0.1]) + "\n")
    out = _cli("batch", str(inp), "-o", str(tmp_path / "out.jsonl"), "--workers", "1",
               "--url", server.url)
    assert out.returncode == 2, out.stderr  # line 2: an unknown robot
    res = [json.loads(x) for x in (tmp_path / "out.jsonl").read_text().splitlines()]
    assert res[0]["response"]["robot_hash"] == r.json()["content_hash"]
    assert res[1]["error"]["code"] == "unknown_robot"
    req.write_text(_line("elsewhere", [0.1, 0.1]))
    _one_line_error(_cli("plan", str(req), "--url", server.url), "unknown_robot")
    _one_line_error(_cli("plan", str(req)), "unknown_robot")


def test_servo_uploads_the_file_robot(server: Server, tmp_path: Path) -> None:
    req = tmp_path / "req.json"
    req.write_text(json.dumps({k: v for k, v in panda_request("cli_panda").items()
                               if k != "options"}))
    out = _cli("servo", "--url", server.url, "--robot", "cli_panda", *PANDA, "--json", str(req))
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)  # --json: the table is the default (issue 16)
    assert report["robot"] == "cli_panda" and report["plan"]["segments"] > 0
    stored = httpx.get(server.url + "/robots/cli_panda").json()
    assert stored["hand"]["link"] == "panda_hand_tcp" and stored["dof"] == 7
    plan = httpx.get(f"{server.url}/plans/{report['plan']['id']}").json()
    assert plan["robot_hash"] == stored["content_hash"]
    _check_panda_plan(plan)
    again = _cli("servo", "--url", server.url, "--robot", "cli_panda", *PANDA, str(req))
    assert again.returncode == 0, again.stderr  # the same robot: reused
    other = ["--robot-file", str(DATA / "ur5_robot.urdf"), "--tool-link", "tool0"]
    _one_line_error(_cli("servo", "--url", server.url, "--robot", "cli_panda", *other),
                    "robot_exists")
