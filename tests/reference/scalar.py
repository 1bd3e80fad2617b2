"""The compiled scalar phase-plane kernels (``planners.switching.profile``) applied
to broadcast arrays, row by row: what the tests compare with the vectorised numpy
reference ``tests/reference/phase.py`` bit for bit. Test-only."""

from __future__ import annotations

import numpy as np

from planners.jit import njit
from planners.switching.profile import min_time_gap, profile
from tests.reference.phase import Profile


@njit
def _min_time_gap_rows(args: np.ndarray) -> np.ndarray:
    """min_time_gap on every row of ``args`` (N, 8) -> (N, 3)."""
    out = np.empty((args.shape[0], 3))
    for i in range(args.shape[0]):
        a = args[i]
        out[i, 0], out[i, 1], out[i, 2] = min_time_gap(a[0], a[1], a[2], a[3], a[4], a[5],
                                                        a[6], a[7])
    return out


@njit
def _profile_rows(args: np.ndarray) -> np.ndarray:
    """profile on every row of ``args`` (N, 9) -> (N, 6)."""
    out = np.empty((args.shape[0], 6))
    for i in range(args.shape[0]):
        a = args[i]
        p = profile(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8])
        for j in range(6):
            out[i, j] = p[j]
    return out


def _rows(*arrays: np.ndarray) -> tuple[tuple[int, ...], np.ndarray]:
    """The arrays broadcast to one shape (...) and stacked as rows (N, len(arrays))."""
    arrs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
    return arrs[0].shape, np.stack([a.ravel() for a in arrs], axis=-1)


def min_time_gap_arrays(x0: np.ndarray, v0: np.ndarray, x1: np.ndarray, v1: np.ndarray,
                 vmin: np.ndarray, vmax: np.ndarray, amin: np.ndarray,
                 amax: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t_min, gap_lo, gap_hi), arrays (...) broadcast, by the compiled scalar kernel."""
    shape, rows = _rows(x0, v0, x1, v1, vmin, vmax, amin, amax)
    out = _min_time_gap_rows(rows).reshape(*shape, 3)
    return out[..., 0], out[..., 1], out[..., 2]


def profiles(T: np.ndarray, x0: np.ndarray, v0: np.ndarray, x1: np.ndarray, v1: np.ndarray,
             vmin: np.ndarray, vmax: np.ndarray, amin: np.ndarray,
             amax: np.ndarray) -> Profile:
    """``phase.profile`` for arrays broadcast to one shape (...), by
    :func:`profile` per element."""
    shape, rows = _rows(T, x0, v0, x1, v1, vmin, vmax, amin, amax)
    out = _profile_rows(rows).reshape(*shape, 6)
    return Profile(*(out[..., i] for i in range(6)))
