"""The balance projection keeps the centre of mass over the feet without changing what a motion is."""

import numpy as np
import pytest

from textmotion import semantics
from textmotion.balance import balance, support_offset
from textmotion.motion import Motion, project
from textmotion.robot import JOINT_INDEX, VELOCITY_LIMIT
from textmotion.stance import stance
from textmotion.synth import KINDS, sample_clip


def _clip(kind, seed=0):
    clip = sample_clip(np.random.default_rng(seed), kind=kind)
    return project(clip.motion)[0], clip.tags


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_every_kind_means_the_same_after_balancing(kind):
    motion, tags = _clip(kind)
    balanced, report = balance(motion)
    before = semantics.check(motion, kind, tags["side"], tags["count"], tags["direction"])
    after = semantics.check(balanced, kind, tags["side"], tags["count"], tags["direction"])
    assert before == after == [], (kind, report.summary())
    steps = np.abs(np.diff(balanced.positions, axis=0)) * balanced.fps
    assert (steps <= VELOCITY_LIMIT * 1.001).all()


def test_the_library_bows_and_squats_over_the_feet():
    for kind in ("bow", "squat", "touch_toes"):
        motion, _ = _clip(kind)
        q = motion.positions.astype(np.float64)
        assert (support_offset(q, stance(motion).grounded.support) != 0).mean() < 0.05, kind


def test_a_bow_is_brought_over_the_feet():
    # a bow that keeps the soles flat under an upright pelvis: the legs swing forward and the
    # centre of mass falls behind the heels
    bowed, _ = _clip("bow")
    q = bowed.positions.copy()
    for side in ("l", "r"):
        hip, knee, ankle = (JOINT_INDEX[f"{side}_{j}_pitch"] for j in ("hip", "knee", "ankle"))
        q[:, ankle] = q[:, knee] - q[:, hip]
    motion = Motion(q, bowed.fps, bowed.text)
    support = stance(motion).grounded.support
    balanced, report = balance(motion)
    assert report.outside_before > 0.5 and report.outside_after < 0.5 * report.outside_before
    outside = (support_offset(balanced.positions.astype(np.float64), support) != 0).mean()
    assert outside < (support_offset(motion.positions.astype(np.float64), support) != 0).mean()


def test_a_motion_that_stands_over_its_feet_is_left_alone():
    for kind in ("wave", "lower", "nod"):
        motion, _ = _clip(kind)
        balanced, report = balance(motion)
        assert balanced is motion and report.skipped.startswith("left alone: the centre of mass leaves"), kind


def test_walking_and_standing_on_one_leg_are_left_alone():
    for kind in ("walk", "balance"):
        motion, _ = _clip(kind)
        balanced, report = balance(motion)
        assert report.skipped.startswith("left alone") and balanced is motion
