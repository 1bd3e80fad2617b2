from enum import StrEnum


class RobotInfoOrigin(StrEnum):
    BUILTIN = "builtin"
    DH = "dh"
    URDF = "urdf"

    def __str__(self) -> str:
        return str(self.value)
