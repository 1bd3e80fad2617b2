from enum import StrEnum


class PlotPngMethodType0(StrEnum):
    OPTIMAL = "optimal"
    SWITCHING = "switching"
    TOPP = "topp"

    def __str__(self) -> str:
        return str(self.value)
