"""Fixtures that start the REAL service: uvicorn in a subprocess on a free
loopback port, its own SQLite file, stopped (SIGTERM) at the end. Import the
fixtures you need into a test module: ``from tests.service_fixtures import server``.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

ROOT = Path(__file__).resolve().parents[1]
CLIENT_DIR = ROOT / "openapi" / "client"
if str(CLIENT_DIR) not in sys.path:  # the generated client, also when not installed
    sys.path.insert(0, str(CLIENT_DIR))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Server:
    """A uvicorn subprocess serving ``service.app:app``."""

    def __init__(self, db: Path, **env: str) -> None:
        self.db, self.env, self.port = db, env, free_port()
        self.proc: subprocess.Popen[bytes] | None = None
        self.log = db.with_suffix(".log")

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self, timeout: float = 60.0) -> None:
        env = {**os.environ, "PHASEPLAN_DB_PATH": str(self.db), **self.env}
        # the metrics folder of an app made in this process is not this server's
        env.pop("PROMETHEUS_MULTIPROC_DIR", None)
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "uvicorn", "service.app:app", "--host", "127.0.0.1",
             "--port", str(self.port), "--log-level", "warning"],
            cwd=ROOT, env=env, stdout=self.log.open("ab"), stderr=subprocess.STDOUT)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited: {self.log.read_text()[-2000:]}")
            try:
                if httpx.get(self.url + "/health", timeout=1.0).status_code == 200:
                    return
            except httpx.HTTPError:
                time.sleep(0.1)
        raise RuntimeError("server did not come up")

    def wait_ready(self, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        headers = {"Authorization": f"Bearer {self.env['PHASEPLAN_API_KEY']}"} \
            if "PHASEPLAN_API_KEY" in self.env else {}
        while time.monotonic() < deadline:
            r = httpx.get(self.url + "/ready", headers=headers, timeout=2.0)
            # ready to plan, and (as the tests' jobs expect) the job workers started
            if r.status_code == 200 and r.json().get("job_workers") != "starting":
                return
            time.sleep(0.1)
        raise RuntimeError("server not ready")

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        self.proc = None

    def restart(self) -> None:
        self.stop()
        self.start()


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    srv = Server(tmp_path_factory.mktemp("srv") / "phaseplan.sqlite3")
    srv.start()
    try:
        yield srv
    finally:
        srv.stop()


@pytest.fixture(scope="module")
def client(server: Server):  # type: ignore[no-untyped-def]
    from phaseplan_client import Client

    with Client(base_url=server.url, timeout=httpx.Timeout(60.0),
                raise_on_unexpected_status=True) as c:
        yield c
