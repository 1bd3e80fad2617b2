from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.joint_info import JointInfo


T = TypeVar("T", bound="RobotInfo")


@_attrs_define
class RobotInfo:
    """
    Attributes:
        dof (int):
        joints (list[JointInfo]):
        name (str):
        source (str):
    """

    dof: int
    joints: list[JointInfo]
    name: str
    source: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        dof = self.dof

        joints = []
        for joints_item_data in self.joints:
            joints_item = joints_item_data.to_dict()
            joints.append(joints_item)

        name = self.name

        source = self.source

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "dof": dof,
                "joints": joints,
                "name": name,
                "source": source,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.joint_info import JointInfo

        d = dict(src_dict)
        dof = d.pop("dof")

        joints = []
        _joints = d.pop("joints")
        for joints_item_data in _joints:
            joints_item = JointInfo.from_dict(joints_item_data)

            joints.append(joints_item)

        name = d.pop("name")

        source = d.pop("source")

        robot_info = cls(
            dof=dof,
            joints=joints,
            name=name,
            source=source,
        )

        robot_info.additional_properties = d
        return robot_info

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
