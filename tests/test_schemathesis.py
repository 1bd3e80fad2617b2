"""Property-based API fuzzing (schemathesis) against the real server, bounded:
a few examples per operation. No 5xx (503 only where documented), every
answer matches its documented status, content type and schema.

The cases come from the committed spec (kept current by test_openapi.py);
hypothesis drives each operation directly (schemathesis' own pytest
plugin does not load under this pytest)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import schemathesis
from hypothesis import HealthCheck, given, settings
from schemathesis.checks import (
    content_type_conformance,
    not_a_server_error,
    response_schema_conformance,
    status_code_conformance,
)

from tests.service_fixtures import Server, server

__all__ = ["server"]
pytestmark = pytest.mark.integration
SPEC = Path(__file__).resolve().parents[1] / "openapi" / "openapi.json"
SCHEMA = schemathesis.openapi.from_path(str(SPEC))
OPERATIONS = {op.ok().label: op.ok() for op in SCHEMA.get_all_operations()}
CHECKS = (not_a_server_error, status_code_conformance, content_type_conformance,
          response_schema_conformance)
EXAMPLES = 6


@pytest.fixture(scope="module")
def plan_id(server: Server) -> str:
    import httpx

    from tests import service_cases

    r = httpx.post(server.url + "/plans", json=service_cases.switching(dynamics=True),
                   timeout=30)
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


def _aim(case: Any, plan_id: str) -> None:
    """Point generated cases at things that exist (a real robot and plan), so the
    fuzzing reaches the planners and not only the 404 paths."""
    if isinstance(case.body, dict) and "robot" in case.body:
        case.body["robot"] = "puma560"
    if case.query and "robot" in case.query:
        case.query["robot"] = "puma560"
    if case.path_parameters and "plan_id" in case.path_parameters:
        case.path_parameters["plan_id"] = plan_id


@pytest.mark.parametrize("label", sorted(OPERATIONS))
def test_operation_conforms(label: str, server: Server, plan_id: str) -> None:
    operation = OPERATIONS[label]

    @given(case=operation.as_strategy())
    @settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
              suppress_health_check=list(HealthCheck))
    def run(case: Any) -> None:
        _aim(case, plan_id)
        response = case.call(base_url=server.url, timeout=30)
        documented = str(response.status_code) in operation.definition.raw["responses"]
        # a documented 503 (/ready while a job worker restarts, busy) is not a failure;
        # its body must still match the documented schema and content type
        checks = CHECKS[1:] if response.status_code == 503 and documented else CHECKS
        case.validate_response(response, checks=checks)

    run()


def test_fuzzing_reached_the_server(server: Server) -> None:
    import httpx

    text = httpx.get(server.url + "/metrics", timeout=5).text
    total = sum(float(line.rsplit(" ", 1)[1]) for line in text.splitlines()
                if line.startswith("phaseplan_http_requests_total{"))
    assert total >= len(OPERATIONS) * 2, text[:2000]
    print(f"{total:.0f} requests answered")
    print("\n".join(x for x in text.splitlines()
                    if x.startswith("phaseplan_http_requests_total{")))


def test_stateful_links_over_plan_ids(server: Server) -> None:
    """Schemathesis' state machine follows the spec's links (service/spec_extras.py):
    plans made by POST /plans are read, sampled, plotted, viewed, stored as typical
    and deleted by the id in the answer, jobs polled and cancelled. POST /plans bodies
    are made valid (a generated one is almost always a 422), so the links are walked;
    every answer must be documented and conform, no 5xx."""
    from hypothesis import settings as hsettings

    from tests import service_cases

    machine = schemathesis.openapi.from_path(str(SPEC)).as_state_machine()
    followed: list[str] = []
    created: set[str] = set()
    requests = [service_cases.switching(dynamics=True), service_cases.five_waypoints(),
                service_cases.optimal()]

    class Walk(machine):  # type: ignore[misc, valid-type]
        def before_call(self, case: Any) -> None:
            if case.operation.label == "POST /plans":
                case.body = requests[len(followed) % len(requests)]
                case.query = {}
            elif case.path_parameters and "plan_id" in case.path_parameters:
                followed.append(case.path_parameters["plan_id"])

        def after_call(self, response: Any, case: Any) -> None:
            if case.operation.label == "POST /plans" and response.status_code == 201:
                created.add(response.json()["id"])

        def get_call_kwargs(self, case: Any) -> dict[str, Any]:
            return {"base_url": server.url, "timeout": 30}

        def validate_response(self, response: Any, case: Any, **_: Any) -> None:
            documented = str(response.status_code) in case.operation.definition.raw[
                "responses"]
            checks = CHECKS[1:] if response.status_code == 503 and documented else CHECKS
            case.validate_response(response, checks=checks)

    Walk.run(settings=hsettings(max_examples=8, stateful_step_count=6, deadline=None,
                                derandomize=True, database=None,
                                suppress_health_check=list(HealthCheck)))
    assert followed, "no link over a plan id was followed"
    assert set(followed) & created, (followed, created)  # the links carried real plan ids
