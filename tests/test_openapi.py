"""The committed OpenAPI spec and generated client are current, and the spec
carries the contract's paths, the size limits and problem+json errors."""

from __future__ import annotations

import filecmp
import json
import os
import subprocess
import sys
from pathlib import Path

from service import openapi_export, schemas

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "openapi" / "openapi.json"
CONTRACT = {("get", "/health"), ("get", "/robots"), ("post", "/robots"),
            ("post", "/kinematics/forward"), ("post", "/kinematics/inverse"),
            ("post", "/dynamics/inverse"), ("get", "/dynamics/opcount"), ("post", "/plans"),
            ("get", "/plans/{plan_id}"), ("get", "/plans/{plan_id}/trajectory"),
            ("get", "/plans/{plan_id}/plot.png"), ("get", "/plans/{plan_id}/plot.svg"),
            ("get", "/plans/{plan_id}/view"), ("get", "/jobs/{job_id}"),
            ("delete", "/jobs/{job_id}"), ("get", "/ready"), ("get", "/metrics")}


def test_committed_spec_is_current() -> None:
    assert json.loads(SPEC.read_text()) == json.loads(json.dumps(openapi_export.spec())), \
        "run: make openapi"


def test_contract_paths_and_problem_errors() -> None:
    spec = json.loads(SPEC.read_text())
    ops = {(m, p) for p, item in spec["paths"].items() for m in item}
    assert ops >= CONTRACT, CONTRACT - ops
    for p, item in spec["paths"].items():
        for m, op in item.items():
            for status, resp in op["responses"].items():
                if (m, p, status) == ("get", "/ready", "503"):  # answers its Ready document
                    assert list(resp["content"]) == ["application/json"], resp
                elif status.startswith(("4", "5")):
                    assert list(resp["content"]) == ["application/problem+json"], (m, p, status)


def test_limits_are_in_the_schema() -> None:
    comp = json.loads(SPEC.read_text())["components"]["schemas"]
    wp = comp["PlanRequest"]["properties"]["waypoints"]
    assert (wp["minItems"], wp["maxItems"]) == (2, schemas.MAX_WAYPOINTS)
    q = comp["ForwardRequest"]["properties"]["q"]
    assert q["maxItems"] == schemas.MAX_DOF and q["items"]["type"] == "number"
    urdf = comp["RobotCreate"]["properties"]["urdf"]["anyOf"][0]
    assert urdf["maxLength"] == schemas.MAX_URDF_CHARS


def test_committed_client_is_generated_from_the_spec(tmp_path: Path) -> None:
    out = tmp_path / "phaseplan_client"
    client_spec = tmp_path / "client-spec.json"  # as openapi/generate.sh makes it
    client_spec.write_text(json.dumps(openapi_export.for_client(json.loads(SPEC.read_text()))))
    bin_dir = Path(sys.executable).parent
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"}
    res = subprocess.run([str(bin_dir / "openapi-python-client"), "generate", "--path",
                          str(client_spec), "--output-path", str(out), "--meta", "none",
                          "--config", str(ROOT / "openapi" / "config.yaml")],
                         capture_output=True, text=True, env=env, timeout=120)
    assert res.returncode == 0, res.stderr
    committed = ROOT / "openapi" / "client" / "phaseplan_client"

    def diff(a: Path, b: Path) -> list[str]:
        cmp = filecmp.dircmp(a, b, ignore=["__pycache__", ".ruff_cache"])
        bad = [str(a / f) for f in cmp.left_only + cmp.right_only + cmp.diff_files]
        for sub in cmp.common_dirs:
            bad += diff(a / sub, b / sub)
        return bad

    assert diff(out, committed) == [], "run: make openapi"
