"""The largest distance of a point set from a polyline, exact and compiled (the
comparison's deviations, ``planners.checks.compare`` via ``checks.deviation``).

``max_p min_m dist(p, segment m)`` with the early break of Taha & Hanbury (2015)
for directed Hausdorff distances: an upper bound per point from a local walk along
the polyline, then the exact distance of the points whose bound exceeds the running
maximum, each scan stopping once a segment is nearer than that maximum. The scans
are best first over bounding boxes of BLOCK segments and of BLOCK such blocks,
skipping every box farther than the nearest segment so far (by a margin beyond the
rounding): the same value as a scan of every segment, in time near linear in the
points and segments. tests/test_compare.py and tests/test_fastpath_verify.py check
it against the all-segments numpy oracle (tests/reference/deviation.py).

Shapes: points (P, d), vertices (V, d); the distance in their units.
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit, njit_inline, on_warm_up


@njit_inline
def _seg_dist2(points: np.ndarray, p: int, a: np.ndarray, d: np.ndarray, dd: np.ndarray,
               m: int) -> float:
    """Squared distance of points[p] to segment a[m] + s d[m], s in [0, 1]."""
    dim = points.shape[1]
    dot = 0.0
    for k in range(dim):
        dot += (points[p, k] - a[m, k]) * d[m, k]
    s = min(max(dot / dd[m], 0.0), 1.0)
    r2 = 0.0
    for k in range(dim):
        r = points[p, k] - a[m, k] - s * d[m, k]
        r2 += r * r
    return r2


#: Segments per block of the pruned scan (a block's bounding box bounds the
#: distance of a point from each of its segments from below).
BLOCK = 32


@njit_inline
def _box_dist2(points: np.ndarray, p: int, lo: np.ndarray, hi: np.ndarray, b: int) -> float:
    """Squared distance of points[p] from box b ([lo[b], hi[b]]), 0 inside."""
    r2 = 0.0
    for k in range(points.shape[1]):
        x = points[p, k]
        r = lo[b, k] - x if x < lo[b, k] else (x - hi[b, k] if x > hi[b, k] else 0.0)
        r2 += r * r
    return r2


@njit_inline
def _nearest2(points: np.ndarray, p: int, a: np.ndarray, d: np.ndarray, dd: np.ndarray,
              lo: np.ndarray, hi: np.ndarray, glo: np.ndarray, ghi: np.ndarray,
              gd: np.ndarray, bd: np.ndarray, margin: float, start: int, upper: float,
              floor: float) -> float:
    """Squared distance of points[p] to its nearest segment, given the squared
    distance ``upper`` to segment ``start``; stops early (returning a value
    <= floor) once some segment is within ``floor``. Best first: groups of BLOCK
    blocks of BLOCK segments by the distance of their boxes (glo/ghi), then a
    group's blocks by theirs (lo/hi); a box farther than the nearest so far by
    more than ``margin`` (a distance: ~450 ulps of the coordinates, beyond the
    rounding of either distance) ends the visit: it cannot hold a segment whose
    computed distance is nearer, so the value is the exact minimum over all
    segments, as a full scan's. ``gd`` (groups,) and ``bd`` (BLOCK,): scratch."""
    n_seg, n_blk, n_grp = a.shape[0], lo.shape[0], glo.shape[0]
    cmin = upper
    bound = (math.sqrt(cmin) + margin) ** 2
    for g in range(n_grp):
        gd[g] = _box_dist2(points, p, glo, ghi, g)
    while True:
        g = _least(gd, n_grp)
        if not gd[g] <= bound:  # (inf: every group visited)
            return cmin
        gd[g] = math.inf
        b0 = g * BLOCK
        nb = min(b0 + BLOCK, n_blk) - b0
        for i in range(nb):
            bd[i] = _box_dist2(points, p, lo, hi, b0 + i)
        while True:
            i = _least(bd, nb)
            if not bd[i] <= bound:
                break
            bd[i] = math.inf
            for m in range((b0 + i) * BLOCK, min((b0 + i + 1) * BLOCK, n_seg)):
                if m == start:
                    continue
                r2 = _seg_dist2(points, p, a, d, dd, m)
                if r2 < cmin:
                    cmin = r2
                    if cmin <= floor:
                        return cmin
                    bound = (math.sqrt(cmin) + margin) ** 2


@njit_inline
def _least(x: np.ndarray, count: int) -> int:
    """The index of the least of x[:count] (the first of equal ones)."""
    best = 0
    for i in range(1, count):
        if x[i] < x[best]:
            best = i
    return best


