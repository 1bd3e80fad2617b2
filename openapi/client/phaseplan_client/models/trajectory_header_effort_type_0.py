from enum import StrEnum


class TrajectoryHeaderEffortType0(StrEnum):
    RECURRENCE = "recurrence"
    SEGMENT_TERMS = "segment_terms"

    def __str__(self) -> str:
        return str(self.value)
