"""Bad robot uploads over HTTP: each is a 4xx problem+json naming the field and
the limit, and nothing is stored (the name stays unknown, the list unchanged)."""

from __future__ import annotations

import json
import warnings
from collections.abc import Iterator
from typing import Any

import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from service.app import create_app
from service.robot_schemas import MAX_URDF_CHARS
from service.schemas import MAX_DOF
from service.settings import Settings


def arm(n: int = 2, limit: str = 'lower="-1" upper="1" velocity="2" effort="10"',
        extra: str = "", kind: str = "revolute") -> str:
    """A serial URDF chain of ``n`` joints j1..jn, links l0..ln, a fixed tip."""
    parts = ['<link name="l0"/>']
    for k in range(1, n + 1):
        parts.append(f'<link name="l{k}"><inertial><mass value="1"/><inertia ixx="0.01" '
                     'ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>'
                     f'<joint name="j{k}" type="{kind}"><parent link="l{k - 1}"/>'
                     f'<child link="l{k}"/><origin xyz="0 0 0.1"/><limit {limit}/></joint>')
    parts.append(f'<link name="tip"/><joint name="tipj" type="fixed"><parent link="l{n}"/>'
                 '<child link="tip"/></joint>')
    return '<robot name="r">' + "".join(parts) + extra + "</robot>"


BOMB = ('<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol">'
        '<!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">'
        '<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">]>'
        '<robot name="r"><link name="&lol3;"/></robot>')
EXTERNAL = ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY e SYSTEM "file:///etc/passwd">]>'
            '<robot name="r"><link name="a">&e;</link></robot>')
LOOP = arm().replace('<link name="tip"/>', '<link name="tip"/><joint name="back" '
                     'type="fixed"><parent link="tip"/><child link="l1"/></joint>')


def lim(text: str) -> str:
    return arm(limit=text)


# name -> (extra body fields, status, code, pointer, words in the detail)
CASES: dict[str, tuple[dict[str, Any], int, str, str, str]] = {
    "unknown_tool_link": ({"tool_link": "nope"}, 422, "invalid_model", "/tool_link", "nope"),
    "unknown_base_link": ({"base_link": "nope"}, 422, "invalid_model", "/base_link", "nope"),
    "tool_not_below_base": ({"base_link": "l2", "tool_link": "l1"}, 422, "invalid_model",
                            "/tool_link", "not below"),
    "unknown_locked_joint": ({"locked_joints": {"j9": 0.0}}, 422, "invalid_model",
                             "/locked_joints/j9", "unknown locked joint"),
    "locked_outside_limits": ({"locked_joints": {"j1": 2.0}}, 422, "invalid_model",
                              "/locked_joints/j1", "outside its limits [-1.0, 1.0]"),
    "no_moving_joint": ({"locked_joints": {"j1": 0.0, "j2": 0.0}}, 422, "invalid_model",
                        "/tool_link", "no moving joint"),
    "tool_is_the_base": ({"tool_link": "l0"}, 422, "invalid_model", "/tool_link",
                         "no moving joint"),
    "kinematic_loop": ({"urdf": LOOP}, 422, "invalid_model", "/urdf/joints/back",
                       "kinematic loop"),
    "billion_laughs": ({"urdf": BOMB}, 422, "invalid_model", "/urdf", "DTDForbidden"),
    "external_entity": ({"urdf": EXTERNAL}, 422, "invalid_model", "/urdf", "rejected"),
    "nan_limit": ({"urdf": lim('lower="nan" upper="1" velocity="2" effort="10"')}, 422,
                  "invalid_model", "/urdf/joints/j1/limit/lower", "finite"),
    "infinite_limit": ({"urdf": lim('lower="-1" upper="inf" velocity="2" effort="10"')}, 422,
                       "invalid_model", "/urdf/joints/j1/limit/upper", "finite"),
    "infinite_velocity": ({"urdf": lim('lower="-1" upper="1" velocity="INF" effort="10"')},
                          422, "invalid_model", "/urdf/joints/j1/limit/velocity", "finite"),
    "negative_velocity": ({"urdf": lim('lower="-1" upper="1" velocity="-2" effort="10"')}, 422,
                          "invalid_model", "/urdf/joints/j1/limit/velocity", "max_velocity"),
    "negative_effort": ({"urdf": lim('lower="-1" upper="1" velocity="2" effort="-10"')}, 422,
                        "invalid_model", "/urdf/joints/j1/limit/effort", "max_effort"),
    "min_above_max": ({"urdf": lim('lower="1" upper="-1" velocity="2" effort="10"')}, 422,
                      "invalid_model", "/urdf/joints/j1/limit", "min_position 1.0 > "
                      "max_position -1.0"),
    "negative_acceleration": ({"max_acceleration": [1.0, -1.0]}, 422, "validation_error",
                              "/max_acceleration/1", "greater than 0"),
    "wrong_acceleration_count": ({"max_acceleration": [1.0]}, 422, "invalid_model",
                                 "/max_acceleration", "1 acceleration limits for 2"),
    "acceleration_of_unknown_joint": ({"max_acceleration": {"j7": 1.0}}, 422, "invalid_model",
                                      "/max_acceleration/j7", "not a moving joint"),
    "too_many_joints": ({"urdf": arm(MAX_DOF + 1)}, 422, "invalid_model", "/urdf",
                        f"{MAX_DOF + 1} moving joints, more than the limit {MAX_DOF}"),
    "six_hundred_joints": ({"urdf": arm(600)}, 422, "invalid_model", "/urdf",
                           f"600 moving joints, more than the limit {MAX_DOF}"),
    "urdf_over_the_length_limit": ({"urdf": arm() + " " * MAX_URDF_CHARS}, 422,
                                   "validation_error", "/urdf", str(MAX_URDF_CHARS)),
    "urdf_option_on_a_dh_robot": ({"urdf": None, "dh": {"rows": [{"a": 1.0}]},
                                   "tool_link": "l1"}, 422, "invalid_model", "/tool_link",
                                  "URDF robots only"),
    "floating_joint": ({"urdf": arm(kind="floating")}, 422, "invalid_model",
                       "/urdf/joints/j1/type", "floating"),
}


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("robots_bad") / "db.sqlite3"
    settings = Settings(db_path=db, start_workers=False, max_body_bytes=512 * 1024)
    with TestClient(create_app(settings)) as c:
        yield c


