"""The HTTP API in-process (FastAPI TestClient): answers checked against
independent computations (Pinocchio through dynamics.oracle, exact
constant-acceleration integration written here)."""

from __future__ import annotations

import itertools
import re
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from dynamics import oracle, robots
from service.app import create_app
from service.settings import Settings
from tests import service_cases as cases


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("api") / "db.sqlite3"
    app = create_app(Settings(db_path=db, start_workers=False))
    with TestClient(app) as c:
        yield c


def test_health_and_robots(api: TestClient) -> None:
    assert api.get("/health").json() == {"status": "ok"}
    listed = {r["name"]: r for r in api.get("/robots").json()}
    assert {"puma560", "stanford", "ur5", "panda"} <= set(listed)
    puma = robots.get("puma560")
    assert listed["puma560"]["dof"] == 6
    assert [j["max_velocity"] for j in listed["puma560"]["joints"]] == puma.max_velocity.tolist()
    assert listed["panda"]["dof"] == 7


@pytest.mark.parametrize("robot", ["puma560", "stanford", "ur5"])
def test_forward_matches_pinocchio(api: TestClient, robot: str) -> None:
    arm = robots.get(robot)
    rng = np.random.default_rng(7)
    q = rng.uniform(arm.min_position, arm.max_position) * 0.8
    r = api.post("/kinematics/forward", json={"robot": robot, "q": q.tolist(),
                                              "qd": [0.1] * arm.dof})
    assert r.status_code == 200, r.text
    t = oracle.for_arm(arm).hand_transform(q)
    np.testing.assert_allclose(r.json()["transform"], t, atol=1e-9, err_msg=f"q={q}")
    np.testing.assert_allclose(r.json()["hand"]["position"], t[:3, 3], atol=1e-9)
    assert len(r.json()["hand"]["velocity"]) == 3


def test_inverse_round_trip(api: TestClient) -> None:
    arm = robots.get("puma560")
    q = np.array([0.3, 0.5, -0.4, 0.2, 0.6, -0.3])
    hand = api.post("/kinematics/forward", json={"robot": "puma560", "q": q.tolist()}).json()
    r = api.post("/kinematics/inverse", json={"robot": "puma560", "hand": {
        "position": hand["hand"]["position"], "angles": hand["hand"]["angles"]},
        "near": q.tolist()})
    assert r.status_code == 200, r.text
    sols = np.array(r.json()["solutions"])
    target = oracle.for_arm(arm).hand_transform(q)
    for s in sols:
        np.testing.assert_allclose(oracle.for_arm(arm).hand_transform(s), target, atol=1e-6,
                                   err_msg=f"solution {s}")
    np.testing.assert_allclose(sols[0], q, atol=1e-6)  # nearest first


@pytest.mark.parametrize("method", ["recurrence", "lagrange", "pinocchio"])
def test_inverse_dynamics_matches_pinocchio(api: TestClient, method: str) -> None:
    arm = robots.get("puma560")
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.uniform(-1, 1, 6) for _ in range(3))
    r = api.post("/dynamics/inverse", json={"robot": "puma560", "q": q.tolist(),
                                            "qd": qd.tolist(), "qdd": qdd.tolist(),
                                            "method": method})
    assert r.status_code == 200, r.text
    np.testing.assert_allclose(r.json()["tau"], oracle.for_arm(arm).rnea(q, qd, qdd),
                               atol=1e-8, err_msg=f"q={q} qd={qd} qdd={qdd}")


def _integrate_check(segments: list[dict]) -> None:
    for a, b in itertools.pairwise(segments):
        tau = a["duration"]
        q = np.array(a["q"]) + np.array(a["qd"]) * tau + 0.5 * np.array(a["qdd"]) * tau**2
        qd = np.array(a["qd"]) + np.array(a["qdd"]) * tau
        assert b["t"] == pytest.approx(a["t"] + tau, abs=1e-12)
        np.testing.assert_allclose(b["q"], q, atol=1e-9)
        np.testing.assert_allclose(b["qd"], qd, atol=1e-9)