@njit
def _max_min_dist2(points: np.ndarray, a: np.ndarray, d: np.ndarray,
                   dd: np.ndarray, lo: np.ndarray, hi: np.ndarray, glo: np.ndarray,
                   ghi: np.ndarray, margin: float) -> float:
    """max over points of the squared distance to the nearest segment (exact).

    Pass 1, per point: walk from the previous point's segment to neighbouring
    segments while they are nearer (left first, else right); that local
    minimum is an upper bound. Pass 2: the exact distance of the point with the
    largest bound (usually the answer), then of every point whose bound exceeds
    the running maximum, each scan stopping once it is below that maximum and
    skipping blocks of segments whose boxes are too far (``_nearest2``).
    (Written out in one function: inlined helpers that return tuples or write
    arrays cost 3-4x here.)"""
    n_pts, n_seg = points.shape[0], a.shape[0]
    upper = np.empty(n_pts)
    near = np.empty(n_pts, dtype=np.int64)
    m, top = 0, 0
    for p in range(n_pts):
        best = _seg_dist2(points, p, a, d, dd, m)
        start = m
        while m > 0:
            r2 = _seg_dist2(points, p, a, d, dd, m - 1)
            if r2 >= best:
                break
            best = r2
            m -= 1
        if m == start:
            while m + 1 < n_seg:
                r2 = _seg_dist2(points, p, a, d, dd, m + 1)
                if r2 >= best:
                    break
                best = r2
                m += 1
        upper[p] = best
        near[p] = m
        if best > upper[top]:
            top = p
    gd, bd = np.empty(glo.shape[0]), np.empty(BLOCK)
    cmax = _nearest2(points, top, a, d, dd, lo, hi, glo, ghi, gd, bd, margin, near[top],
                     upper[top], -1.0)
    for p in range(n_pts):
        if upper[p] > cmax and p != top:
            cmin = _nearest2(points, p, a, d, dd, lo, hi, glo, ghi, gd, bd, margin, near[p],
                             upper[p], cmax)
            if cmin > cmax:
                cmax = cmin
    return cmax


@njit
def _blocks(lo_in: np.ndarray, hi_in: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bounding boxes (lo, hi), (ceil(M / BLOCK), d) each, of BLOCK consecutive
    boxes [lo_in, hi_in] (M, d) each (the last block of fewer)."""
    m, dim = lo_in.shape
    blocks = (m + BLOCK - 1) // BLOCK
    lo, hi = np.empty((blocks, dim)), np.empty((blocks, dim))
    for b in range(blocks):
        for k in range(dim):
            x, y = lo_in[b * BLOCK, k], hi_in[b * BLOCK, k]
            for i in range(b * BLOCK + 1, min((b + 1) * BLOCK, m)):
                x, y = min(x, lo_in[i, k]), max(y, hi_in[i, k])
            lo[b, k], hi[b, k] = x, y
    return lo, hi


@njit
def _distance2(points: np.ndarray, v: np.ndarray, a: np.ndarray, d: np.ndarray,
               dd: np.ndarray) -> float:
    """:func:`_max_min_dist2` with the boxes of blocks and of groups of blocks of
    the segments between vertices v (M + 1, d), and the margin: ~450 ulps of the
    coordinates (a computed distance is within ~50 of its value)."""
    lo, hi = _blocks(np.minimum(v[:-1], v[1:]), np.maximum(v[:-1], v[1:]))
    glo, ghi = _blocks(lo, hi)
    margin = 1e-13 * (1.0 + max(np.abs(v).max(), np.abs(points).max()))
    return _max_min_dist2(points, a, d, dd, lo, hi, glo, ghi, margin)


def max_polyline_distance(points: np.ndarray, vertices: np.ndarray) -> float:
    """Largest distance of the points (P, d) from the polyline through vertices
    (V >= 2, d); exact (``compare.max_polyline_distance``'s value)."""
    v = np.ascontiguousarray(vertices, dtype=float)
    a = np.ascontiguousarray(v[:-1])
    d = v[1:] - v[:-1]
    dd = np.maximum(np.einsum("md,md->m", d, d), 1e-300)
    pts = np.ascontiguousarray(points, dtype=float)
    if len(pts) == 0:
        return 0.0
    return math.sqrt(_distance2(pts, v, a, d, dd))


@on_warm_up
def _warm() -> None:
    pts = np.array([[0.0, 1.0, 0.0], [1.0, 2.0, 0.5]])
    max_polyline_distance(pts, np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 1.0, 0.0]]))
