from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..models.plan_options_topp_path import PlanOptionsToppPath
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.payload import Payload


T = TypeVar("T", bound="PlanOptions")


@_attrs_define
class PlanOptions:
    """
    Attributes:
        acceleration_scaling (float | Unset): share of the acceleration limits to use Default: 1.0.
        allowed_planning_time (float | Unset): s, per method Default: 10.0.
        dynamics (bool | Unset): attach D, E at every segment start and the peak torque per joint Default: False.
        effort_scaling (float | Unset): share of max_effort a torque-limited plan may use (the rest is left to the
            servo's feedback) Default: 1.0.
        payload (None | Payload | Unset): a rigid payload held by the hand
        topp_gridpoints (int | Unset): topp: grid intervals per waypoint interval Default: 100.
        topp_path (PlanOptionsToppPath | Unset): topp: the path through the waypoints Default:
            PlanOptionsToppPath.LINEAR.
        torque_limits (bool | Unset): keep |tau| <= effort_scaling x max_effort at every instant, in every method that
            can Default: False.
        typical (bool | Unset): service: also store the plan as a typical trajectory (D, E and their partials every 20
            ms: GET /plans/{id}/typical); not a planning option Default: False.
        velocity_scaling (float | Unset): share of the velocity limits to use Default: 1.0.
    """

    acceleration_scaling: float | Unset = 1.0
    allowed_planning_time: float | Unset = 10.0
    dynamics: bool | Unset = False
    effort_scaling: float | Unset = 1.0
    payload: None | Payload | Unset = UNSET
    topp_gridpoints: int | Unset = 100
    topp_path: PlanOptionsToppPath | Unset = PlanOptionsToppPath.LINEAR
    torque_limits: bool | Unset = False
    typical: bool | Unset = False
    velocity_scaling: float | Unset = 1.0

    def to_dict(self) -> dict[str, Any]:
        from ..models.payload import Payload

        acceleration_scaling = self.acceleration_scaling

        allowed_planning_time = self.allowed_planning_time

        dynamics = self.dynamics

        effort_scaling = self.effort_scaling

        payload: dict[str, Any] | None | Unset
        if isinstance(self.payload, Unset):
            payload = UNSET
        elif isinstance(self.payload, Payload):
            payload = self.payload.to_dict()
        else:
            payload = self.payload

        topp_gridpoints = self.topp_gridpoints

        topp_path: str | Unset = UNSET
        if not isinstance(self.topp_path, Unset):
            topp_path = self.topp_path.value

        torque_limits = self.torque_limits

        typical = self.typical

        velocity_scaling = self.velocity_scaling

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if acceleration_scaling is not UNSET:
            field_dict["acceleration_scaling"] = acceleration_scaling
        if allowed_planning_time is not UNSET:
            field_dict["allowed_planning_time"] = allowed_planning_time
        if dynamics is not UNSET:
            field_dict["dynamics"] = dynamics
        if effort_scaling is not UNSET:
            field_dict["effort_scaling"] = effort_scaling
        if payload is not UNSET:
            field_dict["payload"] = payload
        if topp_gridpoints is not UNSET:
            field_dict["topp_gridpoints"] = topp_gridpoints
        if topp_path is not UNSET:
            field_dict["topp_path"] = topp_path
        if torque_limits is not UNSET:
            field_dict["torque_limits"] = torque_limits
        if typical is not UNSET:
            field_dict["typical"] = typical
        if velocity_scaling is not UNSET:
            field_dict["velocity_scaling"] = velocity_scaling

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.payload import Payload

        d = dict(src_dict)
        acceleration_scaling = d.pop("acceleration_scaling", UNSET)

        allowed_planning_time = d.pop("allowed_planning_time", UNSET)

        dynamics = d.pop("dynamics", UNSET)

        effort_scaling = d.pop("effort_scaling", UNSET)

        def _parse_payload(data: object) -> None | Payload | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                payload_type_0 = Payload.from_dict(data)

                return payload_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Payload | Unset, data)

        payload = _parse_payload(d.pop("payload", UNSET))

        topp_gridpoints = d.pop("topp_gridpoints", UNSET)

        _topp_path = d.pop("topp_path", UNSET)
        topp_path: PlanOptionsToppPath | Unset
        if isinstance(_topp_path, Unset):
            topp_path = UNSET
        else:
            topp_path = PlanOptionsToppPath(_topp_path)

        torque_limits = d.pop("torque_limits", UNSET)

        typical = d.pop("typical", UNSET)

        velocity_scaling = d.pop("velocity_scaling", UNSET)

        plan_options = cls(
            acceleration_scaling=acceleration_scaling,
            allowed_planning_time=allowed_planning_time,
            dynamics=dynamics,
            effort_scaling=effort_scaling,
            payload=payload,
            topp_gridpoints=topp_gridpoints,
            topp_path=topp_path,
            torque_limits=torque_limits,
            typical=typical,
            velocity_scaling=velocity_scaling,
        )

        return plan_options
