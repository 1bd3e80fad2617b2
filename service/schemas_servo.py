"""Response models of the servo routes: stored typical trajectories
(``/plans/{id}/typical``). SI units; shapes per field (K knots, n joints)."""

from __future__ import annotations

from pydantic import BaseModel, Field

Matrix = list[list[float]]


class TypicalSummary(BaseModel):
    """A stored typical trajectory: D, E and their partials at ``knots`` knots
    ``spacing`` s apart along one method's plan (docs/servo.md)."""

    plan_id: str
    method: str
    robot: str
    arm_hash: str = Field(description="content hash of the arm the terms were computed for")
    dof: int
    knots: int
    spacing: float = Field(description="s between knots")
    duration: float = Field(description="s, the plan's")
    radius_q: float = Field(description="'nearby': every joint within this, rad or m")
    radius_qd: float = Field(description="'nearby': every joint within this, rad/s or m/s")
    url: str


class TypicalTerms(TypicalSummary):
    """The stored terms at K knots: ``times`` (K,), ``q``/``qd`` (K, n), Paul's D
    as ``inertia`` (K, n, n), E as ``bias`` (K, n), ``inertia_dq`` (K, n, n, n) =
    ∂D_ij/∂q_m, ``bias_dq``/``bias_dqd`` (K, n, n) = ∂E_i/∂q_m, ∂E_i/∂q̇_m."""

    times: list[float]
    q: Matrix
    qd: Matrix
    inertia: list[Matrix]
    bias: Matrix
    inertia_dq: list[list[Matrix]]
    bias_dq: list[Matrix]
    bias_dqd: list[Matrix]
