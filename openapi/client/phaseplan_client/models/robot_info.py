from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.robot_info_origin import RobotInfoOrigin
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.hand_frame import HandFrame
    from ..models.joint_info import JointInfo
    from ..models.robot_info_locked_joints import RobotInfoLockedJoints


T = TypeVar("T", bound="RobotInfo")


@_attrs_define
class RobotInfo:
    """
    Attributes:
        base_link (None | str): URDF: the link the chain starts at (the arm's frame)
        content_hash (str): hash of everything that determines motion and limits (not the name); plans record it as
            robot_hash
        dof (int):
        gravity (list[float]): m/s², in the arm's frame
        hand (HandFrame):
        joints (list[JointInfo]):
        locked_joints (RobotInfoLockedJoints): URDF joints held at a value (rad, m)
        name (str):
        origin (RobotInfoOrigin): builtin, or a user robot from dh or urdf
        source (str): how the arm is modelled: dh or urdf
        created (float | None | Unset): user robots: s since the epoch
        updated (float | None | Unset):
    """

    base_link: None | str
    content_hash: str
    dof: int
    gravity: list[float]
    hand: HandFrame
    joints: list[JointInfo]
    locked_joints: RobotInfoLockedJoints
    name: str
    origin: RobotInfoOrigin
    source: str
    created: float | None | Unset = UNSET
    updated: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        base_link: None | str
        base_link = self.base_link

        content_hash = self.content_hash

        dof = self.dof

        gravity = self.gravity

        hand = self.hand.to_dict()

        joints = []
        for joints_item_data in self.joints:
            joints_item = joints_item_data.to_dict()
            joints.append(joints_item)

        locked_joints = self.locked_joints.to_dict()

        name = self.name

        origin = self.origin.value

        source = self.source

        created: float | None | Unset
        if isinstance(self.created, Unset):
            created = UNSET
        else:
            created = self.created

        updated: float | None | Unset
        if isinstance(self.updated, Unset):
            updated = UNSET
        else:
            updated = self.updated

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "base_link": base_link,
                "content_hash": content_hash,
                "dof": dof,
                "gravity": gravity,
                "hand": hand,
                "joints": joints,
                "locked_joints": locked_joints,
                "name": name,
                "origin": origin,
                "source": source,
            }
        )
        if created is not UNSET:
            field_dict["created"] = created
        if updated is not UNSET:
            field_dict["updated"] = updated

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.hand_frame import HandFrame
        from ..models.joint_info import JointInfo
        from ..models.robot_info_locked_joints import RobotInfoLockedJoints

        d = dict(src_dict)

        def _parse_base_link(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        base_link = _parse_base_link(d.pop("base_link"))

        content_hash = d.pop("content_hash")

        dof = d.pop("dof")

        gravity = cast(list[float], d.pop("gravity"))

        hand = HandFrame.from_dict(d.pop("hand"))

        joints = []
        _joints = d.pop("joints")
        for joints_item_data in _joints:
            joints_item = JointInfo.from_dict(joints_item_data)

            joints.append(joints_item)

        locked_joints = RobotInfoLockedJoints.from_dict(d.pop("locked_joints"))

        name = d.pop("name")

        origin = RobotInfoOrigin(d.pop("origin"))

        source = d.pop("source")

        def _parse_created(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        created = _parse_created(d.pop("created", UNSET))

        def _parse_updated(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        updated = _parse_updated(d.pop("updated", UNSET))

        robot_info = cls(
            base_link=base_link,
            content_hash=content_hash,
            dof=dof,
            gravity=gravity,
            hand=hand,
            joints=joints,
            locked_joints=locked_joints,
            name=name,
            origin=origin,
            source=source,
            created=created,
            updated=updated,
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