def _assert_nothing_stored(api: TestClient, name: str, before: list[str]) -> None:
    assert api.get(f"/robots/{name}").json()["code"] == "unknown_robot"
    assert [r["name"] for r in api.get("/robots").json()] == before


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_upload_names_the_field_and_stores_nothing(api: TestClient, case: str) -> None:
    extra, status, code, pointer, words = CASES[case]
    before = [r["name"] for r in api.get("/robots").json()]
    body = {k: v for k, v in {"name": "bad", "urdf": arm(), **extra}.items() if v is not None}
    r = api.post("/robots", json=body)
    assert r.status_code == status, (case, r.text[:500])
    assert r.headers["content-type"].startswith("application/problem+json")
    doc = r.json()
    assert doc["code"] == code, (case, doc)
    assert doc["errors"][0]["pointer"] == pointer, (case, doc["errors"])
    assert words in doc["detail"] + json.dumps(doc["errors"]), (case, doc["detail"])
    _assert_nothing_stored(api, "bad", before)


def test_the_good_upload_of_these_cases_is_accepted(api: TestClient) -> None:
    """The cases above differ from a valid upload only in what they name."""
    r = api.post("/robots", json={"name": "good", "urdf": arm(), "tool_link": "tip",
                                  "max_acceleration": [1.0, 2.0],
                                  "locked_joints": {}})
    assert r.status_code == 201, r.text
    assert r.json()["hand"]["link"] == "tip" and r.json()["dof"] == 2
    limit = arm(MAX_DOF)
    assert api.post("/robots", json={"name": "twelve", "urdf": limit}).status_code == 201


def test_nan_in_the_upload_json_and_a_body_over_the_size_limit(api: TestClient) -> None:
    before = [r["name"] for r in api.get("/robots").json()]
    raw = '{"name": "bad", "urdf": ' + json.dumps(arm()) + ', "max_acceleration": [NaN, 1.0]}'
    r = api.post("/robots", content=raw.encode(), headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.json()["code"] == "validation_error", r.text
    assert r.json()["errors"][0]["pointer"] == "/max_acceleration/0"
    big = {"name": "bad", "urdf": arm() + "<!--" + "x" * (600 * 1024) + "-->"}
    r = api.post("/robots", json=big)
    assert r.status_code == 413 and r.json()["code"] == "body_too_large", r.text[:300]
    assert r.json()["limit"] == 512 * 1024
    _assert_nothing_stored(api, "bad", before)
    r = api.put("/robots/good", json={"urdf": arm(), "tool_link": "nope"})
    assert r.status_code == 422 and r.json()["errors"][0]["pointer"] == "/tool_link"
    assert api.get("/robots/good").json()["hand"]["link"] == "tip"  # unchanged by the bad PUT
