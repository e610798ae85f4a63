"""Judging draws by what the words asked, and keeping the one that passes."""

import numpy as np
import pytest

from textmotion import choice, judge, semantics
from textmotion.failure import Failure, texts
from textmotion.robot import JOINT_NAMES
from textmotion.sim.standing import standing_failures
from textmotion.synth import sample_clip
from textmotion.understanding import Reading, Track


def _clip(kind, **modifiers):
    return sample_clip(np.random.default_rng(0), kind=kind, speed=None, **modifiers)


def test_a_count_is_exact_not_a_minimum():
    four = _clip("clap", count=4).motion
    assert semantics.check(four, "clap", None, 2) == []  # the rule checks ask for at least two
    assert choice.failures(four, "clap", None, 2) == [Failure("words", "4 repetitions, not 2")]
    assert choice.failures(four, "clap", None, 4) == []
    assert choice.found(four, Reading("clap twice", "clap", 1.0, count=2)) == 4


def test_the_repetitions_found_are_those_of_the_side_doing_them():
    # two right punches asked as one, no side named: the still left arm's 0 is as near 1 as 2 is,
    # and would have left the draw as it was where a redraw at half the length does one
    two = _clip("punch", side="right", count=2).motion
    assert choice.found(two, Reading("punch", "punch", 1.0, count=1)) == 2


def test_an_unnamed_side_takes_either_side_and_a_named_one_only_that():
    left = _clip("wave", side="left").motion
    assert choice.failures(left, "wave") == []
    assert choice.failures(left, "wave", "right") != []


def test_a_track_is_judged_on_the_joints_it_drives():
    walk = _clip("walk").motion
    arms_elsewhere = ["l_hip_pitch", "r_hip_pitch", "l_knee_pitch", "r_knee_pitch", "l_ankle_pitch", "r_ankle_pitch"]
    positions = walk.positions.copy()
    positions[:, :] = positions[:1]  # a still pose: not a walk, on any joints
    still = type(walk)(positions, walk.fps, "stand")
    assert choice.failures(walk, "walk", joints=arms_elsewhere) == []
    assert choice.failures(still, "walk", joints=arms_elsewhere) != []
    reading = Reading(
        "walk while waving",
        "walk",
        1.0,
        tracks=[Track("walk", "walk", None, arms_elsewhere)],
    )
    assert all(f.text.startswith("walk: ") for f in choice.verdict(still, reading))


def test_a_track_is_judged_by_the_count_its_words_name():
    four = _clip("clap", count=4).motion
    arms = [j for j in JOINT_NAMES if "shoulder" in j or "elbow" in j]
    reading = Reading("march while clapping twice", "march", 1.0, tracks=[Track("clap twice", "clap", None, arms, 2)])
    assert Failure("words", "4 repetitions, not 2").within("clap") in choice.verdict(four, reading)
    assert choice.found(four, reading) == 4
    assert choice.counted(reading) == ("clap", None, 2)


def test_a_refusal_forced_through_has_nothing_to_judge_by():
    assert choice.verdict(_clip("nod").motion, Reading("asdf", None, 0.9, reason="gibberish")) == []


@pytest.fixture(scope="module")
def model():
    from textmotion.api import default_model

    return default_model()


def test_generate_reports_what_the_kept_draw_fails(model):
    for text in ("clap your hands twice", "squat", "walk while waving with your right hand"):
        reading = model.interpret(text)[0]
        for m in model.generate(text, num_samples=2, seed=3):
            assert m.metadata["checks"]["failed"] == texts(choice.verdict(m, reading) or standing_failures(m)), text


def test_the_kept_draw_stands_up_in_physics_where_the_first_falls(model):
    text = "touch your toes"  # a toe touch's centre of mass often leaves the support as drawn
    falling = [s for s in range(8) if standing_failures(model.generate(text, seed=s, physics=False)[0])]
    assert falling, "every first draw stands: pick a harder prompt for this test"
    for seed in falling[:2]:
        judged = model.generate(text, seed=seed)[0]
        assert standing_failures(judged) == [] and choice.verdict(judged, model.interpret(text)[0]) == [], seed
        assert judged.metadata["checks"]["failed"] == []


def test_more_candidates_keep_a_draw_that_passes_where_the_first_fails(model):
    text = "throw a ball with your right hand"  # 3 of the shipped model's first 6 draws are no throw
    reading = model.interpret(text)[0]
    first = model.generate(text, num_samples=6, seed=0, candidates=1)
    failing = [i for i, m in enumerate(first) if choice.verdict(m, reading)]
    assert failing, "the model's first draws all pass: pick a harder prompt for this test"
    # judged by the words alone, as the first draws are here (a draw that also stands up in
    # physics is what the default asks)
    checked = model.generate(text, num_samples=6, seed=0, candidates=8, physics=False)
    assert sum(not m.metadata["checks"]["failed"] for m in checked) > sum(not choice.verdict(m, reading) for m in first)
    # a first draw that passes is kept as it is
    for i, (a, b) in enumerate(zip(first, checked, strict=False)):
        if i not in failing:
            np.testing.assert_array_equal(a.positions, b.positions)


def test_a_count_that_needs_more_time_than_asked_lengthens_the_clip_and_says_so(model):
    m = model.generate("jump five times", duration=2.0, seed=0)[0]
    assert m.duration > 2.0 and m.metadata["lengthened"].startswith("5 repetitions take")
    assert choice.found(m, model.interpret("jump five times")[0]) == 5 and m.metadata["checks"]["failed"] == []
    assert model.generate("jump five times", duration=2.0, seed=0, candidates=1)[0].duration == 2.0


def test_the_pose_held_after_a_counted_action_is_not_judged_by_its_words():
    from textmotion.motion import Motion
    from textmotion.timing import hold_last

    clap = _clip("clap", count=3).motion
    held = Motion(hold_last(clap.positions, round(10 * clap.fps)), clap.fps)
    reading = Reading("clap three times", "clap", 1.0, count=3)
    assert judge.failures(held, [reading])  # the claps' raised hands are not held for 10 s
    assert judge.failures(held, [reading], clap.num_frames) == []
