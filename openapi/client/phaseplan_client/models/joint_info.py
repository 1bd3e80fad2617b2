from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.joint_info_type import JointInfoType

if TYPE_CHECKING:
    from ..models.joint_hard import JointHard


T = TypeVar("T", bound="JointInfo")


@_attrs_define
class JointInfo:
    """
    Attributes:
        continuous (bool): no position limits (URDF continuous): min/max_position is a soft box
        hard (JointHard): Which of a joint's limits are the robot's (hard: a plan request may tighten
            them, never widen them) and which are planning parameters (soft).
        max_acceleration (float):
        max_effort (float):
        max_position (float):
        max_velocity (float):
        min_position (float):
        name (str):
        type_ (JointInfoType):
    """

    continuous: bool
    hard: JointHard
    max_acceleration: float
    max_effort: float
    max_position: float
    max_velocity: float
    min_position: float
    name: str
    type_: JointInfoType
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        continuous = self.continuous

        hard = self.hard.to_dict()

        max_acceleration = self.max_acceleration

        max_effort = self.max_effort

        max_position = self.max_position

        max_velocity = self.max_velocity

        min_position = self.min_position

        name = self.name

        type_ = self.type_.value

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "continuous": continuous,
                "hard": hard,
                "max_acceleration": max_acceleration,
                "max_effort": max_effort,
                "max_position": max_position,
                "max_velocity": max_velocity,
                "min_position": min_position,
                "name": name,
                "type": type_,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.joint_hard import JointHard

        d = dict(src_dict)
        continuous = d.pop("continuous")

        hard = JointHard.from_dict(d.pop("hard"))

        max_acceleration = d.pop("max_acceleration")

        max_effort = d.pop("max_effort")

        max_position = d.pop("max_position")

        max_velocity = d.pop("max_velocity")

        min_position = d.pop("min_position")

        name = d.pop("name")

        type_ = JointInfoType(d.pop("type"))

        joint_info = cls(
            continuous=continuous,
            hard=hard,
            max_acceleration=max_acceleration,
            max_effort=max_effort,
            max_position=max_position,
            max_velocity=max_velocity,
            min_position=min_position,
            name=name,
            type_=type_,
        )

        joint_info.additional_properties = d
        return joint_info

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
