from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="JointHard")


@_attrs_define
class JointHard:
    """Which of a joint's limits are the robot's (hard: a plan request may tighten
    them, never widen them) and which are planning parameters (soft).

        Attributes:
            acceleration (bool):
            effort (bool):
            position (bool):
            velocity (bool):
    """

    acceleration: bool
    effort: bool
    position: bool
    velocity: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        acceleration = self.acceleration

        effort = self.effort

        position = self.position

        velocity = self.velocity

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "acceleration": acceleration,
                "effort": effort,
                "position": position,
                "velocity": velocity,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        acceleration = d.pop("acceleration")

        effort = d.pop("effort")

        position = d.pop("position")

        velocity = d.pop("velocity")

        joint_hard = cls(
            acceleration=acceleration,
            effort=effort,
            position=position,
            velocity=velocity,
        )

        joint_hard.additional_properties = d
        return joint_hard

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