def test_switching_plan_is_synchronous_and_consistent(api: TestClient) -> None:
    req = cases.switching()
    r = api.post("/plans", json=req)
    assert r.status_code == 201, r.text
    body = r.json()
    assert r.headers["location"] == f"/plans/{body['id']}"
    plan = body["plans"]["switching"]
    assert plan["status"] == "ok", plan
    segs = plan["segments"]
    _integrate_check(segs)
    last = segs[-1]
    tau = last["duration"]
    end = np.array(last["q"]) + np.array(last["qd"]) * tau + 0.5 * np.array(last["qdd"]) * tau**2
    np.testing.assert_allclose(end, cases.Q2, atol=1e-9)
    lim = robots.get("puma560")
    qdd = np.array([s["qdd"] for s in segs])
    assert np.all(np.abs(qdd) <= lim.max_acceleration * (1 + 1e-9))
    assert plan["duration"] == pytest.approx(plan["waypoint_times"][-1])
    assert api.get(f"/plans/{body['id']}").json() == body


@pytest.mark.parametrize("case", ["switching", "dynamics", "five", "torque", "limits"])
def test_sync_answer_is_the_validated_model_bytes(api: TestClient, case: str) -> None:
    """POST /plans sends the plan dict's JSON without validating it again: the bytes
    must be exactly what ``response_model=PlanResponse`` would send (validate the
    answer, dump it again), and GET /plans/{id} (validated) must agree."""
    from pydantic import TypeAdapter

    from service.schemas import PlanResponse

    req = {"switching": cases.switching(), "dynamics": cases.switching(dynamics=True),
           "five": cases.five_waypoints(),
           "torque": cases.switching(torque_limits=True, dynamics=True),
           "limits": {**cases.switching(),
                      "limits": {"max_position": [0.9, 0.9, 0.785, 0.9, 0.9, 0.9]}}}[case]
    r = api.post("/plans", json=req)
    assert r.status_code == 201, r.text
    model = TypeAdapter(PlanResponse)
    assert r.content == model.dump_json(model.validate_json(r.content)), case
    assert api.get(f"/plans/{r.json()['id']}").content == r.content, case


def test_trajectory_samples_match_segments(api: TestClient) -> None:
    body = api.post("/plans", json=cases.switching()).json()
    r = api.get(f"/plans/{body['id']}/trajectory", params={"dt": 0.05})
    assert r.status_code == 200, r.text
    pts = r.json()["points"]
    segs = body["plans"]["switching"]["segments"]
    starts = np.array([s["t"] for s in segs])
    for p in pts[:-1]:
        t = p["time_from_start"]
        k = int(np.searchsorted(starts, t, side="right") - 1)
        s, tau = segs[k], t - segs[k]["t"]
        q = np.array(s["q"]) + np.array(s["qd"]) * tau + 0.5 * np.array(s["qdd"]) * tau**2
        np.testing.assert_allclose(p["positions"], q, atol=1e-9, err_msg=f"t={t}")
    assert pts[-1]["time_from_start"] == pytest.approx(body["plans"]["switching"]["duration"])
    np.testing.assert_allclose(pts[-1]["positions"], cases.Q2, atol=1e-9)


def test_dynamics_terms_match_pinocchio(api: TestClient) -> None:
    body = api.post("/plans", json=cases.switching(dynamics=True)).json()
    arm = robots.get("puma560")
    orc = oracle.for_arm(arm)
    plan = body["plans"]["switching"]
    for s in plan["segments"]:
        q, qd = np.array(s["q"]), np.array(s["qd"])
        np.testing.assert_allclose(s["dynamics"]["D"], orc.crba(q), atol=1e-8)
        np.testing.assert_allclose(s["dynamics"]["E"], orc.nle(q, qd), atol=1e-8)
        tau = orc.rnea(q, qd, np.array(s["qdd"]))
        assert np.all(np.abs(tau) <= np.array(plan["torque"]["peak"]) + 1e-9)
    np.testing.assert_allclose(plan["torque"]["max_effort"], arm.max_effort)


