from enum import StrEnum


class KernelHeaderFormat(StrEnum):
    FIXED = "fixed"
    FLOAT32 = "float32"
    FLOAT64 = "float64"

    def __str__(self) -> str:
        return str(self.value)
