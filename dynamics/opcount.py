"""Operation counts of the two formulations, produced by RUNNING them on the
counting backend (:class:`dynamics.counting.Counting`) — never by a formula.

What is counted (see ``ops.py`` for the table): general 4x4 products, 4x4 sums,
scalings, traces tr(A Bᵀ) (16 mults + 15 adds each), scalar operations, and the
dense scalar totals (a product is 64 mults + 48 adds: no use is made of the
constant bottom row of homogeneous matrices). Products by a signed-selector
constant (the paper's Q for every DH joint: Q·X moves and negates rows) are
``shuffles`` and cost nothing. Products and sums with a known zero or identity
(the paper's zero flags: V_0 = P_0 = L_0 = 0, W_0 = I, locked joints) are skipped.

Measured for a 6-link DH arm (Puma 560 or Stanford; ``phaseplan opcount``):

Recurrence: **49** products against the paper's 51. Per link j ≥ 2 (j = 1 is
free: W_0 = I, V_0 = P_0 = L_0 = 0): U_jj 5, U_ji (i < j) 15, P_j 5, L_j 2·5
(L_{j-1} A_j and the combined (2q̇V_{j-1} + q̇²W_{j-1}Q_j)(Q_j A_j)), W_j 4 and
V_j 4 (W_6 and V_6 feed nothing and are not formed), plus 6 products
N_j = (P_j + L_j) J_j. The paper's 51 is consistent with the same scheme that
also forms W_6 and V_6 (49 + 2); writing the L term unfactored, as two
products, would give 5 more (54 without W_6, V_6).

Uicker/Kahn: **952** products with each term tr(U J Uᵀ) formed as one product
U J and a trace of a product; 1484 when the second product (U J)·Uᵀ is formed in
full before its trace (``triple_products``), 1687 when, in addition, the
products by Q count as full products. The paper's "about 2000" is of this
order; it depends on such choices (and perhaps on sharing nothing between the
forces F_i), which the paper does not state. The ratio to the recurrence is
19x (952/49) to 34x (1687/49); the paper says ~40x (2000/51).

With the three hand joints locked (q̇ = q̈ = 0, their forces not computed): the
recurrence drops to 34 products, Uicker/Kahn to 332.

URDF arms: a joint whose frame origin is off its axis has Q_j = p Q_axis p⁻¹
with a translation column — not a selector — so Q_j·X counts as a full product
(UR5: 57 recurrence products, 1062 Uicker/Kahn; Panda, 7 joints: 74 and 1925).

Newton–Euler reference (Hollerbach 1980, for comparison only): 150n − 48
multiplications and 131n − 48 additions (852 and 738 at n = 6); the
recurrence's dense totals are ~3900 and ~3200, Uicker/Kahn's ~71000 and ~55000.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from dynamics import lagrange, recurrence
from dynamics.counting import Counting
from dynamics.model import Arm

KEYS = ("matrix_products", "matrix_sums", "matrix_scalings", "traces", "shuffles",
        "transforms", "trig", "scalar_multiplications", "scalar_additions")


def _state(arm: Arm, locked: frozenset[int]) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(7)
    q = rng.uniform(arm.min_position, arm.max_position)
    qd, qdd = rng.uniform(0.1, 1.0, (2, arm.dof))
    for i in locked:
        qd[i] = qdd[i] = 0.0
    return q, qd, qdd


def _tally(c: Counting) -> dict[str, int]:
    return {k: int(c.tally.get(k, 0)) for k in KEYS}


def newton_euler(n: int) -> dict[str, int]:
    """Hollerbach's (1980) count for a recursive Newton–Euler formulation."""
    return {"scalar_multiplications": 150 * n - 48, "scalar_additions": 131 * n - 48}


def counts(arm: Arm, locked: Iterable[int] = (), *, shuffle_as_product: bool = False,
           triple_products: bool = False) -> dict[str, Any]:
    """Operation counts for one evaluation of the joint forces of ``arm``:
    ``{"recurrence": {...}, "lagrange": {...}, "terms": {...} (Paul's D and E by
    the recurrence), "paul_servo": {...} (τ = D q̈ + E given D, E),
    "newton_euler": {...} (Hollerbach's formula, for reference), "dof", "locked"}``.
    ``locked``: 0-based joint indices (InvalidRequest at /locked outside 0..n-1)."""
    lock = recurrence.locked_set(arm, locked)
    q, qd, qdd = _state(arm, lock)
    rec = Counting(shuffle_as_product)
    recurrence.torques(arm, q, qd, qdd, ops=rec, locked=lock)
    lag = Counting(shuffle_as_product)
    lagrange.torques(arm, q, qd, qdd, ops=lag, locked=lock, triple_products=triple_products)
    terms = Counting(shuffle_as_product)
    recurrence.terms(arm, q, qd, ops=terms)
    n = arm.dof
    return {"dof": n, "locked": sorted(lock),
            "recurrence": _tally(rec), "lagrange": _tally(lag), "terms": _tally(terms),
            "paul_servo": {"scalar_multiplications": n * n, "scalar_additions": n * n},
            "newton_euler": newton_euler(n)}


def format_table(table: dict[str, Any]) -> str:
    """A markdown table of ``counts(...)`` output (one column per method)."""
    cols = ["recurrence", "lagrange", "terms", "paul_servo", "newton_euler"]
    heads = ["recurrence", "Uicker/Kahn", "D,E (Paul)", "D q̈ + E", "Newton–Euler (ref.)"]
    lines = [f"n = {table['dof']}, locked = {table['locked']}", "",
             "| operation | " + " | ".join(heads) + " |",
             "|---|" + "---:|" * len(cols)]
    for key in KEYS:
        cells = [str(table[c][key]) if key in table[c] else "–" for c in cols]
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    rec, lag = table["recurrence"]["matrix_products"], table["lagrange"]["matrix_products"]
    if rec:
        lines += ["", f"Uicker/Kahn / recurrence, 4x4 products: {lag / rec:.1f}x"]
    return "\n".join(lines)
