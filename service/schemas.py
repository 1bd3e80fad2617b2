"""Request and response models of the HTTP API (pydantic v2).

Numbers are STRICT (``false`` or ``"1"`` is not a float) and finite (a raw
``NaN``/``Infinity`` token is rejected). Size limits are in the schema as
``minItems``/``maxItems``/``maxLength``, so they appear in the OpenAPI spec
and are enforced before any library code runs. SI units throughout.
"""

from __future__ import annotations

import dataclasses
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    AllowInfNan,
    BaseModel,
    ConfigDict,
    Field,
    Strict,
    model_validator,
)
from pydantic_core import PydanticCustomError

from dynamics import ranges
from planners import methods as plan_methods
from planners.problem import LIMIT_KIND, LIMIT_RANGES
from planners.problem import MAX_WAYPOINTS as LIBRARY_MAX_WAYPOINTS
from planners.problem import PlanOptions as LibraryPlanOptions

MAX_DOF = 12
MAX_WAYPOINTS = LIBRARY_MAX_WAYPOINTS
MAX_URDF_CHARS = 200_000

Finite = Annotated[float, Strict(), AllowInfNan(False)]
Bool = Annotated[bool, Strict()]
#: Starts with a letter or digit (no "." or ".." names); unique ignoring case.
RobotName = Annotated[str, Field(min_length=1, max_length=64,
                                 pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")]
JointVector = Annotated[list[Finite], Field(min_length=1, max_length=MAX_DOF)]
Vec3 = Annotated[list[Finite], Field(min_length=3, max_length=3)]


#: Kinematic inputs within physically plausible magnitudes (``dynamics.ranges``: nothing
#: near the edge of float reaches the kinematics or the dynamics): joint positions (rad
#: or m), velocities, accelerations, hand positions (m) and angles (rad), payload numbers.
Position = Annotated[float, Strict(), AllowInfNan(False),
                     Field(ge=-ranges.POSITION, le=ranges.POSITION)]
Velocity = Annotated[float, Strict(), AllowInfNan(False),
                     Field(ge=-ranges.VELOCITY[1], le=ranges.VELOCITY[1])]
Acceleration = Annotated[float, Strict(), AllowInfNan(False),
                         Field(ge=-ranges.ACCELERATION[1], le=ranges.ACCELERATION[1])]
Angle = Annotated[float, Strict(), AllowInfNan(False), Field(ge=-ranges.ANGLE, le=ranges.ANGLE)]
Length = Annotated[float, Strict(), AllowInfNan(False),
                   Field(ge=-ranges.LENGTH, le=ranges.LENGTH)]
InertiaEntry = Annotated[float, Strict(), AllowInfNan(False),
                         Field(ge=-ranges.INERTIA, le=ranges.INERTIA)]
Positions = Annotated[list[Position], Field(min_length=1, max_length=MAX_DOF)]
Velocities = Annotated[list[Velocity], Field(min_length=1, max_length=MAX_DOF)]
Accelerations = Annotated[list[Acceleration], Field(min_length=1, max_length=MAX_DOF)]
FreeVector = Annotated[list[Position | None], Field(min_length=1, max_length=MAX_DOF)]
FreeVelocities = Annotated[list[Velocity | None], Field(min_length=1, max_length=MAX_DOF)]
Point3 = Annotated[list[Position], Field(min_length=3, max_length=3)]
Angles3 = Annotated[list[Angle], Field(min_length=3, max_length=3)]


def _limit_vector(key: str) -> Any:
    """A request limit (per joint): 0 or a magnitude within
    ``planners.problem.LIMIT_RANGES`` (the sign and 0 are the library's to refuse,
    naming the joint)."""
    lo, hi = LIMIT_RANGES[LIMIT_KIND[key]]

    def plausible(value: float) -> float:
        if value != 0 and not lo <= abs(value) <= hi:
            raise PydanticCustomError(
                "limit_magnitude", "{key} {value} is outside the plausible magnitudes "
                "[{lo}, {hi}] (SI)", {"key": key, "value": value, "lo": lo, "hi": hi})
        return value

    return Annotated[list[Annotated[Finite, AfterValidator(plausible)]], Field(
        min_length=1, max_length=MAX_DOF,
        description=f"per joint, SI; magnitudes within [{lo:g}, {hi:g}] (or 0, refused "
                    "by the planner)")]
Matrix = list[list[float]]
#: The planning methods' names, from the library's registry.
Method = Literal[plan_methods.NAMES]  # type: ignore[valid-type]
DynMethod = Literal["recurrence", "lagrange", "pinocchio"]


class Strict_(BaseModel):
    model_config = ConfigDict(extra="forbid")


# ---- robots -------------------------------------------------------------------------------

# ---- kinematics and dynamics ------------------------------------------------------------

class ForwardRequest(Strict_):
    robot: RobotName
    q: Positions
    qd: Velocities | None = None


class Hand(BaseModel):
    position: list[float]
    angles: list[float] = Field(description="(phi, theta, psi), R = Rz(psi) Ry(theta) Rx(phi)")
    velocity: list[float] | None = None
    angular_velocity: list[float] | None = None
    angle_rates: list[float] | None = None


class ForwardResponse(BaseModel):
    hand: Hand
    transform: Matrix


class HandPose(Strict_):
    position: Point3
    angles: Angles3 = Field(description="(phi, theta, psi) rad, R = Rz(psi) Ry(theta) Rx(phi)")


class InverseRequest(Strict_):
    robot: RobotName
    hand: HandPose
    near: Positions | None = None


class InverseResponse(BaseModel):
    solutions: list[list[float]]


class Payload(Strict_):
    """A rigid payload in the last link frame: mass kg, com m, inertia about
    the com kg·m² (3 principal moments, or 6 = xx, yy, zz, xy, yz, xz)."""

    mass: Finite = Field(ge=0, le=ranges.MASS)
    com: Annotated[list[Length], Field(min_length=3, max_length=3)] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0])
    inertia: (Annotated[list[InertiaEntry], Field(min_length=3, max_length=3)]
              | Annotated[list[InertiaEntry], Field(min_length=6, max_length=6)]
              ) = Field(default_factory=lambda: [0.0, 0.0, 0.0])


