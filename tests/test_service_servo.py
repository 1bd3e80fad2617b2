"""The servo's routes in-process: stored typical trajectories (POST /plans with
``options.typical``, POST/GET /plans/{id}/typical) and the exported kernel
(GET /robots/{name}/kernel.c|h). Terms checked against Pinocchio at the knots
(states from the plan's own segments, integrated here)."""

from __future__ import annotations

import warnings
from collections.abc import Iterator

import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from dynamics import kernel, oracle, robots, typical
from service.app import create_app
from service.settings import Settings

REQUEST = {"robot": "puma560",
           "waypoints": [{"q": [0.0, 0.8, -1.6, 0.0, 0.6, 0.0]},
                         {"q": [1.0, 0.4, -1.2, 0.5, 0.2, 1.0]}]}


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("servo-api") / "db.sqlite3"
    with TestClient(create_app(Settings(db_path=db, start_workers=False))) as c:
        yield c


def _state(segments: list[dict], t: float) -> tuple[np.ndarray, np.ndarray]:
    """(q, q̇) of the plan at time t: exact constant-acceleration integration."""
    seg = [s for s in segments if s["t"] <= t + 1e-12][-1]
    tau = t - seg["t"]
    q0, v0, a = (np.array(seg[k]) for k in ("q", "qd", "qdd"))
    return q0 + v0 * tau + 0.5 * a * tau * tau, v0 + a * tau


def test_plan_stored_as_typical(api: TestClient) -> None:
    r = api.post("/plans", json={**REQUEST, "options": {"typical": True}})
    assert r.status_code == 201, r.text
    pid = r.json()["id"]
    assert r.headers["link"] == f'</plans/{pid}/typical>; rel="typical"'
    body = api.get(f"/plans/{pid}/typical").json()
    segments = r.json()["plans"]["switching"]["segments"]
    arm, n = robots.get("puma560"), 6
    pin = oracle.for_arm(arm)
    assert body["knots"] == len(body["times"]) == len(typical.knot_times(0.9))
    assert body["spacing"] == typical.SPACING and body["arm_hash"] == arm.content_hash
    assert np.shape(body["inertia_dq"]) == (body["knots"], n, n, n)
    for k in (0, body["knots"] // 2, body["knots"] - 1):
        q, qd = _state(segments, body["times"][k])
        if k == body["knots"] - 1:
            qd = np.zeros(n)  # the end at rest
        np.testing.assert_allclose(body["q"][k], q, atol=1e-12)
        np.testing.assert_allclose(body["inertia"][k], pin.crba(q), atol=1e-9)
        np.testing.assert_allclose(body["bias"][k], pin.nle(q, qd), atol=1e-9)
    plain = api.post("/plans", json=REQUEST)
    assert "link" not in plain.headers
    assert api.get(f"/plans/{plain.json()['id']}/typical").status_code == 404


def test_store_typical_of_a_stored_plan(api: TestClient) -> None:
    pid = api.post("/plans", json=REQUEST).json()["id"]
    r = api.post(f"/plans/{pid}/typical", params={"spacing": 0.1})
    assert r.status_code == 201, r.text
    assert r.headers["location"] == f"/plans/{pid}/typical"
    summary = r.json()
    assert summary["knots"] == 10 and summary["method"] == "switching"  # 0.9 s / 0.1 s + 1
    assert api.get(f"/plans/{pid}/typical").json()["knots"] == 10
    bad = api.post(f"/plans/{pid}/typical", params={"spacing": 0})
    assert bad.status_code == 422 and bad.json()["errors"][0]["parameter"] == "spacing"
    tiny = api.post(f"/plans/{pid}/typical", params={"spacing": 1e-4})
    assert tiny.status_code == 422 and tiny.json()["code"] == "invalid_request"
    missing = api.post(f"/plans/{pid}/typical", params={"method": "optimal"})
    assert missing.status_code == 422 and missing.json()["code"] == "invalid_request"
    assert api.post("/plans/nope/typical").json()["code"] == "not_found"


@pytest.mark.parametrize("fmt", kernel.FORMATS)
def test_kernel_routes_serve_the_generated_source(api: TestClient, fmt: str) -> None:
    arm = robots.get("stanford")
    r = api.get("/robots/stanford/kernel.c", params={"format": fmt})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/x-c")
    assert r.text == kernel.source(arm, fmt)
    h = api.get("/robots/stanford/kernel.h", params={"format": fmt})
    assert f"#define PHASEPLAN_FORMAT \"{fmt}\"" in h.text


def test_kernel_route_errors(api: TestClient) -> None:
    bad = api.get("/robots/puma560/kernel.c", params={"format": "float16"})
    assert bad.status_code == 422 and bad.json()["code"] == "validation_error"
    assert bad.json()["errors"][0]["parameter"] == "format"
    unknown = api.get("/robots/nobody/kernel.c")
    assert unknown.status_code == 404 and unknown.json()["code"] == "unknown_robot"