def test_plots_and_view(api: TestClient) -> None:
    pid = api.post("/plans", json=cases.switching(dynamics=True)).json()["id"]
    png = api.get(f"/plans/{pid}/plot.png")
    assert png.status_code == 200 and png.content[:8] == b"\x89PNG\r\n\x1a\n"
    svg = api.get(f"/plans/{pid}/plot.svg", params={"kind": "phase"})
    assert svg.status_code == 200 and b"<svg" in svg.content
    page = api.get(f"/plans/{pid}/view")
    assert page.status_code == 200 and "<svg" in page.text and "id='comparison'" in page.text
    assert not re.search(r"(src|href)=[\"']?(https?:)?//", page.text)  # self-contained


def test_user_robot_from_dh(api: TestClient) -> None:
    rows = [{"a": 0.5, "mass": 1.0, "com": [-0.25, 0, 0], "inertia": [0.01, 0.02, 0.02]},
            {"a": 0.4, "mass": 0.5, "com": [-0.2, 0, 0], "inertia": [0.01, 0.01, 0.01]}]
    r = api.post("/robots", json={"name": "two_link", "dh": {"rows": rows}})
    assert r.status_code == 201, r.text
    assert r.json()["dof"] == 2
    fk = api.post("/kinematics/forward", json={"robot": "two_link", "q": [0.0, np.pi / 2]})
    np.testing.assert_allclose(fk.json()["hand"]["position"], [0.5, 0.4, 0.0], atol=1e-12)
    plan = api.post("/plans", json={"robot": "two_link",
                                    "waypoints": [{"q": [0, 0]}, {"q": [0.5, -0.5]}]})
    assert plan.status_code == 201 and plan.json()["plans"]["switching"]["status"] == "ok"


def test_user_robot_stored_by_another_process(api: TestClient) -> None:
    """A robot stored by another service process is in the shared database only
    (written here through a second Store on the same file, this process's cache
    emptied): every route must still answer it."""
    from dynamics.robots import user
    from service import userarms
    from service.store import Store

    rows = [{"a": 0.3, "mass": 1.0, "com": [-0.15, 0, 0], "inertia": [0.01, 0.02, 0.02]},
            {"a": 0.2, "mass": 0.5, "com": [-0.1, 0, 0], "inertia": [0.01, 0.01, 0.01]}]
    mine = user.arm_from_dh_table("elsewhere", rows)
    other = Store(api.app.state.settings.db_path)  # type: ignore[attr-defined]
    definition = {"name": "elsewhere", "dh": {"rows": rows}}
    assert other.add_robot("elsewhere", definition, mine.content_hash) is None
    userarms.clear_cache()
    assert "elsewhere" in {r["name"] for r in api.get("/robots").json()}
    userarms.clear_cache()
    fk = api.post("/kinematics/forward", json={"robot": "elsewhere", "q": [0.0, np.pi / 2]})
    assert fk.status_code == 200, fk.text
    np.testing.assert_allclose(fk.json()["hand"]["position"], [0.3, 0.2, 0.0], atol=1e-12)
    userarms.clear_cache()
    q = [0.4, -0.3]
    tau = api.post("/dynamics/inverse", json={"robot": "elsewhere", "q": q, "qd": [0, 0],
                                              "qdd": [0, 0]})
    assert tau.status_code == 200, tau.text
    ref = oracle.for_arm(mine).rnea(np.array(q), np.zeros(2), np.zeros(2))
    np.testing.assert_allclose(tau.json()["tau"], ref, atol=1e-9)
    userarms.clear_cache()
    assert api.get("/dynamics/opcount", params={"robot": "elsewhere"}).status_code == 200
    assert api.post("/kinematics/forward",
                    json={"robot": "nowhere", "q": [0.0]}).json()["code"] == "unknown_robot"


