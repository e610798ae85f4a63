"""How a motion stands is decided from the motion, never from its words."""

import numpy as np
import pytest

from textmotion.grounding import ground
from textmotion.motion import Motion
from textmotion.robot import JOINT_INDEX
from textmotion.stance import stance
from textmotion.synth import sample_clip


def _clip(kind, seed=0, **modifiers):
    return sample_clip(np.random.default_rng(seed), kind=kind, **modifiers).motion


@pytest.mark.parametrize(
    "kind, expected",
    [
        ("walk", "locomotion"),
        ("run", "locomotion"),
        ("march", "locomotion"),
        ("wave", "standing"),
        ("bow", "standing"),
        ("sit_down", "seated"),
        ("stand_up", "seated"),
        ("balance", "one_leg"),
    ],
)
def test_the_stance_of_each_kind(kind, expected):
    assert [stance(_clip(kind, seed)).kind for seed in range(3)] == [expected] * 3


def test_the_words_do_not_decide():
    walk = _clip("walk")
    assert stance(Motion(walk.positions, walk.fps, "wave with the right hand")).kind == "locomotion"
    still = Motion(np.repeat(walk.positions[:1], 100, axis=0), walk.fps, "walk forward")
    assert stance(still).kind == "standing"


def test_a_squat_passes_through_a_seated_pose_without_needing_a_seat():
    squats = [stance(_clip("squat", seed)) for seed in range(5)]
    assert all(s.kind == "standing" for s in squats)
    assert not any(s.on_seat.any() for s in squats)


def test_a_bow_tips_the_pelvis_over_flat_feet_and_tiptoes_do_not():
    bow = _clip("bow")
    q = bow.positions.copy()
    q[:, [JOINT_INDEX["l_hip_pitch"], JOINT_INDEX["r_hip_pitch"]]] = 0.8
    q[:, [JOINT_INDEX["l_ankle_pitch"], JOINT_INDEX["r_ankle_pitch"]]] = 0.0  # the soles turn toes up
    q[:, [JOINT_INDEX["l_knee_pitch"], JOINT_INDEX["r_knee_pitch"]]] = 0.0
    np.testing.assert_allclose(ground(Motion(q, bow.fps, "bow")).root_pitch, 0.8, atol=1e-6)
    tiptoe = _clip("tiptoe")
    up = tiptoe.positions[:, JOINT_INDEX["l_ankle_pitch"]] <= -0.3
    assert up.any() and np.abs(ground(tiptoe).root_pitch[up]).max() < 1e-6
