"""Stored typical trajectories (the paper, section IV: "storing typical
(stereotyped) trajectories with precomputed values or partials").

Along a *typical* trajectory, at K knots (times t_k, states q_k, q̇_k), Paul's
terms of the recurrence and their partial derivatives are computed once:

    D_k = D(q_k)                     (K, n, n)   kg·m²
    E_k = E(q_k, q̇_k)                (K, n)      N·m
    dD_dq[k, i, j, m] = ∂D_ij/∂q_m   (K, n, n, n)
    dE_dq[k, i, m]    = ∂E_i/∂q_m    (K, n, n)
    dE_dqd[k, i, m]   = ∂E_i/∂q̇_m    (K, n, n)

(CasADi automatic differentiation of the recurrence on SX symbols; the tests
check them against central finite differences of Pinocchio's M(q) and
nonlinear effects). A servo following a *different, nearby* motion gets its
torque for its actual state (q, q̇) and commanded q̈ from the nearest knot k by
the first-order correction

    τ ≈ (D_k + dD_dq_k·δq) q̈ + E_k + dE_dq_k·δq + dE_dqd_k·δq̇,
    δq = q − q_k, δq̇ = q̇ − q̇_k,

n³ + 4n² multiply-adds (6 joints: 360) instead of a full evaluation (the
recurrence: 3871 multiplications and 3162 additions, ``phaseplan opcount``).

"Nearby" is a state distance: ``distance = max_i max(|δq_i| / radius_q,
|δq̇_i| / radius_qd)``, so a state is nearby when every joint is within
``radius_q`` (rad or m) and ``radius_qd`` (rad/s or m/s) of the knot; beyond
(distance > 1) the servo falls back to a full evaluation. The defaults
(:data:`RADIUS_Q`, :data:`RADIUS_QD`) and the knot spacing (:data:`SPACING`)
were chosen from the measurements in ``benchmarks/bench_servo.py`` (section
"Typical trajectories"): see docs/servo.md.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics import recurrence
from dynamics.cache import arm_cache
from dynamics.errors import InvalidRequest
from dynamics.model import Arm

#: Knot spacing along the typical trajectory, s.
SPACING = 0.02
#: "Nearby": every joint within this of the knot (rad or m; rad/s or m/s).
RADIUS_Q = 0.1
RADIUS_QD = 1.0
#: Most knots stored for one trajectory (a 40 s motion at the default spacing).
MAX_KNOTS = 2000
FIELDS = ("times", "q", "qd", "D", "E", "dD_dq", "dE_dq", "dE_dqd")
#: The fields' names in stored documents (JSON): Paul's D is the joint-space
#: inertia, E the bias forces (velocity and gravity terms).
STORED = {"times": "times", "q": "q", "qd": "qd", "D": "inertia", "E": "bias",
          "dD_dq": "inertia_dq", "dE_dq": "bias_dq", "dE_dqd": "bias_dqd"}


@dataclass(frozen=True, eq=False)
class TypicalTerms:
    """D, E and their partials at the knots of one typical trajectory (see the
    module doc for shapes and units). ``arm_hash`` is the arm's content hash."""

    times: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    D: np.ndarray
    E: np.ndarray
    dD_dq: np.ndarray
    dE_dq: np.ndarray
    dE_dqd: np.ndarray
    spacing: float
    arm_hash: str
    radius_q: float = RADIUS_Q
    radius_qd: float = RADIUS_QD

    @property
    def knots(self) -> int:
        return int(self.times.shape[0])

    @property
    def dof(self) -> int:
        return int(self.q.shape[1])

    def distance(self, q: np.ndarray, qd: np.ndarray, knots: slice = slice(None)) -> np.ndarray:
        """The state distance (dimensionless, module doc) of (q, q̇) (n,) to each
        knot in ``knots``: (K',)."""
        dq = np.abs(self.q[knots] - q).max(axis=1) / self.radius_q
        dv = np.abs(self.qd[knots] - qd).max(axis=1) / self.radius_qd
        return np.maximum(dq, dv)

    def torque(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
               order: int = 1) -> np.ndarray:
        """τ (n,) at (q, q̇, q̈) from knot ``k``: the first-order correction
        (``order=1``) or knot k's D, E as they are (``order=0``)."""
        if order == 0:
            return self.D[k] @ qdd + self.E[k]
        dq, dv = q - self.q[k], qd - self.qd[k]
        d = self.D[k] + self.dD_dq[k] @ dq
        return d @ qdd + self.E[k] + self.dE_dq[k] @ dq + self.dE_dqd[k] @ dv

    def to_arrays(self) -> dict[str, Any]:
        """Every field as plain values (arrays as nested lists) under its
        :data:`STORED` name, for storage."""
        out: dict[str, Any] = {STORED[f]: getattr(self, f).tolist() for f in FIELDS}
        out.update(spacing=self.spacing, arm_hash=self.arm_hash, radius_q=self.radius_q,
                   radius_qd=self.radius_qd, knots=self.knots, dof=self.dof)
        return out


