from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.branch_in import BranchIn
    from ..models.hand_pose import HandPose


T = TypeVar("T", bound="WaypointIn")


@_attrs_define
class WaypointIn:
    """A joint waypoint (``q``, ``null`` = free component) or a hand pose;
    ``qd`` omitted = free (start and goal default to rest). A hand waypoint may
    name its IK ``branch`` and ``near``, joint values the solution stays closest
    to (default: the previous waypoint's).

        Attributes:
            branch (BranchIn | None | Unset):
            hand (HandPose | None | Unset):
            near (list[float] | None | Unset):
            q (list[float | None] | None | Unset):
            qd (list[float | None] | None | Unset):
    """

    branch: BranchIn | None | Unset = UNSET
    hand: HandPose | None | Unset = UNSET
    near: list[float] | None | Unset = UNSET
    q: list[float | None] | None | Unset = UNSET
    qd: list[float | None] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.branch_in import BranchIn
        from ..models.hand_pose import HandPose

        branch: dict[str, Any] | None | Unset
        if isinstance(self.branch, Unset):
            branch = UNSET
        elif isinstance(self.branch, BranchIn):
            branch = self.branch.to_dict()
        else:
            branch = self.branch

        hand: dict[str, Any] | None | Unset
        if isinstance(self.hand, Unset):
            hand = UNSET
        elif isinstance(self.hand, HandPose):
            hand = self.hand.to_dict()
        else:
            hand = self.hand

        near: list[float] | None | Unset
        if isinstance(self.near, Unset):
            near = UNSET
        elif isinstance(self.near, list):
            near = self.near

        else:
            near = self.near

        q: list[float | None] | None | Unset
        if isinstance(self.q, Unset):
            q = UNSET
        elif isinstance(self.q, list):
            q = []
            for q_type_0_item_data in self.q:
                q_type_0_item: float | None
                q_type_0_item = q_type_0_item_data
                q.append(q_type_0_item)

        else:
            q = self.q

        qd: list[float | None] | None | Unset
        if isinstance(self.qd, Unset):
            qd = UNSET
        elif isinstance(self.qd, list):
            qd = []
            for qd_type_0_item_data in self.qd:
                qd_type_0_item: float | None
                qd_type_0_item = qd_type_0_item_data
                qd.append(qd_type_0_item)

        else:
            qd = self.qd

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if branch is not UNSET:
            field_dict["branch"] = branch
        if hand is not UNSET:
            field_dict["hand"] = hand
        if near is not UNSET:
            field_dict["near"] = near
        if q is not UNSET:
            field_dict["q"] = q
        if qd is not UNSET:
            field_dict["qd"] = qd

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.branch_in import BranchIn
        from ..models.hand_pose import HandPose

        d = dict(src_dict)

        def _parse_branch(data: object) -> BranchIn | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                branch_type_0 = BranchIn.from_dict(data)

                return branch_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BranchIn | None | Unset, data)

        branch = _parse_branch(d.pop("branch", UNSET))

        def _parse_hand(data: object) -> HandPose | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                hand_type_0 = HandPose.from_dict(data)

                return hand_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(HandPose | None | Unset, data)

        hand = _parse_hand(d.pop("hand", UNSET))

        def _parse_near(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                near_type_0 = cast(list[float], data)

                return near_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        near = _parse_near(d.pop("near", UNSET))

        def _parse_q(data: object) -> list[float | None] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                q_type_0 = []
                _q_type_0 = data
                for q_type_0_item_data in _q_type_0:

                    def _parse_q_type_0_item(data: object) -> float | None:
                        if data is None:
                            return data
                        return cast(float | None, data)

                    q_type_0_item = _parse_q_type_0_item(q_type_0_item_data)

                    q_type_0.append(q_type_0_item)

                return q_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float | None] | None | Unset, data)

        q = _parse_q(d.pop("q", UNSET))

        def _parse_qd(data: object) -> list[float | None] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                qd_type_0 = []
                _qd_type_0 = data
                for qd_type_0_item_data in _qd_type_0:

                    def _parse_qd_type_0_item(data: object) -> float | None:
                        if data is None:
                            return data
                        return cast(float | None, data)

                    qd_type_0_item = _parse_qd_type_0_item(qd_type_0_item_data)

                    qd_type_0.append(qd_type_0_item)

                return qd_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float | None] | None | Unset, data)

        qd = _parse_qd(d.pop("qd", UNSET))

        waypoint_in = cls(
            branch=branch,
            hand=hand,
            near=near,
            q=q,
            qd=qd,
        )

        return waypoint_in
