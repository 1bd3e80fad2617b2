"""The ``phaseplan`` command: plan, batch (process pool and dask give the
same results), opcount, servo against a real server, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from service import batch
from tests import service_cases as cases
from tests.service_fixtures import ROOT, Server, server

__all__ = ["server"]


def _cli(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "service.cli", *args], cwd=ROOT, text=True,
                          capture_output=True, input=stdin, timeout=120)


def test_plan_to_stdout_with_plot(tmp_path: Path) -> None:
    req = tmp_path / "req.json"
    req.write_text(json.dumps(cases.switching()))
    out = _cli("plan", str(req), "--plot", str(tmp_path / "p.png"))
    assert out.returncode == 0, out.stderr
    body = json.loads(out.stdout)
    seg = body["plans"]["switching"]["segments"][-1]
    end = (np.array(seg["q"]) + np.array(seg["qd"]) * seg["duration"]
           + 0.5 * np.array(seg["qdd"]) * seg["duration"] ** 2)
    np.testing.assert_allclose(end, cases.Q2, atol=1e-9)
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"


def test_plan_table_compares_methods(tmp_path: Path) -> None:
    req = tmp_path / "req.json"
    req.write_text(json.dumps(cases.switching()))
    out = _cli("plan", str(req), "--methods", "switching,topp", "--table")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].split()[:3] == ["method", "status", "duration"]
    rows = {line.split()[0]: line.split() for line in lines[2:]}
    assert set(rows) == {"switching", "topp"}
    assert rows["switching"][1] == "ok"
    # The time-optimal plan is never slower than TOPP on the same waypoints.
    assert float(rows["switching"][2]) <= float(rows["topp"][2]) + 1e-9


@pytest.mark.parametrize(("content", "code"), [
    ("{not json", "malformed_json"),
    (json.dumps({**cases.switching(), "robot": "r2d2"}), "unknown_robot"),
    (json.dumps({**cases.switching(), "waypoints": []}), "validation_error"),
    (json.dumps({**cases.switching(), "waypoints": [{"q": [0.0] * 5}, {"q": [0.0] * 6}]}),
     "invalid_request"),
])
def test_errors_are_one_line(tmp_path: Path, content: str, code: str) -> None:
    req = tmp_path / "bad.json"
    req.write_text(content)
    out = _cli("plan", str(req))
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"phaseplan: {code}: "), out.stderr
    assert "Traceback" not in out.stderr and out.stdout == ""


def test_missing_file_is_one_line() -> None:
    out = _cli("plan", "/nonexistent/req.json")
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "io_error" in out.stderr


def _lines() -> list[str]:
    good = [json.dumps(cases.switching()), json.dumps(cases.five_waypoints()),
            json.dumps(cases.switching(robot="stanford") | {"waypoints": [
                {"q": [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]}, {"q": [0.3, -0.2, 0.6, 0.2, 0.1, 0.0]}]})]
    return [good[0], "{broken", good[1], json.dumps({**cases.switching(), "robot": "r2d2"}),
            "", good[2]]


def _strip(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _strip(v) for k, v in x.items() if k not in ("compute_time", "info")}
    if isinstance(x, list):
        return [_strip(v) for v in x]
    return x


def test_batch_process_and_dask_agree(tmp_path: Path) -> None:
    from dask.distributed import LocalCluster

    lines = _lines()
    inp = tmp_path / "in.jsonl"
    inp.write_text("\n".join(lines) + "\n")
    out = _cli("batch", str(inp), "-o", str(tmp_path / "proc.jsonl"), "--workers", "2")
    assert out.returncode == 2, out.stderr  # bad lines are bad input
    assert "it/s" not in out.stderr and "plan/s" not in out.stderr  # no bar when piped
    summary = json.loads(out.stderr.splitlines()[0])
    assert summary["error_lines"] == [2, 4, 5] and (summary["total"], summary["ok"]) == (6, 3)
    assert out.stderr.splitlines()[1].startswith("phaseplan: batch: 3 of 6 lines failed: 2, 4, 5")
    proc = [json.loads(x) for x in (tmp_path / "proc.jsonl").read_text().splitlines()]
    assert [r["status"] for r in proc] == ["ok", "error", "ok", "error", "error", "ok"]
    assert proc[1]["error"]["code"] == "malformed_json"
    assert proc[3]["error"]["code"] == "unknown_robot"
    assert proc[4]["error"]["code"] == "validation_error" and "blank" in proc[4]["error"]["detail"]
    assert [r["line"] for r in proc] == [1, 2, 3, 4, 5, 6]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        batch.run(lines, tmp_path / "dask.jsonl", executor="dask",
                  address=cluster.scheduler_address)
    dsk = [json.loads(x) for x in (tmp_path / "dask.jsonl").read_text().splitlines()]
    assert _strip(dsk) == _strip(proc)


def test_batch_all_good_exits_0(tmp_path: Path) -> None:
    inp = tmp_path / "in.jsonl"
    inp.write_text(json.dumps(cases.switching()) + "\n")
    out = _cli("batch", str(inp), "-o", str(tmp_path / "out.jsonl"), "--workers", "1")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stderr.splitlines()[-1])["error_lines"] == []


def test_batch_dask_address_that_does_not_answer(tmp_path: Path) -> None:
    from tests.service_fixtures import free_port

    inp = tmp_path / "in.jsonl"
    inp.write_text(json.dumps(cases.switching()) + "\n")
    out = _cli("batch", str(inp), "-o", str(tmp_path / "out.jsonl"), "--executor", "dask",
               "--address", f"tcp://127.0.0.1:{free_port()}")
    assert out.returncode == 1, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("phaseplan: dask_unreachable: no dask "
                                                   "scheduler answers at "), out.stderr
    assert "within 5 s" in lines[0] and "Traceback" not in out.stderr


def test_opcount_table() -> None:
    out = _cli("opcount", "--robot", "puma560")
    assert out.returncode == 0, out.stderr
    from dynamics import opcount, robots

    assert "| recurrence |" in out.stdout and "Uicker/Kahn" in out.stdout
    assert out.stdout.strip() == opcount.format_table(
        opcount.counts(robots.get("puma560"))).strip()


def test_servo_against_server(server: Server, tmp_path: Path) -> None:
    req = tmp_path / "req.json"
    req.write_text(json.dumps(cases.switching()))
    out = _cli("servo", "--url", server.url, "--robot", "puma560", "--json", str(req))
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["robot"] == "puma560" and report["plan"]["segments"] > 0
    bad = _cli("servo", "--url", server.url, "--robot", "puma560", "--controller", "nope")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1


def test_kernel_to_stdout_and_files(tmp_path: Path) -> None:
    from dynamics import kernel, robots

    arm = robots.get("ur5")
    out = _cli("kernel", "ur5", "--format", "float32")
    assert out.returncode == 0, out.stderr
    assert out.stdout == kernel.source(arm, "float32")
    head = _cli("kernel", "ur5", "--header")
    assert head.stdout == kernel.header(arm, "float64")
    target = tmp_path / "ur5_fixed.c"
    written = _cli("kernel", "ur5", "--format", "fixed", "-o", str(target))
    assert written.returncode == 0, written.stderr
    assert target.read_text() == kernel.source(arm, "fixed")
    assert "PHASEPLAN_DOF 6" in target.with_suffix(".h").read_text()
    bad = _cli("kernel", "ur5", "--format", "float16")
    assert bad.returncode == 2 and "invalid choice" in bad.stderr
    unknown = _cli("kernel", "nobody")
    assert unknown.returncode == 2 and unknown.stderr.startswith("phaseplan: unknown_robot:")


def test_servo_help_lists_every_controller() -> None:
    from servo import catalog, methods

    assert list(catalog.SUMMARY) == methods.names()
    out = _cli("servo", "--help")
    for name in methods.names():
        assert f"  {name} " in out.stdout, name
    assert "default motion" in out.stdout


def test_batch_bar_on_a_terminal(tmp_path: Path) -> None:
    import os
    import pty

    inp = tmp_path / "in.jsonl"
    inp.write_text(json.dumps(cases.switching()) + "\n")
    import fcntl
    import struct
    import termios

    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    proc = subprocess.run([sys.executable, "-m", "service.cli", "batch", str(inp), "-o",
                           str(tmp_path / "out.jsonl"), "--workers", "1"], cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=slave, timeout=120)
    os.close(slave)
    seen = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        seen += chunk
    os.close(master)
    assert proc.returncode == 0
    assert b"100%" in seen and b"1/1" in seen, seen[-500:]


def test_serve_binds_loopback() -> None:
    import time

    import httpx

    from tests.service_fixtures import free_port

    port = free_port()
    env = {**__import__("os").environ, "PHASEPLAN_DB_PATH": str(ROOT / ".pytest_serve.sqlite3")}
    proc = subprocess.Popen([sys.executable, "-m", "service.cli", "serve", "--port", str(port)],
                            cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                r = httpx.get(f"http://127.0.0.1:{port}/health", timeout=1)
                break
            except httpx.HTTPError:
                time.sleep(0.1)
        assert r.json() == {"status": "ok"}
    finally:
        proc.terminate()
        proc.wait(20)
        for suffix in ("", "-wal", "-shm"):
            (ROOT / f".pytest_serve.sqlite3{suffix}").unlink(missing_ok=True)


@pytest.mark.parametrize(("argv", "env", "expected"), [
    (["opcount", "--locked", "4,x"], {}, "invalid_request: --locked"),
    (["opcount", "--locked", "9"], {}, "invalid_request: locked joints must be in 0..5"),
    (["serve"], {"PHASEPLAN_JOB_WORKERS": "0"}, "invalid_setting: PHASEPLAN_JOB_WORKERS='0'"),
    (["serve"], {"PHASEPLAN_PORT": "http"}, "invalid_setting: PHASEPLAN_PORT='http'"),
])
def test_bad_flags_and_settings_are_one_line_usage_errors(
        argv: list[str], env: dict[str, str], expected: str, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from service import cli

    for key, value in env.items():
        monkeypatch.setenv(key, value)
    monkeypatch.setattr("uvicorn.run", lambda *a, **k: pytest.fail("the server started"))
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and err.startswith(f"phaseplan: {expected}"), err
