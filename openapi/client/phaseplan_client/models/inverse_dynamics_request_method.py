from enum import StrEnum


class InverseDynamicsRequestMethod(StrEnum):
    LAGRANGE = "lagrange"
    PINOCCHIO = "pinocchio"
    RECURRENCE = "recurrence"

    def __str__(self) -> str:
        return str(self.value)
