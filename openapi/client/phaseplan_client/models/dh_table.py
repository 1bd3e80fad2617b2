from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.dh_row import DHRow


T = TypeVar("T", bound="DHTable")


@_attrs_define
class DHTable:
    """
    Attributes:
        rows (list[DHRow]):
        gravity (list[float] | Unset):
        tool (list[float] | list[list[float]] | None | Unset): hand point offset (3,) m or 4x4 hand frame in the last
            link
    """

    rows: list[DHRow]
    gravity: list[float] | Unset = UNSET
    tool: list[float] | list[list[float]] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        rows = []
        for rows_item_data in self.rows:
            rows_item = rows_item_data.to_dict()
            rows.append(rows_item)

        gravity: list[float] | Unset = UNSET
        if not isinstance(self.gravity, Unset):
            gravity = self.gravity

        tool: list[float] | list[list[float]] | None | Unset
        if isinstance(self.tool, Unset):
            tool = UNSET
        elif isinstance(self.tool, list):
            tool = self.tool

        elif isinstance(self.tool, list):
            tool = []
            for tool_type_1_item_data in self.tool:
                tool_type_1_item = tool_type_1_item_data

                tool.append(tool_type_1_item)

        else:
            tool = self.tool

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "rows": rows,
            }
        )
        if gravity is not UNSET:
            field_dict["gravity"] = gravity
        if tool is not UNSET:
            field_dict["tool"] = tool

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.dh_row import DHRow

        d = dict(src_dict)
        rows = []
        _rows = d.pop("rows")
        for rows_item_data in _rows:
            rows_item = DHRow.from_dict(rows_item_data)

            rows.append(rows_item)

        gravity = cast(list[float], d.pop("gravity", UNSET))

        def _parse_tool(data: object) -> list[float] | list[list[float]] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                tool_type_0 = cast(list[float], data)

                return tool_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, list):
                    raise TypeError()
                tool_type_1 = []
                _tool_type_1 = data
                for tool_type_1_item_data in _tool_type_1:
                    tool_type_1_item = cast(list[float], tool_type_1_item_data)

                    tool_type_1.append(tool_type_1_item)

                return tool_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | list[list[float]] | None | Unset, data)

        tool = _parse_tool(d.pop("tool", UNSET))

        dh_table = cls(
            rows=rows,
            gravity=gravity,
            tool=tool,
        )

        return dh_table
