from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.trajectory_header_effort_type_0 import TrajectoryHeaderEffortType0

T = TypeVar("T", bound="TrajectoryHeader")


@_attrs_define
class TrajectoryHeader:
    """Where the samples come from: the stored plan, its method, the time base.

    Attributes:
        dt (float): sample period, s
        duration (float): s; the last point's time_from_start
        effort (None | TrajectoryHeaderEffortType0): how effort was computed: the recurrence at every sample (the plan's
            robot with its payload), Paul's D q̈ + E of each segment's start (the robot has changed since), or null: no
            effort (the plan was made without options.dynamics)
        joint_names (list[str]):
        method (str):
        plan_id (str):
        robot (str):
        robot_hash (None | str):
        time_base (str):
    """

    dt: float
    duration: float
    effort: None | TrajectoryHeaderEffortType0
    joint_names: list[str]
    method: str
    plan_id: str
    robot: str
    robot_hash: None | str
    time_base: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        dt = self.dt

        duration = self.duration

        effort: None | str
        if isinstance(self.effort, TrajectoryHeaderEffortType0):
            effort = self.effort.value
        else:
            effort = self.effort

        joint_names = self.joint_names

        method = self.method

        plan_id = self.plan_id

        robot = self.robot

        robot_hash: None | str
        robot_hash = self.robot_hash

        time_base = self.time_base

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "dt": dt,
                "duration": duration,
                "effort": effort,
                "joint_names": joint_names,
                "method": method,
                "plan_id": plan_id,
                "robot": robot,
                "robot_hash": robot_hash,
                "time_base": time_base,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        dt = d.pop("dt")

        duration = d.pop("duration")

        def _parse_effort(data: object) -> None | TrajectoryHeaderEffortType0:
            if data is None:
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                effort_type_0 = TrajectoryHeaderEffortType0(data)

                return effort_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | TrajectoryHeaderEffortType0, data)

        effort = _parse_effort(d.pop("effort"))

        joint_names = cast(list[str], d.pop("joint_names"))

        method = d.pop("method")

        plan_id = d.pop("plan_id")

        robot = d.pop("robot")

        def _parse_robot_hash(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        robot_hash = _parse_robot_hash(d.pop("robot_hash"))

        time_base = d.pop("time_base")

        trajectory_header = cls(
            dt=dt,
            duration=duration,
            effort=effort,
            joint_names=joint_names,
            method=method,
            plan_id=plan_id,
            robot=robot,
            robot_hash=robot_hash,
            time_base=time_base,
        )

        trajectory_header.additional_properties = d
        return trajectory_header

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