class InverseDynamicsRequest(Strict_):
    robot: RobotName
    q: Positions
    qd: Velocities
    qdd: Accelerations
    method: DynMethod = "recurrence"
    payload: Payload | None = None


class InverseDynamicsResponse(BaseModel):
    tau: list[float]
    method: str


# ---- plans --------------------------------------------------------------------------------

class BranchIn(Strict_):
    """The paper's arm/elbow/wrist choices of a closed-form inverse (Puma 560,
    Stanford, DH arms with a spherical wrist): each one or omitted (either).
    Geometric definitions: docs/service.md, dynamics/ik_branch.py."""

    arm: Literal["right", "left"] | None = None
    elbow: Literal["up", "down"] | None = None
    wrist: Literal["noflip", "flip"] | None = None


class WaypointIn(Strict_):
    """A joint waypoint (``q``, ``null`` = free component) or a hand pose;
    ``qd`` omitted = free (start and goal default to rest). A hand waypoint may
    name its IK ``branch`` and ``near``, joint values the solution stays closest
    to (default: the previous waypoint's)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"oneOf": [
        {"required": ["q"], "properties": {"q": {"type": "array"}, "hand": {"type": "null"}}},
        {"required": ["hand"], "properties": {"hand": {"type": "object"},
                                              "q": {"type": "null"}}}]})

    q: FreeVector | None = None
    qd: FreeVelocities | None = None
    hand: HandPose | None = None
    branch: BranchIn | None = None
    near: Positions | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> WaypointIn:
        if (self.q is None) == (self.hand is None):
            raise ValueError("a waypoint has exactly one of 'q' or 'hand'")
        return self


class LimitsIn(Strict_):
    """Limits tightening the robot's (per joint, SI); magnitudes within
    ``planners.problem.LIMIT_RANGES``."""

    min_position: _limit_vector("min_position") | None = None  # type: ignore[valid-type]
    max_position: _limit_vector("max_position") | None = None  # type: ignore[valid-type]
    min_velocity: _limit_vector("min_velocity") | None = None  # type: ignore[valid-type]
    max_velocity: _limit_vector("max_velocity") | None = None  # type: ignore[valid-type]
    min_acceleration: _limit_vector("min_acceleration") | None = None  # type: ignore[valid-type]
    max_acceleration: _limit_vector("max_acceleration") | None = None  # type: ignore[valid-type]
    max_effort: _limit_vector("max_effort") | None = None  # type: ignore[valid-type]


_OPTION_FIELDS = {f.name: f for f in dataclasses.fields(LibraryPlanOptions)}


def _option(name: str) -> Any:
    """The pydantic Field of a plan option: default, bounds and description are the
    library's (``planners.problem.PlanOptions``, the one home of defaults)."""
    f = _OPTION_FIELDS[name]
    return Field(default=f.default, description=f.metadata["doc"], **f.metadata["bounds"])


