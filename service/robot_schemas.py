"""Request and response models of the robots resource (/robots, /robots/{name}).

A robot is described by a DH table or by URDF text with the chain options
(``base_link``, ``tool_link``, ``locked_joints``, ``max_acceleration``). Size
limits are in the schema (``maxItems``, ``maxLength``, ``maxProperties``), so
they appear in the OpenAPI spec and hold before any library code runs. SI units.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import AllowInfNan, BaseModel, ConfigDict, Field, Strict, model_validator

from service.schemas import MAX_DOF, MAX_URDF_CHARS, Finite, Matrix, RobotName, Strict_, Vec3

MAX_DH_ROWS = MAX_DOF
MAX_LOCKED = 256  # locked joints named in one upload
Positive = Annotated[float, Strict(), AllowInfNan(False), Field(gt=0)]
FrameName = Annotated[str, Field(min_length=1, max_length=200)]
Row4 = Annotated[list[Finite], Field(min_length=4, max_length=4)]
Origin = Literal["builtin", "dh", "urdf"]


class DHRow(Strict_):
    """One standard DH row, ``A = Rz(theta) Tz(d) Tx(a) Rx(alpha)`` (the joint
    value adds to theta, or to d if prismatic), with the link's mass (kg),
    centre of mass (m, link frame), inertia about the centre of mass (kg·m²:
    [Ixx, Iyy, Izz] or 3x3) and the joint's limits. Omitted = the library's
    default (docs/service.md)."""

    type: Literal["revolute", "prismatic"] = "revolute"
    a: Finite = 0.0
    d: Finite = 0.0
    alpha: Finite = 0.0
    theta: Finite = 0.0
    mass: Finite | None = None
    com: Vec3 | None = None
    inertia: Vec3 | Annotated[list[Vec3], Field(min_length=3, max_length=3)] | None = None
    min_position: Finite | None = None
    max_position: Finite | None = None
    max_velocity: Finite | None = None
    max_acceleration: Finite | None = None
    max_effort: Finite | None = None
    name: Annotated[str, Field(min_length=1, max_length=64)] | None = None


class DHTable(Strict_):
    rows: Annotated[list[DHRow], Field(min_length=1, max_length=MAX_DH_ROWS)]
    gravity: Vec3 = Field(default_factory=lambda: [0.0, 0.0, -9.81])
    tool: Vec3 | Annotated[list[Row4], Field(min_length=4, max_length=4)] | None = Field(
        default=None, description="hand point offset (3,) m or 4x4 hand frame in the last link")


class RobotSpec(Strict_):
    """A user arm: exactly one of ``dh`` (a DH table) or ``urdf`` (URDF text); the
    chain options apply to ``urdf`` only."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"oneOf": [
        {"required": ["dh"], "properties": {"dh": {"type": "object"}, "urdf": {"type": "null"}}},
        {"required": ["urdf"], "properties": {"urdf": {"type": "string"},
                                              "dh": {"type": "null"}}}]})

    dh: DHTable | None = None
    urdf: Annotated[str, Field(min_length=1, max_length=MAX_URDF_CHARS)] | None = None
    base_link: FrameName | None = Field(
        default=None, description="urdf: the link the arm stands on; its frame is the arm's "
        "frame (hand coordinates, gravity). Default: the root link")
    tool_link: FrameName | None = Field(
        default=None, description="urdf: the hand frame. Default: the child link of the last "
        "moving joint")
    locked_joints: Annotated[dict[FrameName, Finite], Field(max_length=MAX_LOCKED)] | None = \
        Field(default=None, description="urdf: moving joints held at a value (rad or m), "
              "e.g. fingers; a mimic joint follows its locked leader")
    max_acceleration: (Annotated[list[Positive], Field(min_length=1, max_length=MAX_DOF)]
                       | Annotated[dict[FrameName, Positive], Field(max_length=MAX_DOF)]
                       | None) = Field(
        default=None, description="urdf: rad/s² or m/s² per moving joint, a list in chain "
        "order or {joint: value} (soft limits; default: velocity limit / 0.25 s)")

    @model_validator(mode="after")
    def _one_source(self) -> RobotSpec:
        if (self.dh is None) == (self.urdf is None):
            raise ValueError("give exactly one of 'dh' or 'urdf'")
        return self


class RobotCreate(RobotSpec):
    """POST /robots: a new user arm called ``name`` (unique ignoring case)."""

    name: RobotName


class JointHard(BaseModel):
    """Which of a joint's limits are the robot's (hard: a plan request may tighten
    them, never widen them) and which are planning parameters (soft)."""

    position: bool
    velocity: bool
    acceleration: bool
    effort: bool


class JointInfo(BaseModel):
    name: str
    type: Literal["revolute", "prismatic"]
    min_position: float
    max_position: float
    max_velocity: float
    max_acceleration: float
    max_effort: float
    continuous: bool = Field(description="no position limits (URDF continuous): "
                             "min/max_position is a soft box")
    hard: JointHard


class HandFrame(BaseModel):
    link: str | None = Field(description="the URDF tool link (null for DH arms)")
    transform: Matrix = Field(description="4x4: the hand frame in the last joint's link frame (m)")


class RobotInfo(BaseModel):
    name: str
    dof: int
    source: str = Field(description="how the arm is modelled: dh or urdf")
    joints: list[JointInfo]
    origin: Origin = Field(description="builtin, or a user robot from dh or urdf")
    content_hash: str = Field(description="hash of everything that determines motion and "
                              "limits (not the name); plans record it as robot_hash")
    hand: HandFrame
    base_link: str | None = Field(description="URDF: the link the chain starts at (the "
                                  "arm's frame)")
    gravity: list[float] = Field(description="m/s², in the arm's frame")
    locked_joints: dict[str, float] = Field(description="URDF joints held at a value (rad, m)")
    created: float | None = Field(default=None, description="user robots: s since the epoch")
    updated: float | None = None
