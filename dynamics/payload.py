"""The payload: updating the hand link's J (section IV, "The payload").

(1) :func:`from_inertia` — a known mass, centre of mass and inertia.
(2) :func:`from_dimensions` — mass and longest dimension with a stated shape
    model; :func:`negligible` applies the paper's rule that small light objects
    can be ignored (a ping-pong ball: nothing; a small block: its mass only).
(3) :func:`identify` — discovery: the torques are linear in the 10 inertial
    parameters π of the last link, τ = τ_arm(q, q̇, q̈) + Y(q, q̇, q̈) π.
    ``regressor`` builds Y from the recurrence's own quantities (U_ni and
    M_n = P_n + L_n = d²W_n/dt² of the last link): the payload adds
    tr(U_ni (M_n J(π))ᵀ) − g U_ni J(π) e4 to F_i, linear in J(π).
    :func:`excitation` applies small canonical forces at the wrist joints to a
    simulated arm and observes the accelerations; least squares gives π.

Parameters π, in the last link's frame: (m, m·cx, m·cy, m·cz, Ixx, Iyy, Izz,
Ixy, Ixz, Iyz), the inertia tensor entries about the link-frame ORIGIN
(kg, kg·m, kg·m²).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from dynamics import ops as O
from dynamics import recurrence
from dynamics.errors import InvalidModel, InvalidRequest
from dynamics.model import Arm, Body

PARAMETERS = ("m", "mcx", "mcy", "mcz", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")
_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


def inertia_tensor(inertia: object, pointer: str = "/payload/inertia") -> np.ndarray:
    """The 3x3 inertia tensor (kg·m²) of the documented forms: 3 principal moments
    (xx, yy, zz), 6 values (xx, yy, zz, xy, yz, xz) or a 3x3 matrix. Any other shape
    raises InvalidModel at ``pointer`` with the number of values given."""
    values = np.asarray(inertia, dtype=float)
    if values.shape == (3, 3):
        return values
    if values.shape == (3,):
        return np.diag(values)
    if values.shape == (6,):
        xx, yy, zz, xy, yz, xz = values
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    raise InvalidModel(f"inertia takes 3 values (principal moments), 6 (xx, yy, zz, xy, "
                       f"yz, xz) or a 3x3 matrix, got shape {list(values.shape)}",
                       pointer=pointer, field="inertia", shape=list(values.shape))


def from_inertia(mass: float, com: object, inertia: object, name: str = "payload", *,
                 pointer: str = "/payload") -> Body:
    """A payload of ``mass`` (kg), centre of mass ``com`` (3,) in the last link's
    frame (m) and inertia about its centre of mass (kg·m²: 3 principal moments, 6
    values xx, yy, zz, xy, yz, xz, or 3x3: :func:`inertia_tensor`). Raises
    InvalidModel at ``pointer``/<field> (the payload's place in the request)."""
    tensor = inertia_tensor(inertia, f"{pointer}/inertia")
    try:
        return Body(mass, np.asarray(com, float), tensor, name=name)
    except InvalidModel as exc:  # Body names its model place 'links/<name>/<field>'
        fld = exc.pointer.rsplit("/", 1)[-1]
        raise InvalidModel(exc.message.split(": ", 1)[-1], pointer=f"{pointer}/{fld}",
                           **exc.values) from None


def from_dimensions(mass: float, longest_dimension: float, shape: str = "point", *,
                    com: object = (0.0, 0.0, 0.0), axis: object = (0.0, 0.0, 1.0),
                    name: str = "payload") -> Body:
    """A payload from its mass (kg) and longest dimension L (m).

    ``shape``: ``"point"`` — a point mass (inertia 0); ``"rod"`` — a thin uniform
    rod of length L along ``axis``: m L²/12 about perpendicular axes, 0 along it;
    ``"block"`` — a uniform cube of side L, m L²/6 about every axis (an upper
    bound for any block whose longest dimension is L)."""
    if not (np.isfinite(longest_dimension) and longest_dimension >= 0):
        raise InvalidRequest(f"longest_dimension must be >= 0, got {longest_dimension}",
                             pointer="/payload/longest_dimension", value=longest_dimension)
    length2 = float(longest_dimension) ** 2
    if shape == "point":
        inertia = np.zeros((3, 3))
    elif shape == "rod":
        a = np.asarray(axis, float)
        a = a / np.linalg.norm(a)
        inertia = mass * length2 / 12.0 * (np.eye(3) - np.outer(a, a))
    elif shape == "block":
        inertia = mass * length2 / 6.0 * np.eye(3)
    else:
        raise InvalidRequest(f"unknown payload shape {shape!r} (point, rod, block)",
                             pointer="/payload/shape", value=shape)
    return Body(mass, np.asarray(com, float), inertia, name=name)


def torque_change(arm: Arm, payload: Body, samples: int = 64, seed: int = 0) -> float:
    """max over joints and sampled states of |Δτ_j| / max_effort_j, where Δτ is
    the change the payload makes at rest (q̇ = 0) under full accelerations
    q̈ = ±max_acceleration (random signs), q uniform in the position box
    (clipped to ±π). Gravity and inertia both count."""
    rng = np.random.default_rng(seed)
    lo, hi = np.clip(arm.min_position, -np.pi, np.pi), np.clip(arm.max_position, -np.pi, np.pi)
    q = rng.uniform(lo, hi, (samples, arm.dof))
    qdd = rng.choice([-1.0, 1.0], (samples, arm.dof)) * arm.max_acceleration
    qd = np.zeros_like(q)
    delta = regressor(arm, q, qd, qdd) @ parameters(payload)
    return float(np.max(np.abs(delta) / arm.max_effort))


def negligible(arm: Arm, payload: Body, threshold: float = 0.01) -> bool:
    """True when the payload changes no joint force by ``threshold`` (default
    1 %) of that joint's effort limit (see :func:`torque_change`)."""
    return torque_change(arm, payload) < threshold


def parameters(body: Body) -> np.ndarray:
    """π (10,) of a body (see module doc)."""
    i_o = body.inertia_about_origin()
    return np.concatenate([[body.mass], body.mass * body.com, [i_o[a, b] for a, b in _PAIRS]])


def _basis() -> np.ndarray:
    """E_p = dJ/dπ_p, (10, 4, 4)."""
    out = np.zeros((10, 4, 4))
    out[0, 3, 3] = 1.0
    for k in range(3):
        out[1 + k, k, 3] = out[1 + k, 3, k] = 1.0
    for p, (a, b) in enumerate(_PAIRS):
        i_o = np.zeros((3, 3))
        i_o[a, b] = i_o[b, a] = 1.0
        out[4 + p, :3, :3] = 0.5 * np.trace(i_o) * np.eye(3) - i_o
    return out


def regressor(arm: Arm, q: object, qd: object, qdd: object) -> np.ndarray:
    """Y (..., n, 10): the forces a payload π on the last link adds, Y π, at
    states (..., n). Built from the recurrence's U_ni and M_n (exact, linear)."""
    q, qd, qdd = (arm.check_q(x, f) for x, f in ((q, "q"), (qd, "qd"), (qdd, "qdd")))
    sw = recurrence.sweep(arm, q, qd, qdd, O.NUMPY)
    n = arm.dof
    batch = np.broadcast_shapes(q.shape, qd.shape, qdd.shape)[:-1]
    u = np.stack([np.broadcast_to(sw.u[n - 1][i], (*batch, 4, 4)) for i in range(n)], axis=-3)
    m = O.NUMPY.add(sw.p[n - 1], sw.lacc[n - 1])
    e = _basis()
    m = np.zeros((*batch, 4, 4)) if m is O.ZERO else m
    inertial = np.einsum("...iab,...pab->...ip", u, np.einsum("...ac,pcb->...pab", m, e))
    gravity = np.einsum("a,...iab,pb->...ip", arm.gravity_h(), u, e[:, :, 3])
    return inertial - gravity


class Samples(NamedTuple):
    """Observed states and applied forces, each (K, n)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray


ForwardDynamics = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def excitation(arm: Arm, q0: object, simulate: ForwardDynamics, *,
               joints: tuple[int, ...] | None = None, fraction: float = 0.05,
               qd0: object | None = None) -> Samples:
    """Apply small canonical forces and observe accelerations.

    At each pose in ``q0`` ((n,) or (P, n)), with velocities ``qd0`` (default
    0), the known arm model's own holding force τ_0 = τ_arm(q, q̇, 0) is
    applied alone and then plus/minus ``fraction`` of the effort limit on each
    of ``joints`` in turn (default: the last three, the wrist). ``simulate(q,
    qd, tau) -> qdd`` is the real arm (with its unknown payload)."""
    q0 = np.atleast_2d(arm.check_q(q0, "q0"))
    qd0 = np.zeros_like(q0) if qd0 is None else np.broadcast_to(arm.check_q(qd0, "qd0"),
                                                                 q0.shape)
    joints = tuple(range(max(0, arm.dof - 3), arm.dof)) if joints is None else joints
    if any(not 0 <= j < arm.dof for j in joints):
        raise InvalidRequest(f"joints must be in 0..{arm.dof - 1}", pointer="/joints",
                             value=list(joints))
    qs, qds, qdds, taus = [], [], [], []
    for q, qd in zip(q0, qd0, strict=True):
        hold = recurrence.torques(arm, q, qd, np.zeros(arm.dof))
        kicks = [np.zeros(arm.dof)]
        for j in joints:
            for sign in (1.0, -1.0):
                kick = np.zeros(arm.dof)
                kick[j] = sign * fraction * arm.max_effort[j]
                kicks.append(kick)
        for kick in kicks:
            tau = hold + kick
            qs.append(q)
            qds.append(qd)
            qdds.append(np.asarray(simulate(q, qd, tau), float))
            taus.append(tau)
    return Samples(np.array(qs), np.array(qds), np.array(qdds), np.array(taus))


def identify_parameters(arm: Arm, samples: Samples) -> tuple[np.ndarray, int]:
    """Least-squares π (10,) of the payload on the last link and the rank of
    the stacked regressor (10 = every parameter identified)."""
    y = regressor(arm, samples.q, samples.qd, samples.qdd).reshape(-1, 10)
    rhs = (samples.tau - recurrence.torques(arm, samples.q, samples.qd, samples.qdd)).ravel()
    scale = np.maximum(np.linalg.norm(y, axis=0), 1e-300)
    sol, _, rank, _ = np.linalg.lstsq(y / scale, rhs, rcond=None)
    return sol / scale, int(rank)


def body_from_parameters(pi: np.ndarray, name: str = "payload") -> Body:
    """The Body with parameters π, projected onto physical values (mass >= 0,
    principal moments about the centre of mass >= 0) when noise broke them."""
    pi = np.asarray(pi, float)
    mass = max(float(pi[0]), 0.0)
    com = pi[1:4] / mass if mass > 0 else np.zeros(3)
    i_o = np.zeros((3, 3))
    for value, (a, b) in zip(pi[4:], _PAIRS, strict=True):
        i_o[a, b] = i_o[b, a] = value
    inertia = i_o - mass * (float(com @ com) * np.eye(3) - np.outer(com, com))
    w, v = np.linalg.eigh(0.5 * (inertia + inertia.T))
    inertia = (v * np.maximum(w, 0.0)) @ v.T
    return Body(mass, com, inertia, name=name, strict=False)


def identify(arm: Arm, q: object, qd: object, qdd: object, tau: object) -> Body:
    """The payload on the last link that best explains applied forces ``tau``
    and observed states (each (K, n)), by least squares (see module doc)."""
    samples = Samples(*(np.atleast_2d(arm.check_q(x, f)) for x, f in
                        ((q, "q"), (qd, "qd"), (qdd, "qdd"), (tau, "tau"))))
    pi, rank = identify_parameters(arm, samples)
    if rank < 10:
        raise InvalidRequest(f"the samples identify only {rank} of 10 payload parameters; "
                             "excite more poses", pointer="/samples", rank=rank)
    return body_from_parameters(pi)