@pytest.mark.parametrize(("path", "extra", "pointer", "code"), [
    ("/dynamics/inverse", {"qd": [1e200] * 6}, "/qd/0", "validation_error"),  # magnitude
    ("/dynamics/inverse", {"payload": {"mass": 1.0, "inertia": [1.0, 0.0, 0.0]}},
     "/payload/inertia", "invalid_model"),
    ("/plans", {"payload": {"mass": 1.0, "inertia": [-1.0, 1.0, 1.0]}},
     "/options/payload/inertia", "invalid_model"),
])
def test_overflow_and_bad_payload_name_the_request_field(api: TestClient, path: str,
                                                         extra: dict[str, object],
                                                         pointer: str, code: str) -> None:
    if path == "/plans":
        body: dict[str, object] = {**cases.switching(), "options": extra}
    else:
        body = {"robot": "puma560", "q": [0.0] * 6, "qd": [0.0] * 6, "qdd": [0.0] * 6, **extra}
    r = api.post(path, json=body)
    assert r.status_code == 422, r.text
    assert r.json()["code"] == code and r.json()["errors"][0]["pointer"] == pointer, r.text


def test_metrics_and_opcount(api: TestClient) -> None:
    api.post("/plans", json=cases.switching())
    text = api.get("/metrics").text
    assert 'phaseplan_solves_total{method="switching",status="ok"}' in text
    buckets = [line for line in text.splitlines()
               if line.startswith("phaseplan_http_request_duration_seconds_bucket{")
               and 'method="POST"' in line and 'route="/plans"' in line]
    assert any('le="600.0"' in line for line in buckets), buckets  # labels in any order
    oc = api.get("/dynamics/opcount", params={"robot": "puma560"})
    assert oc.status_code == 200 and {"recurrence", "lagrange"} <= set(oc.json())


def test_api_key(tmp_path: object) -> None:
    from pathlib import Path

    app = create_app(Settings(db_path=Path(str(tmp_path)) / "k.sqlite3", api_key="s3cret",
                              start_workers=False))
    with TestClient(app) as c:
        assert c.get("/health").status_code == 200
        r = c.get("/robots")
        assert r.status_code == 401 and r.json()["code"] == "unauthorized"
        assert r.headers["content-type"] == "application/problem+json"
        assert c.get("/robots", headers={"Authorization": "Bearer wrong"}).status_code == 401
        assert c.get("/robots", headers={"Authorization": "Bearer s3cret"}).status_code == 200


def test_docs_offline(api: TestClient) -> None:
    page = api.get("/docs").text
    assert "/static/swagger/swagger-ui-bundle.js" in page and "cdn" not in page
    assert api.get("/static/swagger/swagger-ui-bundle.js").status_code == 200
    assert "/plans" in api.get("/redoc").text


def test_user_robot_from_urdf_matches_pinocchio(api: TestClient) -> None:
    from dynamics.robots import urdf

    text = (urdf.robots_dir() / urdf.UR5_URDF).read_text()
    r = api.post("/robots", json={"name": "my_ur5", "urdf": text})
    assert r.status_code == 201, r.text[:500]
    assert r.json()["dof"] == 6 and r.json()["source"] == "urdf"
    q = [0.1, -0.5, 0.4, 0.2, -0.3, 0.6]
    fk = api.post("/kinematics/forward", json={"robot": "my_ur5", "q": q}).json()
    mine = urdf.arm_from_urdf_string("my_ur5", text)
    np.testing.assert_allclose(fk["transform"], oracle.for_arm(mine).hand_transform(np.array(q)),
                               atol=1e-9)


def test_hand_waypoint_is_reached(api: TestClient) -> None:
    arm = robots.get("puma560")
    orc = oracle.for_arm(arm)
    qh = np.array([0.4, 0.3, -0.5, 0.2, 0.4, 0.1])
    t = orc.hand_transform(qh)
    from dynamics.kinematics import rpy_from_rotation

    hand = {"position": t[:3, 3].tolist(), "angles": rpy_from_rotation(t[:3, :3]).tolist()}
    req = {"robot": "puma560", "waypoints": [{"q": cases.Q0}, {"hand": hand}, {"q": cases.Q2}]}
    body = api.post("/plans", json=req)
    assert body.status_code == 201, body.text
    plan = body.json()["plans"]["switching"]
    tw = plan["waypoint_times"][1]
    seg = next(s for s in plan["segments"] if abs(s["t"] - tw) < 1e-12)
    np.testing.assert_allclose(orc.hand_transform(np.array(seg["q"])), t, atol=1e-6,
                               err_msg=f"hand waypoint {hand}")


