"""IK branches (the paper's arm/elbow/wrist choices): a solution's own label
finds it again, every label names one solution, and the labels mean what they
say on the Puma 560 (checked with link frames from Pinocchio, not the IK)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from dynamics import ik, ik_branch, oracle, robots
from dynamics.errors import InvalidRequest, UnreachablePose
from dynamics.kinematics import hand_state


def _wrapped_equal(arm, a: np.ndarray, b: np.ndarray) -> bool:
    d = ik.joint_difference(arm, a, b)
    return bool(np.all(np.abs(d) < 1e-7))


@pytest.mark.parametrize("robot", ["puma560", "stanford"])
def test_a_solutions_branch_finds_it_again(robot: str) -> None:
    arm = robots.get(robot)
    rng = np.random.default_rng(11)
    for trial in range(60):
        q = rng.uniform(arm.min_position, arm.max_position)
        pose = hand_state(arm, q)
        branch = ik_branch.classify(arm, q)
        assert branch is not None
        # near: a far-away reference, so only the branch can pick q
        sols = ik.solve(arm, pose.position, pose.angles, near=arm.min_position,
                        branch=branch)
        assert _wrapped_equal(arm, sols[0], q), f"trial {trial}: q={q.tolist()} {branch}"
        t = oracle.for_arm(arm).hand_transform(sols[0])
        np.testing.assert_allclose(t[:3, 3], pose.position, atol=1e-8,
                                   err_msg=f"q={q.tolist()}")


def test_every_branch_is_one_solution() -> None:
    """A pose reached on all 8 branches within the limits: 8 labels, 8 solutions."""
    arm = robots.get("puma560")
    q = np.array([0.3, 0.5, -0.4, 0.2, 0.6, -0.3])
    pose = hand_state(arm, q)
    sols = ik.solve(arm, pose.position, pose.angles)
    labels = {tuple(ik_branch.classify(arm, s).as_dict().values()) for s in sols}  # type: ignore[union-attr]
    assert len(labels) == len(sols)
    for arm_c, elbow, wrist in itertools.product(*ik_branch.CHOICES.values()):
        b = ik_branch.Branch(arm_c, elbow, wrist)
        if (arm_c, elbow, wrist) in labels:
            got = ik.solve(arm, pose.position, pose.angles, branch=b)
            assert len(got) == 1 and ik_branch.classify(arm, got[0]) == b
        else:
            with pytest.raises(UnreachablePose):
                ik.solve(arm, pose.position, pose.angles, branch=b)


def _origins(arm, q: np.ndarray) -> np.ndarray:
    """Link frame origins (n+1, 3) of the DH Puma from Pinocchio (independent of
    dynamics.kinematics and of the IK)."""
    return oracle.for_arm(arm).link_frames(q)[..., :3, 3]


def test_labels_mean_what_they_say_on_the_puma() -> None:
    """Elbow up: the elbow (origin of DH frame 2, on joint 3's axis) is above the
    shoulder-wrist line; wrist flip reverses joint 5's axis; right/left: the wrist
    rises or falls when q2 increases (finite difference of the wrist point)."""
    arm = robots.get("puma560")
    rng = np.random.default_rng(5)
    checked = 0
    while checked < 40:
        q = rng.uniform(arm.min_position, arm.max_position)
        w = _origins(arm, q)  # (n, 3): frames 1..6
        shoulder, elbow, wrist = w[0], w[1], w[3]  # W_1, W_2, W_4 origins
        reach = wrist - shoulder
        if abs(reach[2]) > 0.5 * np.linalg.norm(reach):
            continue  # a near-vertical reach: "above the line" is not what up means
        checked += 1
        s = (elbow[0:2] - shoulder[0:2]) @ reach[0:2] / (reach[0:2] @ reach[0:2])
        above = elbow[2] > shoulder[2] + s * reach[2]
        b = ik_branch.classify(arm, q)
        assert b.elbow == ("up" if above else "down"), f"q={q.tolist()}"
        dq = np.zeros(6)
        dq[1] = 1e-6
        rises = _origins(arm, q + dq)[3][2] > wrist[2]
        assert b.arm == ("right" if rises else "left"), f"q={q.tolist()}"
        flipped = q + np.array([0, 0, 0, np.pi, 0, np.pi])
        flipped[4] = -q[4]
        assert ik_branch.classify(arm, flipped).wrist != b.wrist, f"q={q.tolist()}"


def test_branch_errors() -> None:
    with pytest.raises(InvalidRequest) as exc:
        ik_branch.Branch(elbow="sideways")
    assert exc.value.pointer == "/branch/elbow"
    ur5 = robots.get("ur5")
    q = np.array([0.1, -1.0, 1.2, -0.5, 0.4, 0.2])
    pose = hand_state(ur5, q)
    with pytest.raises(InvalidRequest) as exc:
        ik.solve(ur5, pose.position, pose.angles, branch=ik_branch.Branch(elbow="up"))
    assert exc.value.pointer == "/branch" and "near" in str(exc.value)
    assert ik_branch.classify(ur5, q) is None
