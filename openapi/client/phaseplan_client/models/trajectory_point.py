from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="TrajectoryPoint")


@_attrs_define
class TrajectoryPoint:
    """
    Attributes:
        accelerations (list[float]):
        positions (list[float]):
        time_from_start (float):
        velocities (list[float]):
        effort (list[float] | None | Unset): N·m (N: prismatic); with options.dynamics only
    """

    accelerations: list[float]
    positions: list[float]
    time_from_start: float
    velocities: list[float]
    effort: list[float] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        accelerations = self.accelerations

        positions = self.positions

        time_from_start = self.time_from_start

        velocities = self.velocities

        effort: list[float] | None | Unset
        if isinstance(self.effort, Unset):
            effort = UNSET
        elif isinstance(self.effort, list):
            effort = self.effort

        else:
            effort = self.effort

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "accelerations": accelerations,
                "positions": positions,
                "time_from_start": time_from_start,
                "velocities": velocities,
            }
        )
        if effort is not UNSET:
            field_dict["effort"] = effort

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        accelerations = cast(list[float], d.pop("accelerations"))

        positions = cast(list[float], d.pop("positions"))

        time_from_start = d.pop("time_from_start")

        velocities = cast(list[float], d.pop("velocities"))

        def _parse_effort(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                effort_type_0 = cast(list[float], data)

                return effort_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        effort = _parse_effort(d.pop("effort", UNSET))

        trajectory_point = cls(
            accelerations=accelerations,
            positions=positions,
            time_from_start=time_from_start,
            velocities=velocities,
            effort=effort,
        )

        trajectory_point.additional_properties = d
        return trajectory_point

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
