from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..models.plan_request_methods_item import PlanRequestMethodsItem
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.limits_in import LimitsIn
    from ..models.plan_options import PlanOptions
    from ..models.waypoint_in import WaypointIn


T = TypeVar("T", bound="PlanRequest")


@_attrs_define
class PlanRequest:
    """
    Attributes:
        robot (str):
        waypoints (list[WaypointIn]):
        limits (LimitsIn | None | Unset):
        methods (list[PlanRequestMethodsItem] | Unset):
        options (PlanOptions | Unset):
        robot_hash (None | str | Unset): the content_hash of the robot this request is meant for (GET /robots/{name});
            if the robot called `robot` has another one now, 409 robot_changed and nothing is planned. A job records the
            hash of the robot it was submitted for and plans with that definition
    """

    robot: str
    waypoints: list[WaypointIn]
    limits: LimitsIn | None | Unset = UNSET
    methods: list[PlanRequestMethodsItem] | Unset = UNSET
    options: PlanOptions | Unset = UNSET
    robot_hash: None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.limits_in import LimitsIn

        robot = self.robot

        waypoints = []
        for waypoints_item_data in self.waypoints:
            waypoints_item = waypoints_item_data.to_dict()
            waypoints.append(waypoints_item)

        limits: dict[str, Any] | None | Unset
        if isinstance(self.limits, Unset):
            limits = UNSET
        elif isinstance(self.limits, LimitsIn):
            limits = self.limits.to_dict()
        else:
            limits = self.limits

        methods: list[str] | Unset = UNSET
        if not isinstance(self.methods, Unset):
            methods = []
            for methods_item_data in self.methods:
                methods_item = methods_item_data.value
                methods.append(methods_item)

        options: dict[str, Any] | Unset = UNSET
        if not isinstance(self.options, Unset):
            options = self.options.to_dict()

        robot_hash: None | str | Unset
        if isinstance(self.robot_hash, Unset):
            robot_hash = UNSET
        else:
            robot_hash = self.robot_hash

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "robot": robot,
                "waypoints": waypoints,
            }
        )
        if limits is not UNSET:
            field_dict["limits"] = limits
        if methods is not UNSET:
            field_dict["methods"] = methods
        if options is not UNSET:
            field_dict["options"] = options
        if robot_hash is not UNSET:
            field_dict["robot_hash"] = robot_hash

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.limits_in import LimitsIn
        from ..models.plan_options import PlanOptions
        from ..models.waypoint_in import WaypointIn

        d = dict(src_dict)
        robot = d.pop("robot")

        waypoints = []
        _waypoints = d.pop("waypoints")
        for waypoints_item_data in _waypoints:
            waypoints_item = WaypointIn.from_dict(waypoints_item_data)

            waypoints.append(waypoints_item)

        def _parse_limits(data: object) -> LimitsIn | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                limits_type_0 = LimitsIn.from_dict(data)

                return limits_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(LimitsIn | None | Unset, data)

        limits = _parse_limits(d.pop("limits", UNSET))

        _methods = d.pop("methods", UNSET)
        methods: list[PlanRequestMethodsItem] | Unset = UNSET
        if _methods is not UNSET:
            methods = []
            for methods_item_data in _methods:
                methods_item = PlanRequestMethodsItem(methods_item_data)

                methods.append(methods_item)

        _options = d.pop("options", UNSET)
        options: PlanOptions | Unset
        if isinstance(_options, Unset):
            options = UNSET
        else:
            options = PlanOptions.from_dict(_options)

        def _parse_robot_hash(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        robot_hash = _parse_robot_hash(d.pop("robot_hash", UNSET))

        plan_request = cls(
            robot=robot,
            waypoints=waypoints,
            limits=limits,
            methods=methods,
            options=options,
            robot_hash=robot_hash,
        )

        return plan_request
