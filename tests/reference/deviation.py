"""The numpy statement of the comparison's distances (the test oracle of the
compiled ``planners.checks.deviation`` kernels): the exact distance of points
from a polyline, brute force or pruned with a k-d tree."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

_CHUNK = 512
_BRUTE_PAIRS = 20_000  # points x segments below which every pair is evaluated
_NEIGHBOURS = 16  # candidate segments per point in the pruned search


def _segments(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = vertices[:-1]
    d = vertices[1:] - a
    return a, d, np.maximum(np.einsum("md,md->m", d, d), 1e-300)


def _brute_distance(points: np.ndarray, a: np.ndarray, d: np.ndarray,
                    dd: np.ndarray) -> np.ndarray:
    """Distance (P,) to the nearest of all segments a + s d, s in [0, 1]: (P, M, d) work."""
    out = np.empty(len(points))
    for i in range(0, len(points), _CHUNK):
        x = points[i:i + _CHUNK, None, :] - a[None]
        s = np.clip(np.einsum("pmd,md->pm", x, d) / dd, 0.0, 1.0)
        r = x - s[..., None] * d
        out[i:i + _CHUNK] = np.sqrt(np.min(np.einsum("pmd,pmd->pm", r, r), axis=1))
    return out


def _pruned_distance(points: np.ndarray, a: np.ndarray, d: np.ndarray, dd: np.ndarray,
                     tree: cKDTree | None = None) -> np.ndarray:
    """The same distances as :func:`_brute_distance`, evaluating only the segments
    that can be nearest: with r = distance to the nearest segment midpoint (an upper
    bound, the midpoint lies on its segment) and H the largest half-length, a
    segment nearer than r has its midpoint within r + H. The ``_NEIGHBOURS``
    nearest midpoints (k-d tree ``tree`` over them) are evaluated; points with more
    midpoints inside that radius fall back to every segment, so the result is exact."""
    k = min(_NEIGHBOURS, len(a))
    tree = cKDTree(a + 0.5 * d) if tree is None else tree
    near, idx = tree.query(points, k=k)
    near, idx = near.reshape(len(points), k), idx.reshape(len(points), k)
    radius = (near[:, 0] + 0.5 * np.sqrt(np.max(dd))) * (1.0 + 1e-9) + 1e-15
    x = points[:, None, :] - a[idx]
    s = np.clip(np.einsum("pkd,pkd->pk", x, d[idx]) / dd[idx], 0.0, 1.0)
    r = x - s[..., None] * d[idx]
    out = np.sqrt(np.min(np.einsum("pkd,pkd->pk", r, r), axis=1))
    if k < len(a):
        crowded = near[:, -1] <= radius
        if np.any(crowded):
            out[crowded] = _brute_distance(points[crowded], a, d, dd)
    return out


def polyline_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Distance (P,) from each point (P, d) to the polyline through vertices (V, d).

    Exact (the nearest segment is found, not approximated): small cases compare
    every segment; large ones only the candidates a k-d tree cannot exclude."""
    a, d, dd = _segments(np.asarray(vertices, dtype=float))
    points = np.asarray(points, dtype=float)
    if len(points) * len(a) <= _BRUTE_PAIRS:
        return _brute_distance(points, a, d, dd)
    return _pruned_distance(points, a, d, dd)


def max_polyline_distance(points: np.ndarray, vertices: np.ndarray) -> float:
    """``max(polyline_distance(points, vertices))`` without the exact distance of
    points that cannot be the farthest: each point's distance lies in
    [r - H, r] (r: nearest segment midpoint, H: largest half-length), so only
    points with r >= max(r) - H are measured exactly."""
    a, d, dd = _segments(np.asarray(vertices, dtype=float))
    points = np.asarray(points, dtype=float)
    if len(points) * len(a) <= _BRUTE_PAIRS:
        return float(np.max(_brute_distance(points, a, d, dd)))
    tree = cKDTree(a + 0.5 * d)
    r = tree.query(points)[0]
    top = float(np.max(r))
    keep = r >= top - 0.5 * np.sqrt(np.max(dd)) - (1e-9 * top + 1e-15)
    return float(np.max(_pruned_distance(points[keep], a, d, dd, tree)))
