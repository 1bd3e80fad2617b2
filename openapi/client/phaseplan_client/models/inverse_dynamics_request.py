from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..models.inverse_dynamics_request_method import InverseDynamicsRequestMethod
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.payload import Payload


T = TypeVar("T", bound="InverseDynamicsRequest")


@_attrs_define
class InverseDynamicsRequest:
    """
    Attributes:
        q (list[float]):
        qd (list[float]):
        qdd (list[float]):
        robot (str):
        method (InverseDynamicsRequestMethod | Unset):  Default: InverseDynamicsRequestMethod.RECURRENCE.
        payload (None | Payload | Unset):
    """

    q: list[float]
    qd: list[float]
    qdd: list[float]
    robot: str
    method: InverseDynamicsRequestMethod | Unset = (
        InverseDynamicsRequestMethod.RECURRENCE
    )
    payload: None | Payload | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.payload import Payload

        q = self.q

        qd = self.qd

        qdd = self.qdd

        robot = self.robot

        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method.value

        payload: dict[str, Any] | None | Unset
        if isinstance(self.payload, Unset):
            payload = UNSET
        elif isinstance(self.payload, Payload):
            payload = self.payload.to_dict()
        else:
            payload = self.payload

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "q": q,
                "qd": qd,
                "qdd": qdd,
                "robot": robot,
            }
        )
        if method is not UNSET:
            field_dict["method"] = method
        if payload is not UNSET:
            field_dict["payload"] = payload

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.payload import Payload

        d = dict(src_dict)
        q = cast(list[float], d.pop("q"))

        qd = cast(list[float], d.pop("qd"))

        qdd = cast(list[float], d.pop("qdd"))

        robot = d.pop("robot")

        _method = d.pop("method", UNSET)
        method: InverseDynamicsRequestMethod | Unset
        if isinstance(_method, Unset):
            method = UNSET
        else:
            method = InverseDynamicsRequestMethod(_method)

        def _parse_payload(data: object) -> None | Payload | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                payload_type_0 = Payload.from_dict(data)

                return payload_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Payload | Unset, data)

        payload = _parse_payload(d.pop("payload", UNSET))

        inverse_dynamics_request = cls(
            q=q,
            qd=qd,
            qdd=qdd,
            robot=robot,
            method=method,
            payload=payload,
        )

        return inverse_dynamics_request
