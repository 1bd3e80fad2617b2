from enum import StrEnum


class ReadyJobWorkers(StrEnum):
    NONE = "none"
    READY = "ready"
    STARTING = "starting"

    def __str__(self) -> str:
        return str(self.value)