def from_arrays(data: Mapping[str, Any]) -> TypicalTerms:
    """A :class:`TypicalTerms` from :meth:`TypicalTerms.to_arrays`'s fields
    (shapes checked; raises InvalidRequest naming the field)."""
    arrays = {f: np.asarray(data[STORED[f]], dtype=float) for f in FIELDS}
    k, n = arrays["q"].shape if arrays["q"].ndim == 2 else (0, 0)
    shapes = {"times": (k,), "q": (k, n), "qd": (k, n), "D": (k, n, n), "E": (k, n),
              "dD_dq": (k, n, n, n), "dE_dq": (k, n, n), "dE_dqd": (k, n, n)}
    for f, shape in shapes.items():
        if arrays[f].shape != shape or k == 0:
            raise InvalidRequest(f"typical terms: {STORED[f]} has shape "
                                 f"{list(arrays[f].shape)}, expected {list(shape)}",
                                 pointer=f"/{STORED[f]}")
    return TypicalTerms(**arrays, spacing=float(data["spacing"]), arm_hash=str(data["arm_hash"]),
                        radius_q=float(data.get("radius_q", RADIUS_Q)),
                        radius_qd=float(data.get("radius_qd", RADIUS_QD)))


@arm_cache(32)
def partials_function(arm: Arm) -> Any:
    """``casadi.Function`` (q, q̇) -> (D, E, ∂vec(D)/∂q, ∂E/∂q, ∂E/∂q̇) built by
    automatic differentiation of the recurrence on SX symbols (vec: column
    major); cached per arm content (:mod:`dynamics.cache`)."""
    import casadi as ca

    n = arm.dof
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    d, e = recurrence.terms(arm, q, qd, ops=recurrence.O.casadi_ops())
    return ca.Function("typical_partials", [q, qd],
                       [d, e, ca.jacobian(ca.vec(d), q), ca.jacobian(e, q), ca.jacobian(e, qd)])


def partials(arm: Arm, q: np.ndarray, qd: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """D (K, n, n), E (K, n), ∂D/∂q (K, n, n, n), ∂E/∂q (K, n, n), ∂E/∂q̇ (K, n, n)
    at K states (q, q̇ of shape (K, n))."""
    q, qd = np.atleast_2d(arm.check_q(q, "q")), np.atleast_2d(arm.check_q(qd, "qd"))
    k, n = q.shape
    outs = [np.asarray(o) for o in partials_function(arm).map(k)(q.T, qd.T)]
    d = outs[0].reshape(n, k, n).transpose(1, 0, 2)
    e = outs[1].T
    # ∂vec(D)/∂q mapped: (n², n·K); row i + j·n is D_ij (column major)
    dd = outs[2].reshape(n, n, k, n).transpose(2, 1, 0, 3)  # [k, i, j, m]
    de_q = outs[3].reshape(n, k, n).transpose(1, 0, 2)
    de_qd = outs[4].reshape(n, k, n).transpose(1, 0, 2)
    return d, e, dd, de_q, de_qd


def knot_times(duration: float, spacing: float = SPACING) -> np.ndarray:
    """Knot times (K,) from 0 to ``duration`` s inclusive, at most ``spacing``
    apart (the end is always a knot). Raises InvalidRequest beyond MAX_KNOTS."""
    if not spacing > 0:
        raise InvalidRequest(f"spacing must be positive, got {spacing}", pointer="/spacing",
                             value=spacing)
    count = max(int(np.ceil(duration / spacing - 1e-9)), 1) + 1
    if count > MAX_KNOTS:
        raise InvalidRequest(f"{count} knots at spacing {spacing} s exceed {MAX_KNOTS}",
                             pointer="/spacing", value=spacing, limit=MAX_KNOTS)
    return np.linspace(0.0, duration, count)


def build(arm: Arm, times: np.ndarray, q: np.ndarray, qd: np.ndarray,
          spacing: float = SPACING) -> TypicalTerms:
    """The typical terms at the knots ``times`` (K,) with states q, q̇ (K, n)."""
    d, e, dd, de_q, de_qd = partials(arm, q, qd)
    return TypicalTerms(np.asarray(times, float), np.asarray(q, float), np.asarray(qd, float),
                        d, e, dd, de_q, de_qd, float(spacing), arm.content_hash)


def along(arm: Arm, duration: float, state_at: Callable[[np.ndarray], tuple[Any, Any]],
          spacing: float = SPACING) -> TypicalTerms:
    """The typical terms of a motion of ``duration`` s whose state (q, q̇), each
    (K, n), at times (K,) is ``state_at(times)``: knots ``spacing`` s apart
    (:func:`knot_times`), the last one at rest (q̇ = 0, as the motion ends)."""
    times = knot_times(duration, spacing)
    q, qd = (np.array(x, dtype=float) for x in state_at(times))
    qd[-1] = 0.0
    return build(arm, times, q, qd, spacing)
