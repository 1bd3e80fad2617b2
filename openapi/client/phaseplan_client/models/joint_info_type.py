from enum import StrEnum


class JointInfoType(StrEnum):
    PRISMATIC = "prismatic"
    REVOLUTE = "revolute"

    def __str__(self) -> str:
        return str(self.value)
