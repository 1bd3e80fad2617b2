"""Issue 17 finding 10 (and 4's effect on others): short switching requests are never
starved by large ones. Two lanes of sync slots by estimated cost (service/lanes.py):
with every slot of one lane taken, requests of the other lane are still answered."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from dynamics import robots
from planners.request import build
from planners.switching.freevia import PLAN_SCHEDULE
from service import lanes
from service.app import create_app
from service.settings import Settings
from tests import service_cases as cases


def _large(n: int = 200, seed: int = 4) -> dict[str, Any]:
    arm = robots.get("puma560")
    rng = np.random.default_rng(seed)
    mid = 0.5 * (arm.min_position + arm.max_position)
    half = 0.3 * (arm.max_position - arm.min_position)
    return {"robot": "puma560", "methods": ["switching"],
            "waypoints": [{"q": (mid + rng.uniform(-half, half)).tolist()} for _ in range(n)]}


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("lanes") / "db.sqlite3"
    settings = Settings(db_path=db, start_workers=False, sync_wait=0.0)
    with TestClient(create_app(settings)) as c:
        yield c


def test_estimate_sorts_the_shapes() -> None:
    arm = robots.get("puma560")
    small = build(arm, cases.five_waypoints()["waypoints"], {})
    large = build(arm, _large()["waypoints"], {})
    torque = build(arm, _large(20)["waypoints"], {}, torque_limits=True)
    settings = Settings(start_workers=False)
    lane = lanes.Lanes(settings)
    assert lane.lane(small) == "small" and lane.lane(large) == "large"
    assert lanes.estimate(torque) == pytest.approx(
        lanes.TORQUE_FACTOR * lanes.estimate(build(arm, _large(20)["waypoints"], {})))
    assert lanes.estimate(small) < settings.sync_large_cost < lanes.estimate(large)
    assert len(lanes.PER_WAYPOINT) == len(PLAN_SCHEDULE)  # one cost per schedule row


def test_small_plans_are_answered_while_the_large_lane_is_full(api: TestClient) -> None:
    """The issue: two clients sending 200-waypoint plans made every small request wait
    5.7 s and get 503. With the large lane full, small plans still get their slot."""
    state = api.app.state  # type: ignore[attr-defined]
    held = [state.lanes.large.acquire(timeout=1) for _ in range(state.settings.sync_large_solves)]
    try:
        for _ in range(5):
            r = api.post("/plans", json=cases.five_waypoints())
            assert r.status_code == 201, r.text[:300]
        r = api.post("/plans", json=_large())
        assert r.status_code == 503 and r.json()["values"]["lane"] == "large"
    finally:
        for h in held:
            if h:
                state.lanes.large.release()


def test_large_plans_have_their_own_lane(api: TestClient) -> None:
    state = api.app.state  # type: ignore[attr-defined]
    held = [state.lanes.small.acquire(timeout=1) for _ in range(state.settings.sync_solves)]
    try:
        r = api.post("/plans", json=_large())
        assert r.status_code == 201, r.text[:300]
        assert r.json()["plans"]["switching"]["status"] == "ok"
        r = api.post("/plans", json=cases.five_waypoints())
        assert r.status_code == 503 and r.json()["values"]["lane"] == "small"
    finally:
        for h in held:
            if h:
                state.lanes.small.release()


def test_slots_are_granted_first_come_first_served() -> None:
    """Requests waiting for a slot get it in arrival order (the tail of the latency
    distribution is then the queue's length, not luck)."""
    import threading
    import time

    slots = lanes.FifoSlots(1)
    assert slots.acquire(timeout=1)
    order: list[int] = []
    started: list[threading.Thread] = []

    def wait_turn(i: int) -> None:
        assert slots.acquire(timeout=30)
        order.append(i)
        slots.release()

    for i in range(6):
        t = threading.Thread(target=wait_turn, args=(i,))
        t.start()
        started.append(t)
        while len(slots._queue) < i + 1:  # the thread is in line before the next starts
            time.sleep(0.001)
    slots.release()
    for t in started:
        t.join(30)
    assert order == list(range(6))
    assert not slots.acquire(timeout=0.0) or slots.release() is None  # free again
    assert slots._free == 1 and not slots._queue


def test_a_waiter_that_gives_up_leaves_the_line() -> None:
    slots = lanes.FifoSlots(1)
    assert slots.acquire()
    assert not slots.acquire(timeout=0.01)  # timed out: out of the queue
    assert not slots._queue
    slots.release()
    assert slots.acquire(timeout=0.0)


def test_heavy_kinematics_and_dynamics_use_the_large_lane(api: TestClient) -> None:
    """Numeric IK, the Lagrange form and operation counts (up to ~0.3 s of CPU per
    request at 12 joints) take a large-lane slot: repeating them cannot take the
    short plans' slots, and with the large lane full they are 503 busy while short
    plans, forward kinematics and the recurrence still answer."""
    state = api.app.state  # type: ignore[attr-defined]
    q = [0.0, 0.8, -1.6, 0.0, 0.6, 0.0]
    ik = {"robot": "panda", "hand": {"position": [0.5, 0.1, 0.5], "angles": [3.1, 0, 0]}}
    lagrange = {"robot": "puma560", "q": q, "qd": q, "qdd": q, "method": "lagrange"}
    held = [state.lanes.large.acquire(timeout=1) for _ in range(state.settings.sync_large_solves)]
    try:
        for path, body in (("/kinematics/inverse", ik), ("/dynamics/inverse", lagrange)):
            r = api.post(path, json=body)
            assert r.status_code == 503 and r.json()["code"] == "busy", (path, r.text[:200])
        assert api.get("/dynamics/opcount", params={"robot": "ur5"}).status_code == 503
        assert api.post("/plans", json=cases.five_waypoints()).status_code == 201
        assert api.post("/kinematics/forward", json={"robot": "puma560", "q": q}
                        ).status_code == 200
        assert api.post("/dynamics/inverse", json={**lagrange, "method": "recurrence"}
                        ).status_code == 200
    finally:
        for h in held:
            if h:
                state.lanes.large.release()
    assert api.post("/dynamics/inverse", json=lagrange).status_code == 200
    assert api.get("/dynamics/opcount", params={"robot": "ur5"}).status_code == 200
