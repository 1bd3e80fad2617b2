"""/metrics with two uvicorn processes: the same totals whichever process answers
(prometheus-client multiprocess mode), latency histograms per route and per
planning method, the job queue and workers by state."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from tests import service_cases as cases
from tests.service_fixtures import ROOT, free_port


def _value(text: str, name: str, **labels: str) -> float:
    """The sample ``name{labels}`` of an exposition text (0 if absent)."""
    want = ",".join(f'{k}="{v}"' for k, v in sorted(labels.items()))
    for line in text.splitlines():
        m = re.match(r"^([a-z_]+)(?:\{(.*)\})? (\S+)$", line)
        if m and m.group(1) == name:
            got = ",".join(sorted((m.group(2) or "").split(","))) if m.group(2) else ""
            if got == want:
                return float(m.group(3))
    return 0.0


@pytest.mark.integration
def test_totals_do_not_depend_on_the_process(tmp_path: Path) -> None:
    port = free_port()
    env = {**os.environ, "PHASEPLAN_DB_PATH": str(tmp_path / "db.sqlite3"),
           "PHASEPLAN_JOB_WORKERS": "1", "PHASEPLAN_WORKERS": "2"}
    env.pop("PROMETHEUS_MULTIPROC_DIR", None)
    log = (tmp_path / "serve.log").open("w")
    proc = subprocess.Popen([sys.executable, "-m", "service.cli", "serve", "--port", str(port)],
                            cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:  # both processes ready
            try:
                r = httpx.get(url + "/ready", timeout=2)
                if r.status_code == 200:
                    text = httpx.get(url + "/metrics", timeout=5).text
                    if _value(text, "phaseplan_processes") == 2:
                        break
            except httpx.HTTPError:
                pass
            time.sleep(0.2)
        else:
            raise AssertionError((tmp_path / "serve.log").read_text()[-3000:])
        for _ in range(12):  # a new connection each: spread over the processes
            assert httpx.get(url + "/robots", timeout=10).status_code == 200
        for _ in range(3):
            assert httpx.post(url + "/plans", json=cases.switching(), timeout=30) \
                .status_code == 201
        scrapes = [httpx.get(url + "/metrics", timeout=10).text for _ in range(8)]
        for text in scrapes:
            labels = {"method": "GET", "route": "/robots", "status": "200"}
            assert _value(text, "phaseplan_http_requests_total", **labels) == 12, text[:3000]
            assert _value(text, "phaseplan_http_request_duration_seconds_count",
                          method="POST", route="/plans") == 3
            assert _value(text, "phaseplan_solves_total", method="switching",
                          status="ok") == 3
            assert _value(text, "phaseplan_solve_duration_seconds_bucket", method="switching",
                          le="+Inf") == 3
            assert _value(text, "phaseplan_processes") == 2
            assert _value(text, "phaseplan_job_workers_alive") == 2
            assert _value(text, "phaseplan_jobs_queued") == 0
            states = {s: _value(text, "phaseplan_job_workers", state=s)
                      for s in ("ready", "busy", "starting", "dead")}
            assert sum(states.values()) == 2 and states["dead"] == 0, states
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(30)
        log.close()
