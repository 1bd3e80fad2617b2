"""The pipeline's contract around the methods: a method's crash is a plan status."""

from __future__ import annotations

from typing import Any

import pytest

from dynamics import robots
from planners import request
from planners.motion import Plan


def test_a_planner_crash_is_a_failed_plan_without_internal_text(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A bug inside a method is its plan's status "failed", never an exception and
    never the exception's text (it is logged); the other methods still answer."""
    import planners.topp
    from planners import pipeline

    def boom(*_: Any, **__: Any) -> Plan:
        raise ValueError("cannot reshape array of size 6 into shape (3,3)")

    monkeypatch.setattr(planners.topp, "plan", boom)  # what its METHOD calls
    prob = request.build(robots.get("puma560"), [{"q": [0.0] * 6}, {"q": [0.3] * 6}])
    res = pipeline.run(prob, ("switching", "topp"))
    assert res.plans["switching"].ok
    bad = res.plans["topp"]
    assert bad.status == "failed" and "reshape" not in bad.reason and "ValueError" not in bad.reason