class PlanOptions(Strict_):
    dynamics: Bool = _option("dynamics")
    allowed_planning_time: Finite = _option("allowed_planning_time")
    velocity_scaling: Finite = _option("velocity_scaling")
    acceleration_scaling: Finite = _option("acceleration_scaling")
    torque_limits: Bool = _option("torque_limits")
    typical: Bool = Field(default=False, description="service: also store the plan as a "
                          "typical trajectory (D, E and their partials every 20 ms: GET "
                          "/plans/{id}/typical); not a planning option")
    effort_scaling: Finite = _option("effort_scaling")
    payload: Payload | None = _option("payload")
    topp_path: Literal["linear", "spline"] = _option("topp_path")
    topp_gridpoints: Annotated[int, Strict()] = _option("topp_gridpoints")


class PlanRequest(Strict_):
    robot: RobotName
    waypoints: Annotated[list[WaypointIn], Field(min_length=2, max_length=MAX_WAYPOINTS)]
    limits: LimitsIn | None = None
    methods: Annotated[list[Method], Field(min_length=1,
                                           max_length=len(plan_methods.NAMES))] = Field(
        default_factory=lambda: list[Method](["switching"]))
    options: PlanOptions = Field(default_factory=PlanOptions)
    robot_hash: Annotated[str, Field(pattern=r"^[0-9a-f]{8,64}$")] | None = Field(
        default=None, description="the content_hash of the robot this request is meant "
        "for (GET /robots/{name}); if the robot called `robot` has another one now, 409 "
        "robot_changed and nothing is planned. A job records the hash of the robot it "
        "was submitted for and plans with that definition")

    @model_validator(mode="after")
    def _unique_methods(self) -> PlanRequest:
        if len(set(self.methods)) != len(self.methods):
            raise ValueError("methods must not repeat")
        return self


class SegmentDynamicsOut(BaseModel):
    D: Matrix
    E: list[float]


class SegmentOut(BaseModel):
    t: float
    duration: float
    q: list[float]
    qd: list[float]
    qdd: list[float]
    dynamics: SegmentDynamicsOut | None = None


class TorqueOut(BaseModel):
    peak: list[float]
    max_effort: list[float]
    ratio: list[float]


class MethodPlan(BaseModel):
    status: str
    reason: str = ""
    duration: float | None = Field(description="s; null when status is not \"ok\"")
    waypoint_times: list[float]
    segments: list[SegmentOut]
    compute_time: float
    solver_status: str | None = None
    verification: dict[str, Any] | None = None
    torque: TorqueOut | None = None
    info: dict[str, Any] = Field(default_factory=dict)


