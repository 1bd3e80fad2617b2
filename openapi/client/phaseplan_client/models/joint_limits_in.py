from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="JointLimitsIn")


@_attrs_define
class JointLimitsIn:
    """
    Attributes:
        max_acceleration (float):
        max_effort (float):
        max_position (float):
        max_velocity (float):
        min_position (float):
    """

    max_acceleration: float
    max_effort: float
    max_position: float
    max_velocity: float
    min_position: float

    def to_dict(self) -> dict[str, Any]:
        max_acceleration = self.max_acceleration

        max_effort = self.max_effort

        max_position = self.max_position

        max_velocity = self.max_velocity

        min_position = self.min_position

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "max_acceleration": max_acceleration,
                "max_effort": max_effort,
                "max_position": max_position,
                "max_velocity": max_velocity,
                "min_position": min_position,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        max_acceleration = d.pop("max_acceleration")

        max_effort = d.pop("max_effort")

        max_position = d.pop("max_position")

        max_velocity = d.pop("max_velocity")

        min_position = d.pop("min_position")

        joint_limits_in = cls(
            max_acceleration=max_acceleration,
            max_effort=max_effort,
            max_position=max_position,
            max_velocity=max_velocity,
            min_position=min_position,
        )

        return joint_limits_in
