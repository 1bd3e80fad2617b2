from enum import StrEnum


class PlotSvgMethodType0(StrEnum):
    OPTIMAL = "optimal"
    SWITCHING = "switching"
    TOPP = "topp"

    def __str__(self) -> str:
        return str(self.value)
