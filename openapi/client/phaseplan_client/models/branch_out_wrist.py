from enum import StrEnum


class BranchOutWrist(StrEnum):
    FLIP = "flip"
    NOFLIP = "noflip"

    def __str__(self) -> str:
        return str(self.value)
