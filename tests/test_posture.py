"""The synthetic library's key poses stand over the feet: flat soles, the centre of mass over their middle."""

import numpy as np
import pytest

from textmotion.balance import support_offset
from textmotion.grounding import foot_pitch
from textmotion.robot import JOINT_INDEX, NUM_JOINTS, forward_kinematics, sole_corners
from textmotion.synth.posture import balance_pose
from textmotion.synth.timeline import rest_pose


def _pose(**angles):
    q = np.zeros(NUM_JOINTS)
    for name, angle in angles.items():
        q[JOINT_INDEX[name]] = angle
    return q


def _offset(q):
    """The centre of mass's distance ahead of the soles' middle, the pelvis pitched as the soles need (m)."""
    lean = -foot_pitch(q[None])[0]
    assert abs(lean[0] - lean[1]) < 1e-6  # both soles want the same pelvis pitch: both flat
    c, s = np.cos(lean[0]), np.sin(lean[0])
    rot = np.array([[[c, 0, s], [0, 1, 0], [-s, 0, c]]])
    com = forward_kinematics(q[None], np.zeros((1, 3)), rot)["com"][0, 0]
    return com - sole_corners(q[None], np.zeros((1, 3)), rot)[0, ..., 0].mean()


# pose, the hip fold allowed, how near the middle it gets (m): a squat this deep runs out of ankle
# (0.5 rad) and hip (1.2 rad) range 2 cm short of it
POSES = {
    "squat": (_pose(l_hip_pitch=0.9, r_hip_pitch=0.9, l_knee_pitch=1.3, r_knee_pitch=1.3), 0.3, 0.02),
    "bow": (_pose(l_hip_pitch=0.7, r_hip_pitch=0.7, l_knee_pitch=0.05, r_knee_pitch=0.05, neck_pitch=0.4), 0.0, 0.01),
    "arms forward": (_pose(l_shoulder_pitch=-1.5, r_shoulder_pitch=-1.5), 0.0, 0.01),
}


@pytest.mark.parametrize("name", sorted(POSES))
def test_a_balanced_pose_stands_flat_over_the_middle_of_the_feet(name):
    pose, fold, near = POSES[name]
    balanced = balance_pose(pose, fold)
    assert abs(_offset(balanced)) < near
    # only the legs change, and the hips by no more than the fold allowed
    legs = [JOINT_INDEX[f"{s}_{j}_pitch"] for s in "lr" for j in ("hip", "knee", "ankle")]
    others = np.setdiff1d(np.arange(NUM_JOINTS), legs)
    np.testing.assert_array_equal(balanced[others], pose[others])
    hips = [JOINT_INDEX["l_hip_pitch"], JOINT_INDEX["r_hip_pitch"]]
    assert (balanced[hips] >= pose[hips]).all() and (balanced[hips] <= pose[hips] + fold + 1e-9).all()


def test_an_upright_squat_sits_behind_the_heels_and_a_balanced_one_does_not():
    pose, fold, _ = POSES["squat"]
    upright = pose.copy()
    for s in "lr":  # soles flat under an upright pelvis, as the library's squats once were
        upright[JOINT_INDEX[f"{s}_ankle_pitch"]] = (
            upright[JOINT_INDEX[f"{s}_knee_pitch"]] - upright[JOINT_INDEX[f"{s}_hip_pitch"]]
        )
    support = np.array([[0.5, 0.5]])
    assert support_offset(upright[None], support)[0] < 0
    assert support_offset(balance_pose(pose, fold)[None], support)[0] == 0


def test_the_rest_pose_stands_over_the_middle_of_the_feet():
    for seed in range(5):
        assert abs(_offset(rest_pose(np.random.default_rng(seed)))) < 0.01
