"""Every request body of the spec carries examples, and each one, posted as it
stands to a fresh service, gets a 2xx answer (Swagger UI's "Try it out" sends
them)."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from typing import Any

import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from service import docs, openapi_export
from service.app import create_app
from service.settings import Settings

SPEC = openapi_export.spec()
BODIES = [(method, path, name, ex["value"])
          for path, item in SPEC["paths"].items() for method, op in item.items()
          if "requestBody" in op
          for name, ex in op["requestBody"]["content"]["application/json"].get(
              "examples", {}).items()]


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("examples") / "db.sqlite3"
    with TestClient(create_app(Settings(db_path=db, start_workers=False))) as c:
        yield c


def test_every_request_body_has_examples() -> None:
    for path, item in SPEC["paths"].items():
        for method, op in item.items():
            if "requestBody" in op:
                media = op["requestBody"]["content"]["application/json"]
                assert media.get("examples"), (method, path)
    assert {(m, p) for m, p, _, _ in BODIES} >= {("post", "/plans"), ("post", "/robots")}
    plans = {n for m, p, n, _ in BODIES if (m, p) == ("post", "/plans")}
    assert {"joint", "free", "hand", "torque_limits"} <= plans
    robot_kinds = {next(k for k in ("dh", "urdf") if k in v)
                   for m, p, _, v in BODIES if (m, p) == ("post", "/robots")}
    assert robot_kinds == {"dh", "urdf"}


def test_the_3_0_spec_keeps_the_examples() -> None:
    spec = docs.openapi_30(SPEC)
    media = spec["paths"]["/plans"]["post"]["requestBody"]["content"]["application/json"]
    assert media["examples"]["free"]["value"]["waypoints"][1]["q"][1] is None


@pytest.mark.parametrize(("method", "path", "name", "value"), BODIES,
                         ids=[f"{m} {p} {n}" for m, p, n, _ in BODIES])
def test_each_example_is_accepted(api: TestClient, method: str, path: str, name: str,
                                  value: dict[str, Any]) -> None:
    url = path
    if "{name}" in path:  # PUT replaces a user robot: make one first
        api.post("/robots", json={"name": "to_replace", **value})
        url = path.replace("{name}", "to_replace")
    r = api.request(method.upper(), url, json=value)
    assert 200 <= r.status_code < 300, f"{method} {path} {name}: {r.status_code} {r.text}"
