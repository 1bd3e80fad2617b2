from enum import StrEnum


class PlotSvgKind(StrEnum):
    PHASE = "phase"
    TIME = "time"

    def __str__(self) -> str:
        return str(self.value)
