"""The controllers' names and one-line summaries, and the servo's default motion:
what ``phaseplan servo --help`` lists, importable without the controllers
themselves (``servo.methods`` is the registry; a test keeps the two equal)."""

from __future__ import annotations

SUMMARY: dict[str, str] = {
    "exact": "computed torque, the full recurrence compiled to C every step (default)",
    "exact-interpreted": "the same on the interpreted numpy recurrence (reference)",
    "typical": "first-order correction from a stored typical trajectory; full "
               "evaluation when not nearby",
    "paul": "Paul's D, E per plan segment (no dynamics in the loop)",
    "paul-interval": "Paul's D, E every 10 ms of the plan",
    "predictor-corrector": "exact terms per segment and when the error grows, "
                           "path-length prediction between",
    "extrapolation": "D, E extrapolated in path length from the last two evaluations",
    "pd-gravity": "independent-joint PD with gravity compensation",
    "linearised": "the recurrence without the velocity terms",
    "fixed-point": "the exact controller on the Q16 fixed-point recurrence",
    "kernel-fixed": "the exact controller on the exported fixed-point C kernel",
    "kernel-float32": "the exact controller on the exported float32 C kernel",
    "joint-locking": "exact, with still hand joints locked (zero flags)",
    "open-loop": "all forces precomputed along the plan, no feedback",
}
ALIASES: dict[str, str] = {"exact-fast": "exact"}

#: What the servo runs when no request is given.
DEFAULT_MOTION = ("a seeded (seed 0) rest-to-rest switching plan between two points: the "
                  "start q0 = middle of each joint range + U(-0.2, 0.2) x half the range, "
                  "the goal q0 + U(-0.5, 0.5) rad (or m) per joint, clipped to the limits")


def describe() -> str:
    """One line per controller name (aliases last)."""
    lines = [f"  {name:<20} {text}" for name, text in SUMMARY.items()]
    return "\n".join(lines + [f"  {a:<20} alias of {b}" for a, b in ALIASES.items()])
