from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..models.dh_row_type import DHRowType
from ..types import UNSET, Unset

T = TypeVar("T", bound="DHRow")


@_attrs_define
class DHRow:
    """One standard DH row, ``A = Rz(theta) Tz(d) Tx(a) Rx(alpha)`` (the joint
    value adds to theta, or to d if prismatic), with the link's mass (kg),
    centre of mass (m, link frame), inertia about the centre of mass (kg·m²:
    [Ixx, Iyy, Izz] or 3x3) and the joint's limits. Omitted = the library's
    default (docs/service.md).

        Attributes:
            a (float | Unset):  Default: 0.0.
            alpha (float | Unset):  Default: 0.0.
            com (list[float] | None | Unset):
            d (float | Unset):  Default: 0.0.
            inertia (list[float] | list[list[float]] | None | Unset):
            mass (float | None | Unset):
            max_acceleration (float | None | Unset):
            max_effort (float | None | Unset):
            max_position (float | None | Unset):
            max_velocity (float | None | Unset):
            min_position (float | None | Unset):
            name (None | str | Unset):
            theta (float | Unset):  Default: 0.0.
            type_ (DHRowType | Unset):  Default: DHRowType.REVOLUTE.
    """

    a: float | Unset = 0.0
    alpha: float | Unset = 0.0
    com: list[float] | None | Unset = UNSET
    d: float | Unset = 0.0
    inertia: list[float] | list[list[float]] | None | Unset = UNSET
    mass: float | None | Unset = UNSET
    max_acceleration: float | None | Unset = UNSET
    max_effort: float | None | Unset = UNSET
    max_position: float | None | Unset = UNSET
    max_velocity: float | None | Unset = UNSET
    min_position: float | None | Unset = UNSET
    name: None | str | Unset = UNSET
    theta: float | Unset = 0.0
    type_: DHRowType | Unset = DHRowType.REVOLUTE

    def to_dict(self) -> dict[str, Any]:
        a = self.a

        alpha = self.alpha

        com: list[float] | None | Unset
        if isinstance(self.com, Unset):
            com = UNSET
        elif isinstance(self.com, list):
            com = self.com

        else:
            com = self.com

        d = self.d

        inertia: list[float] | list[list[float]] | None | Unset
        if isinstance(self.inertia, Unset):
            inertia = UNSET
        elif isinstance(self.inertia, list):
            inertia = self.inertia

        elif isinstance(self.inertia, list):
            inertia = []
            for inertia_type_1_item_data in self.inertia:
                inertia_type_1_item = inertia_type_1_item_data

                inertia.append(inertia_type_1_item)

        else:
            inertia = self.inertia

        mass: float | None | Unset
        if isinstance(self.mass, Unset):
            mass = UNSET
        else:
            mass = self.mass

        max_acceleration: float | None | Unset
        if isinstance(self.max_acceleration, Unset):
            max_acceleration = UNSET
        else:
            max_acceleration = self.max_acceleration

        max_effort: float | None | Unset
        if isinstance(self.max_effort, Unset):
            max_effort = UNSET
        else:
            max_effort = self.max_effort

        max_position: float | None | Unset
        if isinstance(self.max_position, Unset):
            max_position = UNSET
        else:
            max_position = self.max_position

        max_velocity: float | None | Unset
        if isinstance(self.max_velocity, Unset):
            max_velocity = UNSET
        else:
            max_velocity = self.max_velocity

        min_position: float | None | Unset
        if isinstance(self.min_position, Unset):
            min_position = UNSET
        else:
            min_position = self.min_position

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        theta = self.theta

        type_: str | Unset = UNSET
        if not isinstance(self.type_, Unset):
            type_ = self.type_.value

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if a is not UNSET:
            field_dict["a"] = a
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if com is not UNSET:
            field_dict["com"] = com
        if d is not UNSET:
            field_dict["d"] = d
        if inertia is not UNSET:
            field_dict["inertia"] = inertia
        if mass is not UNSET:
            field_dict["mass"] = mass
        if max_acceleration is not UNSET:
            field_dict["max_acceleration"] = max_acceleration
        if max_effort is not UNSET:
            field_dict["max_effort"] = max_effort
        if max_position is not UNSET:
            field_dict["max_position"] = max_position
        if max_velocity is not UNSET:
            field_dict["max_velocity"] = max_velocity
        if min_position is not UNSET:
            field_dict["min_position"] = min_position
        if name is not UNSET:
            field_dict["name"] = name
        if theta is not UNSET:
            field_dict["theta"] = theta
        if type_ is not UNSET:
            field_dict["type"] = type_

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        a = d.pop("a", UNSET)

        alpha = d.pop("alpha", UNSET)

        def _parse_com(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                com_type_0 = cast(list[float], data)

                return com_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        com = _parse_com(d.pop("com", UNSET))

        d = d.pop("d", UNSET)

        def _parse_inertia(
            data: object,
        ) -> list[float] | list[list[float]] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                inertia_type_0 = cast(list[float], data)

                return inertia_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, list):
                    raise TypeError()
                inertia_type_1 = []
                _inertia_type_1 = data
                for inertia_type_1_item_data in _inertia_type_1:
                    inertia_type_1_item = cast(list[float], inertia_type_1_item_data)

                    inertia_type_1.append(inertia_type_1_item)

                return inertia_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | list[list[float]] | None | Unset, data)

        inertia = _parse_inertia(d.pop("inertia", UNSET))

        def _parse_mass(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        mass = _parse_mass(d.pop("mass", UNSET))

        def _parse_max_acceleration(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_acceleration = _parse_max_acceleration(d.pop("max_acceleration", UNSET))

        def _parse_max_effort(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_effort = _parse_max_effort(d.pop("max_effort", UNSET))

        def _parse_max_position(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_position = _parse_max_position(d.pop("max_position", UNSET))

        def _parse_max_velocity(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_velocity = _parse_max_velocity(d.pop("max_velocity", UNSET))

        def _parse_min_position(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        min_position = _parse_min_position(d.pop("min_position", UNSET))

        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))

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
            com=com,
            d=d,
            inertia=inertia,
            mass=mass,
            max_acceleration=max_acceleration,
            max_effort=max_effort,
            max_position=max_position,
            max_velocity=max_velocity,
            min_position=min_position,
            name=name,
            theta=theta,
            type_=type_,
        )

        return dh_row
