from enum import StrEnum


class PlanOptionsToppPath(StrEnum):
    LINEAR = "linear"
    SPLINE = "spline"

    def __str__(self) -> str:
        return str(self.value)
