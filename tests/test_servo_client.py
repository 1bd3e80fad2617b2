"""The servo client end to end against a real server started here
(uvicorn in a subprocess on a free loopback port, its own SQLite file)."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from dynamics import robots
from dynamics.errors import InvalidRequest, PhaseplanError
from servo import client
from tests.service_fixtures import ROOT, Server, free_port

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    srv = Server(tmp_path_factory.mktemp("db") / "p.sqlite3")
    srv.start()
    try:
        yield srv.url
    finally:
        srv.stop()


def test_run_exact_and_paul_through_the_service(server: str, tmp_path: Path) -> None:
    arm = robots.get("puma560")
    request = client.default_request(arm, seed=4)
    exact = client.run(server, "puma560", "exact", request)
    assert exact["plan"]["method"] == "switching" and exact["plan"]["segments"] >= 2
    assert exact["report"]["max_error_overall"] < 1e-5
    png = tmp_path / "paul.png"
    paul = client.run(server, "puma560", "paul", request, plot=str(png))
    assert paul["plan"]["has_dynamics"]  # options.dynamics was asked for: the service's D/E
    assert paul["report"]["evaluations_per_second"] == 0
    assert paul["report"]["max_error_overall"] > exact["report"]["max_error_overall"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert abs(paul["plan"]["duration"] - exact["plan"]["duration"]) < 1e-12


def test_compare_every_controller(server: str) -> None:
    out = client.compare(server, "stanford")
    names = [r["controller"] for r in out["controllers"]]
    assert {"exact", "paul", "predictor-corrector", "pd-gravity", "joint-locking"} <= set(names)
    assert out["table"].count("\n") == len(names) + 1
    for row in out["controllers"]:
        assert np.isfinite(row["max_error_overall"]), row["controller"]


def test_bad_input_is_reported(server: str) -> None:
    with pytest.raises(InvalidRequest) as exc:
        client.run(server, "puma560", "telepathy")
    assert exc.value.pointer == "/controller"
    bad = {"robot": "puma560", "waypoints": [{"q": [0.0] * 5}, {"q": [0.1] * 6}]}
    with pytest.raises(PhaseplanError):
        client.run(server, "puma560", "exact", bad)
    with pytest.raises(PhaseplanError) as unreachable:
        client.run(f"http://127.0.0.1:{free_port()}", "puma560", "exact")
    assert unreachable.value.pointer == "/url"


def test_cli_servo_prints_a_json_report_and_plots(server: str, tmp_path: Path) -> None:
    import json

    req = tmp_path / "req.json"
    req.write_text(json.dumps(client.default_request(robots.get("puma560"), seed=5)))
    png = tmp_path / "cli.png"
    done = subprocess.run([str(Path(sys.executable).parent / "phaseplan"), "servo", "--url",
                           server, "--robot", "puma560", "--controller", "predictor-corrector",
                           "--json", "--plot", str(png), str(req)], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    out = json.loads(done.stdout)
    assert out["report"]["controller"] == "predictor-corrector"
    assert out["report"]["max_error_overall"] < 1e-2
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_typical_controller_through_the_service(server: str) -> None:
    arm = robots.get("puma560")
    request = client.default_request(arm, seed=6)
    own = client.run(server, "puma560", "typical", request)  # stored with options.typical
    assert own["typical"]["plan_id"] == own["plan"]["id"]
    assert own["report"]["evaluations_per_second"] == 0 and own["report"]["fallbacks"] == 0
    assert max(own["report"]["torque_error_max"]) < 0.05  # N·m, knot offsets only
    nearby = {**request, "waypoints": [{"q": (np.array(w["q"]) + 0.01).tolist()}
                                       for w in request["waypoints"]]}
    other = client.run(server, "puma560", "typical", nearby, typical_plan=own["plan"]["id"])
    assert other["plan"]["id"] != own["plan"]["id"]
    assert other["typical"]["plan_id"] == own["plan"]["id"]
    assert other["report"]["fallbacks"] == 0
    assert max(other["report"]["torque_error_max"]) > max(own["report"]["torque_error_max"])
    assert other["report"]["max_error_overall"] < 1e-3
    with pytest.raises(PhaseplanError):  # a plan without a stored typical trajectory
        client.run(server, "puma560", "typical", nearby, typical_plan=other["plan"]["id"])


def test_robot_disagreeing_with_the_request_is_an_error(server: str) -> None:
    request = client.default_request(robots.get("stanford"))
    with pytest.raises(InvalidRequest) as exc:
        client.run(server, "puma560", "exact", request)
    assert exc.value.pointer == "/robot"


def _on_a_terminal(args: list[str]) -> str:
    """stdout of a command run with its stdout on a pseudo-terminal."""
    import os

    master, slave = os.openpty()
    try:
        done = subprocess.run(args, stdout=slave, stderr=subprocess.PIPE, timeout=120, cwd=ROOT)
        os.close(slave)
        chunks = []
        while True:
            try:
                chunk = os.read(master, 65536)
            except OSError:
                break
            if not chunk:
                break
            chunks.append(chunk)
    finally:
        os.close(master)
    assert done.returncode == 0, done.stderr[-2000:]
    return b"".join(chunks).decode().replace("\r\n", "\n")


def test_cli_servo_prints_a_table_on_a_terminal(server: str, tmp_path: Path) -> None:
    """A table for a person at a terminal (or with --table), the contract's JSON report
    when the output is piped (or with --json)."""
    exe = str(Path(sys.executable).parent / "phaseplan")
    piped = subprocess.run([exe, "servo", "--url", server, "--robot", "stanford"],
                           capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert piped.returncode == 0 and json.loads(piped.stdout)["robot"] == "stanford"
    forced = subprocess.run([exe, "servo", "--url", server, "--robot", "stanford", "--table"],
                            capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert forced.stdout.splitlines()[0].startswith("stanford: plan ")
    lines = _on_a_terminal([exe, "servo", "--url", server, "--robot", "stanford"]).splitlines()
    assert lines[0].startswith("stanford: plan ")
    assert lines[1].split()[:3] == ["controller", "max", "err"]
    assert lines[2].split()[0] == "exact" and len(lines) == 3
    req = tmp_path / "r.json"
    req.write_text(json.dumps(client.default_request(robots.get("stanford"))))
    bad = subprocess.run([exe, "servo", "--url", server, "--robot", "puma560", str(req)],
                         capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1, bad.stderr
    assert bad.stderr.startswith("phaseplan: invalid_request:") and "/robot" in bad.stderr
    implied = subprocess.run([exe, "servo", "--url", server, "--json", str(req)],
                             capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert implied.returncode == 0 and json.loads(implied.stdout)["robot"] == "stanford"
