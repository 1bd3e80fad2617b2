"""Models of stored plans as a resource: the listing of GET /plans."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, Field


class MethodSummary(BaseModel):
    status: str
    duration: float | None = Field(description="s; null without a plan")


class PlanSummary(BaseModel):
    """One stored plan: GET /plans/{id} has the whole answer."""

    id: str
    robot: str
    robot_hash: str | None
    created: float = Field(description="s since the epoch (UTC)")
    methods: dict[str, MethodSummary]
    stored_bytes: int = Field(description="bytes the stored (compressed) answer takes")


class PlanList(BaseModel):
    """A page of stored plans, newest first; ``next``: the URL of the next page
    (null on the last)."""

    items: list[PlanSummary]
    next: str | None = None

    @staticmethod
    def example() -> dict[str, Any]:
        return {"items": [{"id": "03db9f38d71e4a3c8d24b1c37af92afd", "robot": "puma560",
                           "robot_hash": "0fbe2a466e204c23fe5a4611", "created": 1797547176.19,
                           "methods": {"switching": {"status": "ok", "duration": 0.9}},
                           "stored_bytes": 2417}], "next": None}
