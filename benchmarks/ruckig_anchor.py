"""The machine anchor of issue 16: Ruckig's ``calculate()`` (6 DOF, two points,
second order: no jerk limit, from Python), measured in the same run. The figures
of the issue are for a machine where it takes ``REFERENCE_US``; machines differ
up to 4x, so absolute times are also given scaled by REFERENCE_US / measured.
"""

from __future__ import annotations

from benchmarks.timing import median_us

REFERENCE_US = 1.2


def calculate_us() -> float | None:
    """Median µs of one ``Ruckig.calculate`` (None when ruckig is not installed)."""
    try:
        from ruckig import InputParameter, Ruckig, Trajectory
    except ImportError:
        return None
    n = 6
    otg, inp, traj = Ruckig(n), InputParameter(n), Trajectory(n)
    inp.current_position = [0.0] * n
    inp.target_position = [1.0, 0.5, -0.3, 0.2, 0.1, 0.7]
    inp.max_velocity = [2.0] * n
    inp.max_acceleration = [5.0] * n
    inp.max_jerk = [float("inf")] * n  # second order
    return median_us(lambda: otg.calculate(inp, traj), number=2000, repeat=9)


def scale(measured: float | None) -> float:
    """The factor that turns a time measured here into the reference machine's."""
    return 1.0 if not measured else REFERENCE_US / measured


def line(measured: float | None) -> str:
    """One sentence stating the anchor for a results section."""
    if measured is None:
        return "Ruckig not installed: absolute times are unscaled."
    return (f"Anchor: Ruckig `calculate()` (6 DOF, two points, 2nd order, from Python) "
            f"{measured:.3g} µs here; the issue's machine takes {REFERENCE_US} µs, so "
            f"'scaled' times are × {scale(measured):.3g}.")
