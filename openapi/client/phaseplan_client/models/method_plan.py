from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.method_plan_info import MethodPlanInfo
    from ..models.method_plan_verification_type_0 import MethodPlanVerificationType0
    from ..models.segment_out import SegmentOut
    from ..models.torque_out import TorqueOut


T = TypeVar("T", bound="MethodPlan")


@_attrs_define
class MethodPlan:
    """
    Attributes:
        compute_time (float):
        duration (float | None): s; null when status is not "ok"
        segments (list[SegmentOut]):
        status (str):
        waypoint_times (list[float]):
        info (MethodPlanInfo | Unset):
        reason (str | Unset):  Default: ''.
        solver_status (None | str | Unset):
        torque (None | TorqueOut | Unset):
        verification (MethodPlanVerificationType0 | None | Unset):
    """

    compute_time: float
    duration: float | None
    segments: list[SegmentOut]
    status: str
    waypoint_times: list[float]
    info: MethodPlanInfo | Unset = UNSET
    reason: str | Unset = ""
    solver_status: None | str | Unset = UNSET
    torque: None | TorqueOut | Unset = UNSET
    verification: MethodPlanVerificationType0 | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.method_plan_verification_type_0 import MethodPlanVerificationType0
        from ..models.torque_out import TorqueOut

        compute_time = self.compute_time

        duration: float | None
        duration = self.duration

        segments = []
        for segments_item_data in self.segments:
            segments_item = segments_item_data.to_dict()
            segments.append(segments_item)

        status = self.status

        waypoint_times = self.waypoint_times

        info: dict[str, Any] | Unset = UNSET
        if not isinstance(self.info, Unset):
            info = self.info.to_dict()

        reason = self.reason

        solver_status: None | str | Unset
        if isinstance(self.solver_status, Unset):
            solver_status = UNSET
        else:
            solver_status = self.solver_status

        torque: dict[str, Any] | None | Unset
        if isinstance(self.torque, Unset):
            torque = UNSET
        elif isinstance(self.torque, TorqueOut):
            torque = self.torque.to_dict()
        else:
            torque = self.torque

        verification: dict[str, Any] | None | Unset
        if isinstance(self.verification, Unset):
            verification = UNSET
        elif isinstance(self.verification, MethodPlanVerificationType0):
            verification = self.verification.to_dict()
        else:
            verification = self.verification

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "compute_time": compute_time,
                "duration": duration,
                "segments": segments,
                "status": status,
                "waypoint_times": waypoint_times,
            }
        )
        if info is not UNSET:
            field_dict["info"] = info
        if reason is not UNSET:
            field_dict["reason"] = reason
        if solver_status is not UNSET:
            field_dict["solver_status"] = solver_status
        if torque is not UNSET:
            field_dict["torque"] = torque
        if verification is not UNSET:
            field_dict["verification"] = verification

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.method_plan_info import MethodPlanInfo
        from ..models.method_plan_verification_type_0 import MethodPlanVerificationType0
        from ..models.segment_out import SegmentOut
        from ..models.torque_out import TorqueOut

        d = dict(src_dict)
        compute_time = d.pop("compute_time")

        def _parse_duration(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        duration = _parse_duration(d.pop("duration"))

        segments = []
        _segments = d.pop("segments")
        for segments_item_data in _segments:
            segments_item = SegmentOut.from_dict(segments_item_data)

            segments.append(segments_item)

        status = d.pop("status")

        waypoint_times = cast(list[float], d.pop("waypoint_times"))

        _info = d.pop("info", UNSET)
        info: MethodPlanInfo | Unset
        if isinstance(_info, Unset):
            info = UNSET
        else:
            info = MethodPlanInfo.from_dict(_info)

        reason = d.pop("reason", UNSET)

        def _parse_solver_status(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        solver_status = _parse_solver_status(d.pop("solver_status", UNSET))

        def _parse_torque(data: object) -> None | TorqueOut | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                torque_type_0 = TorqueOut.from_dict(data)

                return torque_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | TorqueOut | Unset, data)

        torque = _parse_torque(d.pop("torque", UNSET))

        def _parse_verification(
            data: object,
        ) -> MethodPlanVerificationType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                verification_type_0 = MethodPlanVerificationType0.from_dict(data)

                return verification_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(MethodPlanVerificationType0 | None | Unset, data)

        verification = _parse_verification(d.pop("verification", UNSET))

        method_plan = cls(
            compute_time=compute_time,
            duration=duration,
            segments=segments,
            status=status,
            waypoint_times=waypoint_times,
            info=info,
            reason=reason,
            solver_status=solver_status,
            torque=torque,
            verification=verification,
        )

        method_plan.additional_properties = d
        return method_plan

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
