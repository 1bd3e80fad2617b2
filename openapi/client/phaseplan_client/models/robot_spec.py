from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.dh_table import DHTable
    from ..models.robot_spec_locked_joints_type_0 import RobotSpecLockedJointsType0
    from ..models.robot_spec_max_acceleration_type_1 import (
        RobotSpecMaxAccelerationType1,
    )


T = TypeVar("T", bound="RobotSpec")


@_attrs_define
class RobotSpec:
    """A user arm: exactly one of ``dh`` (a DH table) or ``urdf`` (URDF text); the
    chain options apply to ``urdf`` only.

        Attributes:
            base_link (None | str | Unset): urdf: the link the arm stands on; its frame is the arm's frame (hand
                coordinates, gravity). Default: the root link
            dh (DHTable | None | Unset):
            locked_joints (None | RobotSpecLockedJointsType0 | Unset): urdf: moving joints held at a value (rad or m), e.g.
                fingers; a mimic joint follows its locked leader
            max_acceleration (list[float] | None | RobotSpecMaxAccelerationType1 | Unset): urdf: rad/s² or m/s² per moving
                joint, a list in chain order or {joint: value} (soft limits; default: velocity limit / 0.25 s)
            tool_link (None | str | Unset): urdf: the hand frame. Default: the child link of the last moving joint
            urdf (None | str | Unset):
    """

    base_link: None | str | Unset = UNSET
    dh: DHTable | None | Unset = UNSET
    locked_joints: None | RobotSpecLockedJointsType0 | Unset = UNSET
    max_acceleration: list[float] | None | RobotSpecMaxAccelerationType1 | Unset = UNSET
    tool_link: None | str | Unset = UNSET
    urdf: None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.dh_table import DHTable
        from ..models.robot_spec_locked_joints_type_0 import RobotSpecLockedJointsType0
        from ..models.robot_spec_max_acceleration_type_1 import (
            RobotSpecMaxAccelerationType1,
        )

        base_link: None | str | Unset
        if isinstance(self.base_link, Unset):
            base_link = UNSET
        else:
            base_link = self.base_link

        dh: dict[str, Any] | None | Unset
        if isinstance(self.dh, Unset):
            dh = UNSET
        elif isinstance(self.dh, DHTable):
            dh = self.dh.to_dict()
        else:
            dh = self.dh

        locked_joints: dict[str, Any] | None | Unset
        if isinstance(self.locked_joints, Unset):
            locked_joints = UNSET
        elif isinstance(self.locked_joints, RobotSpecLockedJointsType0):
            locked_joints = self.locked_joints.to_dict()
        else:
            locked_joints = self.locked_joints

        max_acceleration: dict[str, Any] | list[float] | None | Unset
        if isinstance(self.max_acceleration, Unset):
            max_acceleration = UNSET
        elif isinstance(self.max_acceleration, list):
            max_acceleration = self.max_acceleration

        elif isinstance(self.max_acceleration, RobotSpecMaxAccelerationType1):
            max_acceleration = self.max_acceleration.to_dict()
        else:
            max_acceleration = self.max_acceleration

        tool_link: None | str | Unset
        if isinstance(self.tool_link, Unset):
            tool_link = UNSET
        else:
            tool_link = self.tool_link

        urdf: None | str | Unset
        if isinstance(self.urdf, Unset):
            urdf = UNSET
        else:
            urdf = self.urdf

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if base_link is not UNSET:
            field_dict["base_link"] = base_link
        if dh is not UNSET:
            field_dict["dh"] = dh
        if locked_joints is not UNSET:
            field_dict["locked_joints"] = locked_joints
        if max_acceleration is not UNSET:
            field_dict["max_acceleration"] = max_acceleration
        if tool_link is not UNSET:
            field_dict["tool_link"] = tool_link
        if urdf is not UNSET:
            field_dict["urdf"] = urdf

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.dh_table import DHTable
        from ..models.robot_spec_locked_joints_type_0 import RobotSpecLockedJointsType0
        from ..models.robot_spec_max_acceleration_type_1 import (
            RobotSpecMaxAccelerationType1,
        )

        d = dict(src_dict)

        def _parse_base_link(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        base_link = _parse_base_link(d.pop("base_link", UNSET))

        def _parse_dh(data: object) -> DHTable | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                dh_type_0 = DHTable.from_dict(data)

                return dh_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(DHTable | None | Unset, data)

        dh = _parse_dh(d.pop("dh", UNSET))

        def _parse_locked_joints(
            data: object,
        ) -> None | RobotSpecLockedJointsType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                locked_joints_type_0 = RobotSpecLockedJointsType0.from_dict(data)

                return locked_joints_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RobotSpecLockedJointsType0 | Unset, data)

        locked_joints = _parse_locked_joints(d.pop("locked_joints", UNSET))

        def _parse_max_acceleration(
            data: object,
        ) -> list[float] | None | RobotSpecMaxAccelerationType1 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                max_acceleration_type_0 = cast(list[float], data)

                return max_acceleration_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                max_acceleration_type_1 = RobotSpecMaxAccelerationType1.from_dict(data)

                return max_acceleration_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(
                list[float] | None | RobotSpecMaxAccelerationType1 | Unset, data
            )

        max_acceleration = _parse_max_acceleration(d.pop("max_acceleration", UNSET))

        def _parse_tool_link(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        tool_link = _parse_tool_link(d.pop("tool_link", UNSET))

        def _parse_urdf(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        urdf = _parse_urdf(d.pop("urdf", UNSET))

        robot_spec = cls(
            base_link=base_link,
            dh=dh,
            locked_joints=locked_joints,
            max_acceleration=max_acceleration,
            tool_link=tool_link,
            urdf=urdf,
        )

        return robot_spec
