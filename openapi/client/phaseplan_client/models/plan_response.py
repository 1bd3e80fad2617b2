from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.plan_response_comparison import PlanResponseComparison
    from ..models.plan_response_limits import PlanResponseLimits
    from ..models.plan_response_plans import PlanResponsePlans
    from ..models.waypoint_out import WaypointOut


T = TypeVar("T", bound="PlanResponse")


@_attrs_define
class PlanResponse:
    """
    Attributes:
        comparison (PlanResponseComparison):
        id (str):
        joint_names (list[str]):
        plans (PlanResponsePlans):
        robot (str):
        limits (PlanResponseLimits | Unset): the limits the plan was made under
        robot_hash (None | str | Unset): the content hash of the robot the plan was made for (GET /robots/{name}:
            content_hash)
        waypoints (list[WaypointOut] | Unset): what was decided at every waypoint (q, qd as planned, the chosen
            components, the IK branch of hand waypoints)
    """

    comparison: PlanResponseComparison
    id: str
    joint_names: list[str]
    plans: PlanResponsePlans
    robot: str
    limits: PlanResponseLimits | Unset = UNSET
    robot_hash: None | str | Unset = UNSET
    waypoints: list[WaypointOut] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        comparison = self.comparison.to_dict()

        id = self.id

        joint_names = self.joint_names

        plans = self.plans.to_dict()

        robot = self.robot

        limits: dict[str, Any] | Unset = UNSET
        if not isinstance(self.limits, Unset):
            limits = self.limits.to_dict()

        robot_hash: None | str | Unset
        if isinstance(self.robot_hash, Unset):
            robot_hash = UNSET
        else:
            robot_hash = self.robot_hash

        waypoints: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.waypoints, Unset):
            waypoints = []
            for waypoints_item_data in self.waypoints:
                waypoints_item = waypoints_item_data.to_dict()
                waypoints.append(waypoints_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "comparison": comparison,
                "id": id,
                "joint_names": joint_names,
                "plans": plans,
                "robot": robot,
            }
        )
        if limits is not UNSET:
            field_dict["limits"] = limits
        if robot_hash is not UNSET:
            field_dict["robot_hash"] = robot_hash
        if waypoints is not UNSET:
            field_dict["waypoints"] = waypoints

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.plan_response_comparison import PlanResponseComparison
        from ..models.plan_response_limits import PlanResponseLimits
        from ..models.plan_response_plans import PlanResponsePlans
        from ..models.waypoint_out import WaypointOut

        d = dict(src_dict)
        comparison = PlanResponseComparison.from_dict(d.pop("comparison"))

        id = d.pop("id")

        joint_names = cast(list[str], d.pop("joint_names"))

        plans = PlanResponsePlans.from_dict(d.pop("plans"))

        robot = d.pop("robot")

        _limits = d.pop("limits", UNSET)
        limits: PlanResponseLimits | Unset
        if isinstance(_limits, Unset):
            limits = UNSET
        else:
            limits = PlanResponseLimits.from_dict(_limits)

        def _parse_robot_hash(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        robot_hash = _parse_robot_hash(d.pop("robot_hash", UNSET))

        _waypoints = d.pop("waypoints", UNSET)
        waypoints: list[WaypointOut] | Unset = UNSET
        if _waypoints is not UNSET:
            waypoints = []
            for waypoints_item_data in _waypoints:
                waypoints_item = WaypointOut.from_dict(waypoints_item_data)

                waypoints.append(waypoints_item)

        plan_response = cls(
            comparison=comparison,
            id=id,
            joint_names=joint_names,
            plans=plans,
            robot=robot,
            limits=limits,
            robot_hash=robot_hash,
            waypoints=waypoints,
        )

        plan_response.additional_properties = d
        return plan_response

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