class BranchOut(BaseModel):
    """The IK branch of a solution; ``elbow`` null for an arm without that choice
    (joint 3 prismatic: the Stanford arm)."""

    arm: Literal["right", "left"]
    elbow: Literal["up", "down"] | None
    wrist: Literal["noflip", "flip"]


class WaypointOut(BaseModel):
    """One waypoint as planned: ``q`` (rad or m), ``qd`` (/s) at time ``t`` (s) of
    ``method``'s plan (the switching plan's, else the first ok plan's; without a
    plan: the request's values, null where free, and ``t`` null); ``free_q``,
    ``free_qd``: the joints whose value the planner chose; ``branch``: the IK branch
    of a hand waypoint (null for joint waypoints and arms without branches)."""

    t: float | None
    q: list[float | None]
    qd: list[float | None]
    free_q: list[int]
    free_qd: list[int]
    hand: bool
    branch: BranchOut | None
    method: str | None


class PlanResponse(BaseModel):
    id: str
    robot: str
    joint_names: list[str]
    plans: dict[str, MethodPlan]
    comparison: dict[str, Any]
    limits: dict[str, list[float]] = Field(default_factory=dict,
                                           description="the limits the plan was made under")
    waypoints: list[WaypointOut] = Field(
        default_factory=list, description="what was decided at every waypoint (q, qd as "
        "planned, the chosen components, the IK branch of hand waypoints)")
    robot_hash: str | None = Field(default=None, description="the content hash of the robot "
                                   "the plan was made for (GET /robots/{name}: content_hash)")


class TrajectoryPoint(BaseModel):
    positions: list[float]
    velocities: list[float]
    accelerations: list[float]
    effort: list[float] | None = Field(
        default=None, description="N·m (N: prismatic); with options.dynamics only")
    time_from_start: float


class TrajectoryHeader(BaseModel):
    """Where the samples come from: the stored plan, its method, the time base."""

    plan_id: str
    robot: str
    robot_hash: str | None
    method: str
    joint_names: list[str]
    time_base: str
    dt: float = Field(description="sample period, s")
    duration: float = Field(description="s; the last point's time_from_start")
    effort: Literal["recurrence", "segment_terms"] | None = Field(
        description="how effort was computed: the recurrence at every sample (the plan's "
        "robot with its payload), Paul's D q̈ + E of each segment's start (the robot has "
        "changed since), or null: no effort (the plan was made without options.dynamics)")


class TrajectoryResponse(BaseModel):
    header: TrajectoryHeader
    method: str
    joint_names: list[str]
    points: list[TrajectoryPoint]


class JobOut(BaseModel):
    id: str
    status: Literal["queued", "running", "succeeded", "failed", "cancelled"]
    created: float
    updated: float
    plan_id: str | None = None
    error: dict[str, Any] | None = None


class Health(BaseModel):
    status: str


class Ready(BaseModel):
    """Readiness: "ok" when this process can serve plans (the database answers and the
    planner's kernels are loaded). The job workers are reported beside it: jobs are
    accepted (queued) while a worker starts or restarts after a cancelled or timed-out
    job, so their state never makes the instance unready."""

    status: str
    database: bool
    workers: int = Field(description="job worker processes ready to take a job")
    queued: int
    reason: str = Field(default="", description="why the process is not ready yet "
                        "(empty when ready)")
    job_workers: Literal["ready", "starting", "none"] = Field(
        default="none", description="ready: every job worker takes jobs; starting: some "
        "are (re)starting (jobs wait in the queue); none: no job workers configured")
    workers_wanted: int = Field(default=0, description="job worker processes configured")
    job_reason: str = Field(default="", description="why jobs may wait (empty when "
                            "job_workers is ready or none)")


class ProblemDetails(BaseModel):
    """RFC 9457 problem details."""

    type: str
    title: str
    status: int
    detail: str
    code: str
    errors: list[dict[str, Any]] = Field(default_factory=list)
    request_id: str | None = Field(default=None, description="5xx answers: the request's "
                                   "id (also X-Request-ID), under which the service logged "
                                   "what happened; a failed job's is the job id")
