from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="ForwardRequest")


@_attrs_define
class ForwardRequest:
    """
    Attributes:
        q (list[float]):
        robot (str):
        qd (list[float] | None | Unset):
    """

    q: list[float]
    robot: str
    qd: list[float] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        q = self.q

        robot = self.robot

        qd: list[float] | None | Unset
        if isinstance(self.qd, Unset):
            qd = UNSET
        elif isinstance(self.qd, list):
            qd = self.qd

        else:
            qd = self.qd

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "q": q,
                "robot": robot,
            }
        )
        if qd is not UNSET:
            field_dict["qd"] = qd

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        q = cast(list[float], d.pop("q"))

        robot = d.pop("robot")

        def _parse_qd(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                qd_type_0 = cast(list[float], data)

                return qd_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        qd = _parse_qd(d.pop("qd", UNSET))

        forward_request = cls(
            q=q,
            robot=robot,
            qd=qd,
        )

        return forward_request