def test_store_threads_share_one_file(tmp_path: Path) -> None:
    """Each thread keeps its own connection; every commit is visible to a fresh
    connection (another Store, as another uvicorn process would have), NaN and
    infinity survive the JSON text, and robot(name) finds only stored names."""
    import sqlite3
    import threading

    from service.store import Store

    path = tmp_path / "s.sqlite3"
    store = Store(path)
    doc = {"x": [1.5, float("inf")], "nested": {"k": "v"}, "nan": float("nan")}
    errors: list[str] = []

    def work(k: int) -> None:
        try:
            for i in range(20):
                store.save_plan(f"p{k}-{i}", "puma560", {"k": k}, {**doc, "i": i})
                got = store.get_plan(f"p{k}-{i}")
                if got is None or got["i"] != i or got["x"][1] != float("inf"):
                    errors.append(f"thread {k} plan {i}: {got}")
        except sqlite3.Error as exc:
            errors.append(f"thread {k}: {exc}")

    threads = [threading.Thread(target=work, args=(k,)) for k in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    other = Store(path)
    got = other.get_plan("p5-19")
    assert got is not None and got["nested"] == {"k": "v"} and np.isnan(got["nan"])
    with sqlite3.connect(path) as db:
        assert db.execute("SELECT COUNT(*) FROM plans").fetchone()[0] == 120
    assert other.robot("arm1") is None
    assert store.add_robot("arm1", {"name": "arm1", "dh": {"rows": []}}, "h1") is None
    stored = other.robot("arm1")
    assert stored is not None and stored["definition"] == {"name": "arm1", "dh": {"rows": []}}
    assert stored["content_hash"] == "h1"
    assert other.ping()


def test_sync_slots_full_answers_busy_then_201(tmp_path: Path) -> None:
    """With every sync slot taken a switching plan waits sync_wait s, then 503 busy +
    Retry-After; once a slot is free the same request is solved (201, Location)."""
    app = create_app(Settings(db_path=tmp_path / "db.sqlite3", start_workers=False,
                              sync_solves=1, sync_wait=0.05))
    with TestClient(app) as c:
        slots = app.state.sync_slots
        assert slots.acquire(timeout=1)
        try:
            r = c.post("/plans", json=cases.switching())
            assert r.status_code == 503, r.text
            assert r.json()["code"] == "busy" and r.headers["retry-after"] == "1"
            assert r.headers["content-type"].startswith("application/problem+json")
        finally:
            slots.release()
        r = c.post("/plans", json=cases.switching())
        assert r.status_code == 201, r.text
        assert r.headers["location"] == f"/plans/{r.json()['id']}"
        assert r.headers["content-type"] == "application/json"
        assert c.get(r.headers["location"]).json() == r.json()


def test_not_ready_answers_its_documented_body(tmp_path: Path) -> None:
    """/ready's 503 (kernels still loading) is the Ready document as application/json,
    and the spec says so (every other error response is problem+json)."""
    app = create_app(Settings(db_path=tmp_path / "db.sqlite3", start_workers=False))
    with TestClient(app) as c:
        app.state.warm.wait(120)
        assert c.get("/ready").status_code == 200
        app.state.warm.clear()
        r = c.get("/ready")
        assert r.status_code == 503 and r.headers["content-type"] == "application/json"
        assert r.json()["status"] == "starting" and r.headers["retry-after"] == "1"
        spec = c.get("/openapi.json").json()
        doc = spec["paths"]["/ready"]["get"]["responses"]["503"]["content"]
        assert doc == {"application/json": {"schema": {"$ref": "#/components/schemas/Ready"}}}
        ready_fields = set(spec["components"]["schemas"]["Ready"]["properties"])
        assert set(r.json()) == ready_fields
        errors = [resp for item in spec["paths"].values() for op in item.values()
                  for code, resp in op["responses"].items() if code[0] in "45"]
        assert sum("application/problem+json" in e["content"] for e in errors) == len(errors) - 1
