from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.dh_row_type import DHRowType
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.joint_limits_in import JointLimitsIn


T = TypeVar("T", bound="DHRow")


@_attrs_define
class DHRow:
    """One standard DH row, ``A = Rz(theta) Tz(d) Tx(a) Rx(alpha)``, with the
    link's mass (kg), centre of mass (m, link frame) and inertia about the
    centre of mass (kg·m²: 3 principal or 6 = xx, yy, zz, xy, yz, xz).

        Attributes:
            a (float):
            alpha (float):
            d (float):
            com (list[float] | Unset):
            inertia (list[float] | Unset):
            limits (JointLimitsIn | None | Unset):
            mass (float | Unset):  Default: 0.0.
            name (str | Unset):  Default: ''.
            theta (float | Unset):  Default: 0.0.
            type_ (DHRowType | Unset):  Default: DHRowType.REVOLUTE.
    """

    a: float
    alpha: float
    d: float
    com: list[float] | Unset = UNSET
    inertia: list[float] | Unset = UNSET
    limits: JointLimitsIn | Unset | None = UNSET
    mass: float | Unset = 0.0
    name: str | Unset = ""
    theta: float | Unset = 0.0
    type_: DHRowType | Unset = DHRowType.REVOLUTE

    def to_dict(self) -> dict[str, Any]:
        from ..models.joint_limits_in import JointLimitsIn

        a = self.a

        alpha = self.alpha

        d = self.d

        com: list[float] | Unset = UNSET
        if not isinstance(self.com, Unset):
            com = self.com

        inertia: list[float] | Unset = UNSET
        if not isinstance(self.inertia, Unset):
            inertia = self.inertia

        limits: dict[str, Any] | Unset | None
        if isinstance(self.limits, Unset):
            limits = UNSET
        elif isinstance(self.limits, JointLimitsIn):
            limits = self.limits.to_dict()
        else:
            limits = self.limits

        mass = self.mass

        name = self.name

        theta = self.theta

        type_: str | Unset = UNSET
        if not isinstance(self.type_, Unset):
            type_ = self.type_.value

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "a": a,
                "alpha": alpha,
                "d": d,
            }
        )
        if com is not UNSET:
            field_dict["com"] = com
        if inertia is not UNSET:
            field_dict["inertia"] = inertia
        if limits is not UNSET:
            field_dict["limits"] = limits
        if mass is not UNSET:
            field_dict["mass"] = mass
        if name is not UNSET:
            field_dict["name"] = name
        if theta is not UNSET:
            field_dict["theta"] = theta
        if type_ is not UNSET:
            field_dict["type"] = type_

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.joint_limits_in import JointLimitsIn

        d = dict(src_dict)
        a = d.pop("a")

        alpha = d.pop("alpha")

        d = d.pop("d")

        com = cast(list[float], d.pop("com", UNSET))

        inertia = cast(list[float], d.pop("inertia", UNSET))

        def _parse_limits(data: object) -> JointLimitsIn | Unset | None:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                limits_type_0 = JointLimitsIn.from_dict(data)

                return limits_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JointLimitsIn | None | Unset, data)

        limits = _parse_limits(d.pop("limits", UNSET))

        mass = d.pop("mass", UNSET)

        name = d.pop("name", UNSET)

        theta = d.pop("theta", UNSET)

        _type_ = d.pop("type", UNSET)
        type_: DHRowType | Unset
        if isinstance(_type_, Unset):
            type_ = UNSET
        else:
            type_ = DHRowType(_type_)

        dh_row = cls(
            a=a,
            alpha=alpha,
            d=d,
            com=com,
            inertia=inertia,
            limits=limits,
            mass=mass,
            name=name,
            theta=theta,
            type_=type_,
        )

        return dh_row
