from enum import StrEnum


class DHRowType(StrEnum):
    PRISMATIC = "prismatic"
    REVOLUTE = "revolute"

    def __str__(self) -> str:
        return str(self.value)
