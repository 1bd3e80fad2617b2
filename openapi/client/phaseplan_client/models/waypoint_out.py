from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.branch_out import BranchOut


T = TypeVar("T", bound="WaypointOut")


@_attrs_define
class WaypointOut:
    """One waypoint as planned: ``q`` (rad or m), ``qd`` (/s) at time ``t`` (s) of
    ``method``'s plan (the switching plan's, else the first ok plan's; without a
    plan: the request's values, null where free, and ``t`` null); ``free_q``,
    ``free_qd``: the joints whose value the planner chose; ``branch``: the IK branch
    of a hand waypoint (null for joint waypoints and arms without branches).

        Attributes:
            branch (BranchOut | None):
            free_q (list[int]):
            free_qd (list[int]):
            hand (bool):
            method (None | str):
            q (list[float | None]):
            qd (list[float | None]):
            t (float | None):
    """

    branch: BranchOut | None
    free_q: list[int]
    free_qd: list[int]
    hand: bool
    method: None | str
    q: list[float | None]
    qd: list[float | None]
    t: float | None
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.branch_out import BranchOut

        branch: dict[str, Any] | None
        if isinstance(self.branch, BranchOut):
            branch = self.branch.to_dict()
        else:
            branch = self.branch

        free_q = self.free_q

        free_qd = self.free_qd

        hand = self.hand

        method: None | str
        method = self.method

        q = []
        for q_item_data in self.q:
            q_item: float | None
            q_item = q_item_data
            q.append(q_item)

        qd = []
        for qd_item_data in self.qd:
            qd_item: float | None
            qd_item = qd_item_data
            qd.append(qd_item)

        t: float | None
        t = self.t

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "branch": branch,
                "free_q": free_q,
                "free_qd": free_qd,
                "hand": hand,
                "method": method,
                "q": q,
                "qd": qd,
                "t": t,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.branch_out import BranchOut

        d = dict(src_dict)

        def _parse_branch(data: object) -> BranchOut | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                branch_type_0 = BranchOut.from_dict(data)

                return branch_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BranchOut | None, data)

        branch = _parse_branch(d.pop("branch"))

        free_q = cast(list[int], d.pop("free_q"))

        free_qd = cast(list[int], d.pop("free_qd"))

        hand = d.pop("hand")

        def _parse_method(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        method = _parse_method(d.pop("method"))

        q = []
        _q = d.pop("q")
        for q_item_data in _q:

            def _parse_q_item(data: object) -> float | None:
                if data is None:
                    return data
                return cast(float | None, data)

            q_item = _parse_q_item(q_item_data)

            q.append(q_item)

        qd = []
        _qd = d.pop("qd")
        for qd_item_data in _qd:

            def _parse_qd_item(data: object) -> float | None:
                if data is None:
                    return data
                return cast(float | None, data)

            qd_item = _parse_qd_item(qd_item_data)

            qd.append(qd_item)

        def _parse_t(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        t = _parse_t(d.pop("t"))

        waypoint_out = cls(
            branch=branch,
            free_q=free_q,
            free_qd=free_qd,
            hand=hand,
            method=method,
            q=q,
            qd=qd,
            t=t,
        )

        waypoint_out.additional_properties = d
        return waypoint_out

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
