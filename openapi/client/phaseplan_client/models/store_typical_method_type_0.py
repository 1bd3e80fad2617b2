from enum import StrEnum


class StoreTypicalMethodType0(StrEnum):
    OPTIMAL = "optimal"
    SWITCHING = "switching"
    TOPP = "topp"

    def __str__(self) -> str:
        return str(self.value)
