from enum import StrEnum


class BranchInWristType0(StrEnum):
    FLIP = "flip"
    NOFLIP = "noflip"

    def __str__(self) -> str:
        return str(self.value)
