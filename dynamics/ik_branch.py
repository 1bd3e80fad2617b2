"""The paper's arm/elbow/wrist choices of a decoupled arm's inverse (8 branches).

An arm with the decoupled geometry (``ik_closed``: joints 1 and 2 meet in the
shoulder point O, joints 4-6 in the wrist point W) reaches a hand pose in up
to 2 x 2 x 2 ways. Each solution q is labelled by three signs, computed from
its own geometry (base frame, the axes at q):

* ``arm``: ``"right"`` when increasing q2 moves the wrist along +a1 (the
  joint-1 axis), i.e. ``(a2 x (W - O)) . a1 > 0``, else ``"left"``;
* ``elbow``: ``"up"`` when the elbow (the joint-3 axis, at its motion frame's
  origin E) lies on the upper side of the shoulder-wrist line: with
  d = a2 x (W - O) (the wrist's direction of motion for increasing q2, in the
  arm plane, perpendicular to W - O) turned upwards, n = sign(d . a1) d,
  ``(E - O) . n > 0``; else ``"down"``. An arm whose joint 3 is prismatic (the
  Stanford arm: the boom runs along the shoulder-wrist line) has no elbow
  choice (None);
* ``wrist``: ``"noflip"`` when ``(a4 x a5) . a6 >= 0``, else ``"flip"`` (the
  two wrist solutions differ by q4 + pi, -q5, q6 + pi, which reverses a5).

A :class:`Branch` names any of the three (None: either); :func:`classify`
labels solutions; :func:`select` keeps the solutions on a branch. Arms without
the closed form have no branches (:func:`classify` returns None).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass

import numpy as np

from dynamics import ik_closed
from dynamics.errors import InvalidRequest
from dynamics.kinematics import link_frames
from dynamics.model import Arm

CHOICES: dict[str, tuple[str, str]] = {"arm": ("right", "left"), "elbow": ("up", "down"),
                                       "wrist": ("noflip", "flip")}


@dataclass(frozen=True)
class Branch:
    """A choice of IK branch: each of ``arm`` ("right"/"left"), ``elbow``
    ("up"/"down"), ``wrist`` ("noflip"/"flip") or None (either)."""

    arm: str | None = None
    elbow: str | None = None
    wrist: str | None = None

    def __post_init__(self) -> None:
        for key, allowed in CHOICES.items():
            value = getattr(self, key)
            if value is not None and value not in allowed:
                raise InvalidRequest(f"branch {key} must be one of {list(allowed)}, got "
                                     f"{value!r}", pointer=f"/branch/{key}", value=str(value),
                                     allowed=list(allowed))

    def matches(self, other: Branch) -> bool:
        """Every choice named here equals ``other``'s."""
        return all(getattr(self, k) in (None, getattr(other, k)) for k in CHOICES)

    def as_dict(self) -> dict[str, str | None]:
        return asdict(self)

    @staticmethod
    def from_mapping(raw: Mapping[str, object]) -> Branch:
        """A branch from ``{"arm"?, "elbow"?, "wrist"?}``; unknown keys are refused."""
        for key in raw:
            if key not in CHOICES:
                raise InvalidRequest(f"unknown branch choice {key!r} (expected one of "
                                     f"{list(CHOICES)})", pointer=f"/branch/{key}")
        return Branch(**{k: None if v is None else str(v) for k, v in raw.items()})


def _axes(arm: Arm, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points and unit directions of every joint axis at q (k, n): (k, n, 3) each."""
    w = link_frames(arm, q)
    frames = np.stack([w[:, i] @ j.placement for i, j in enumerate(arm.joints)], axis=1)
    axes = np.stack([j.axis for j in arm.joints])  # (n, 3)
    dirs = np.einsum("knij,nj->kni", frames[..., :3, :3], axes)
    return frames[..., :3, 3], dirs


def _closest_on_first(p1: np.ndarray, d1: np.ndarray, p2: np.ndarray,
                      d2: np.ndarray) -> np.ndarray:
    """The point of line 1 (k, 3) closest to line 2 (non-parallel lines)."""
    w = p1 - p2
    b = np.sum(d1 * d2, -1)
    s = (b * np.sum(d2 * w, -1) - np.sum(d1 * w, -1)) / (1.0 - b * b)
    return p1 + s[:, None] * d1


def classify_signs(arm: Arm, q: np.ndarray) -> np.ndarray:
    """The three signs (k, 3) of solutions q (k, 6) of a decoupled arm: +1 for
    the first name of each choice in :data:`CHOICES` (right, up, noflip), -1 for
    the second, 0 for no choice (the elbow of a prismatic joint 3)."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    pts, dirs = _axes(arm, q)
    a1, a2, a4, a5, a6 = (dirs[:, i] for i in (0, 1, 3, 4, 5))
    shoulder = _closest_on_first(pts[:, 0], a1, pts[:, 1], a2)
    wrist = _closest_on_first(pts[:, 3], a4, pts[:, 4], a5)
    reach = wrist - shoulder
    d = ik_closed.cross(a2, reach)
    s_arm = np.sum(d * a1, -1)
    s_elbow = np.sign(s_arm) * np.sum(d * (pts[:, 2] - shoulder), -1)
    s_wrist = np.sum(ik_closed.cross(a4, a5) * a6, -1)
    elbow = np.where(s_elbow > 0, 1, -1) * (0 if arm.prismatic[2] else 1)
    return np.stack([np.where(s_arm > 0, 1, -1), elbow, np.where(s_wrist >= 0, 1, -1)],
                    axis=-1)


def _name(key: str, sign: int) -> str | None:
    return None if sign == 0 else CHOICES[key][0 if sign > 0 else 1]


def classify(arm: Arm, q: np.ndarray) -> Branch | None:
    """The branch of one solution q (n,), or None for an arm without the closed form."""
    if ik_closed.decoupled(arm) is None:
        return None
    signs = classify_signs(arm, np.asarray(q, dtype=float)[None])[0]
    return Branch(*(_name(k, s) for k, s in zip(CHOICES, signs, strict=True)))


def select(arm: Arm, solutions: Sequence[np.ndarray], branch: Branch) -> list[np.ndarray]:
    """The solutions (in their order) on ``branch``; InvalidRequest at ``/branch``
    for an arm without branches."""
    if ik_closed.decoupled(arm) is None:
        raise InvalidRequest(f"{arm.name} has no closed-form inverse, so no arm/elbow/wrist "
                             "branches: give 'near' (joint values to stay close to) instead",
                             pointer="/branch", robot=arm.name)
    if branch.elbow is not None and arm.prismatic[2]:
        raise InvalidRequest(f"{arm.name} has no elbow choice (joint 3 is prismatic): "
                             "leave 'elbow' out", pointer="/branch/elbow", robot=arm.name)
    if not solutions:
        return []
    signs = classify_signs(arm, np.array(solutions))
    keep = [all(getattr(branch, k) in (None, _name(k, s))
                for k, s in zip(CHOICES, row, strict=True)) for row in signs]
    return [q for q, ok in zip(solutions, keep, strict=True) if ok]
