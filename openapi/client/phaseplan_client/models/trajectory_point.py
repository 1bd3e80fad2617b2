from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="TrajectoryPoint")


@_attrs_define
class TrajectoryPoint:
    """
    Attributes:
        accelerations (list[float]):
        positions (list[float]):
        time_from_start (float):
        velocities (list[float]):
    """

    accelerations: list[float]
    positions: list[float]
    time_from_start: float
    velocities: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        accelerations = self.accelerations

        positions = self.positions

        time_from_start = self.time_from_start

        velocities = self.velocities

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

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        accelerations = cast(list[float], d.pop("accelerations"))

        positions = cast(list[float], d.pop("positions"))

        time_from_start = d.pop("time_from_start")

        velocities = cast(list[float], d.pop("velocities"))

        trajectory_point = cls(
            accelerations=accelerations,
            positions=positions,
            time_from_start=time_from_start,
            velocities=velocities,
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
