import itertools

import numpy as np
import pytest

from textmotion import UnknownActionError, choice
from textmotion.api import GenerationError
from textmotion.cli import main
from textmotion.compose import ComposeError
from textmotion.motion import Motion
from textmotion.robot import BODY_PARTS, JOINT_NAMES, VELOCITY_LIMIT
from textmotion.synth import sample_clip
from textmotion.understanding import Reading
from textmotion.understanding.segments import SegmentError, moved_joints, resolve_pronouns, split_prompt


@pytest.fixture(scope="module")
def model():
    from textmotion.api import default_model

    return default_model()


def test_prompts_split_into_segments_and_pronouns_resolve():
    assert split_prompt("raise your right arm, then step forward with the left foot, then lower it") == [
        "raise your right arm",
        "step forward with the left foot",
        "lower it",
    ]
    assert split_prompt("wave; and then nod twice, after that squat finally bow") == [
        "wave",
        "nod twice",
        "squat",
        "bow",
    ]
    assert (
        resolve_pronouns(["raise your right arm", "step forward with the left foot", "lower it"])[-1]
        == "lower your right arm"
    )
    with pytest.raises(SegmentError):
        split_prompt(" , ; ")


@pytest.mark.parametrize(
    "prompt, segments",
    [
        ("robot, wave hello", ["robot, wave hello"]),
        ("wave goodbye, please", ["wave goodbye, please"]),
        ("raise both arms, and finally look down", ["raise both arms", "look down"]),
        ("first squat, then jump", ["squat", "jump"]),
        ("okay robot, nod, then bow for me", ["okay robot, nod", "bow for me"]),
        ("wave; after that, sit down", ["wave", "sit down"]),
    ],
)
def test_address_words_and_politeness_stay_with_their_clause(model, prompt, segments):
    assert model.segments(prompt) == segments


def test_refusals_name_the_missing_body_and_the_nearest_actions(model, tmp_path, capsys):
    with pytest.raises(UnknownActionError) as e:
        model.generate("shake your head no", duration=2.0)
    assert "neck" in str(e.value) and e.value.reason == "neck_yaw" and len(e.value.nearest) == 3
    with pytest.raises(UnknownActionError):
        model.generate("wave, then make me a sandwich")
    assert model.generate("shake your head no", duration=2.0, allow_unknown=True)[0].num_frames == 100
    out = tmp_path / "x.npz"
    assert main(["sample", "do a backflip", "--out", str(out)]) == 3 and not out.exists()
    assert "refused" in capsys.readouterr().err
    assert main(["sample", "do a backflip", "--out", str(out), "--force", "--duration", "2"]) == 0 and out.exists()
    assert main(["explain", "asdf qwer"]) == 3
    assert main(["explain", "wave with your left hand twice slowly"]) == 0
    assert "wave (left, 2 times, slow)" in capsys.readouterr().out


def test_generate_reads_sequences_like_sample(model):
    m = model.generate("lift both arms, then bow", seed=0)[0]
    assert [s["text"] for s in m.metadata["segments"]] == ["lift both arms", "bow"]
    total = model.generate("wave, then nod", duration=6.0, seed=0)[0]
    assert total.duration == pytest.approx(6.0, abs=0.05)
    with pytest.raises(GenerationError, match="a segment lasts"):
        model.generate("wave, then nod", duration=30.0)
    with pytest.raises(GenerationError, match="at most 8"):
        model.generate(", then ".join(["nod"] * 9))
    with pytest.raises(GenerationError, match="tokens"):
        model.generate("wave " * 40)


def test_the_shipped_duration_head_follows_tempo_and_count_words(model):
    d = model.predict_duration
    assert d("wave slowly") > d("wave") > d("wave quickly")
    assert d("nod four times") > d("nod twice")
    m = model.generate("nod twice", duration=None, seed=0)[0]
    assert m.metadata["duration_predicted"] and abs(m.duration - d("nod twice")) < 0.05


@pytest.mark.parametrize(
    "kind, text",
    [
        ("kick", "kick with your right foot three times"),
        ("clap", "clap your hands three times"),
        ("jump", "jump three times"),
        ("step", "take three steps forward"),
    ],
)
def test_the_shipped_duration_head_gives_a_counted_action_the_librarys_length(model, kind, text):
    """Three kicks take 5.3 s in the library; the head on the embedding alone gave them 2.6 s."""
    rng = np.random.default_rng(0)
    library = np.median([sample_clip(rng, kind=kind, count=3, speed=None).motion.duration for _ in range(9)])
    assert model.predict_duration(text) == pytest.approx(library, rel=0.2)


def test_a_counted_segment_keeps_its_length_and_then_holds(model):
    assert model.action_seconds("nod three times", 6.0) == pytest.approx(model.predict_duration("nod three times"))
    assert model.action_seconds("walk forward", 6.0) == 6.0  # no count named: the walk fills the time
    m = model.sequence("raise your right arm, then nod three times", durations=[2.0, 6.0], seed=0)
    raised, nod = m.metadata["segments"]
    assert raised["held_s"] == 0.0
    assert nod["held_s"] == pytest.approx(6.0 - model.action_seconds("nod three times", 6.0), abs=0.05)
    held = int(nod["held_s"] * m.fps)
    tail = m.positions[nod["end_frame"] - held + 10 : nod["end_frame"]]
    assert held > 50 and np.abs(tail - tail[-1]).max() < 1e-3


def test_body_parts():
    assert set(BODY_PARTS["legs"]) <= moved_joints("step forward with the left foot")
    assert not set(BODY_PARTS["arms"]) & moved_joints("step forward with the left foot")


def test_a_segment_moves_the_joints_of_its_action():
    def joints(text, kind, side=None):
        return set(Reading(text, kind, 1.0, side=side).joints())

    legs, arms = set(BODY_PARTS["legs"]), set(BODY_PARTS["arms"])
    assert joints("step forward with the left foot", "step", "left") == legs
    assert joints("run in place", "run") == legs | arms  # a run pumps the arms: they may not stay raised
    assert joints("row the boat", "row") == legs | arms  # the hips lean
    assert joints("touch your toes", "touch_toes") == set(JOINT_NAMES)
    assert joints("lower your right arm", "lower", "right") == set(BODY_PARTS["right_arm"])
    assert joints("do the thing with your legs", None) == legs  # refused: what its words name


def test_sequence_joins_segments_without_jumps(model):
    m = model.sequence("raise your right arm, then step forward with the left foot, then lower it", seed=0)
    segs = m.metadata["segments"]
    assert [s["text"] for s in segs] == [
        "raise your right arm",
        "step forward with the left foot",
        "lower your right arm",
    ]
    assert segs[0]["start_frame"] == 0 and segs[-1]["end_frame"] == m.num_frames
    assert all(a["end_frame"] == b["start_frame"] for a, b in itertools.pairwise(segs))
    speed = np.abs(np.diff(m.positions, axis=0)) * m.fps
    assert (speed <= VELOCITY_LIMIT * 1.001).all()
    # the stepping segment is not about the arms: they hold the pose the first segment left
    a, b = segs[1]["start_frame"], segs[1]["end_frame"]
    arm = JOINT_NAMES.index("r_shoulder_pitch")
    assert np.ptp(m.positions[a + 25 : b - 15, arm]) < 0.05  # (the last frames blend into the next segment)
    with pytest.raises(GenerationError, match="1 durations for 2 segments"):
        model.sequence("wave, then nod", durations=[2.0])


def test_a_held_pose_does_not_stop_the_next_action(model):
    # the nod reads its own chain, free of the crossed arms it never saw in the data; the arms
    # are held in the composed motion (in 5 of the shipped model's first 10 draws: seed 1 is one)
    m = model.generate("cross your arms, then nod", seed=1, candidates=1)[0]
    _, nod = m.metadata["segments"]
    part = Motion(m.positions[nod["start_frame"] : nod["end_frame"]], m.fps, "nod")
    assert choice.failures(part, "nod") == []
    elbows = [JOINT_NAMES.index(j) for j in ("l_elbow_pitch", "r_elbow_pitch")]
    assert (m.positions[nod["start_frame"] + 25 :, elbows] >= 1.7).all()  # still crossed


def test_edit_keeps_the_kept_joints_exactly(model):
    walk = sample_clip(np.random.default_rng(0), kind="walk").motion
    out = model.edit(walk, "wave with your right hand", keep="legs", seed=0)
    legs = [JOINT_NAMES.index(j) for j in BODY_PARTS["legs"]]
    np.testing.assert_array_equal(out.positions[:, legs], walk.positions[: out.num_frames, legs])
    with pytest.raises(ComposeError, match="unknown body part"):
        model.edit(walk, "wave", keep="tail")


def test_inbetween_reaches_the_end_pose(model):
    start = np.zeros(14)
    end = np.zeros(14)
    end[JOINT_NAMES.index("l_shoulder_pitch")] = -1.5
    out = model.inbetween("raise your left arm", duration=3.0, start=start, end=end, seed=0)
    np.testing.assert_allclose(out.positions[0], start, atol=0.05)
    np.testing.assert_allclose(out.positions[-1], end, atol=0.1)


def test_cli_sequence_and_edit(tmp_path, capsys):
    assert (
        main(
            [
                "sample",
                "wave with your left hand, then nod",
                "--durations",
                "3",
                "2",
                "--seed",
                "0",
                "--out",
                str(tmp_path / "s.npz"),
            ]
        )
        == 0
    )
    assert "segment 'nod'" in capsys.readouterr().out
    assert Motion.load(tmp_path / "s.npz").duration == pytest.approx(5.0, abs=0.05)
    assert (
        main(
            [
                "edit",
                str(tmp_path / "s.npz"),
                "kick with your right foot",
                "--keep",
                "arms",
                "head",
                "--out",
                str(tmp_path / "e.npz"),
            ]
        )
        == 0
    )
    assert main(["edit", str(tmp_path / "s.npz"), "walk", "--out", str(tmp_path / "i.npz")]) == 0
    assert main(["edit", str(tmp_path / "s.npz"), "walk", "--keep", "wings", "--out", str(tmp_path / "x.npz")]) == 2


@pytest.mark.parametrize(
    "prompt, tracks",
    [
        ("walk while waving", ["walk", "wave"]),
        ("march and clap at the same time", ["march", "clap"]),
        ("nod as you walk forward", ["nod", "walk forward"]),
        ("walk forward whilst clapping your hands", ["walk forward", "clap your hands"]),
        ("squat while looking up", ["squat", "look up"]),
        ("wave goodbye", ["wave goodbye"]),
        ("jump as high as you can", ["jump as high as you can"]),  # "as you" joins actions, not "as ... as you can"
        ("nod as you are walking", ["nod", "walk"]),
    ],
)
def test_simultaneous_actions_split_into_tracks(prompt, tracks):
    from textmotion.understanding.tracks import split_tracks

    assert split_tracks(prompt) == tracks


def test_tracks_drive_their_own_joints_in_one_sample(model):
    from textmotion.understanding.tracks import TrackConflict, assign_joints

    ((walk, wave),) = [r.tracks for r in model.interpret("walk while waving with your right hand")]
    assert set(BODY_PARTS["legs"]) <= set(walk.joints) and wave.joints == BODY_PARTS["right_arm"]
    assert "l_shoulder_pitch" in walk.joints  # the walk keeps swinging the arm the wave leaves free
    m = model.generate("walk while waving with your right hand", duration=4.0, seed=0)[0]
    assert [t["kind"] for t in m.metadata["tracks"]] == ["walk", "wave"]
    with pytest.raises(TrackConflict, match="r_shoulder_pitch"):
        assign_joints([("wave", "wave", "right"), ("punch", "punch", "right")])
    with pytest.raises(UnknownActionError, match="both need"):
        model.generate("wave with your right hand while punching with your right hand")


def test_a_one_arm_action_at_the_same_time_naming_no_arm_is_the_right_arms_and_read_so(model):
    # its joints are the right arm's: its check and the model's words say so too (a check of
    # either arm judged "sit down and wave" by the left, which the sit-down drives)
    ((sit, wave),) = [r.tracks for r in model.interpret("sit down and wave")]
    assert sit.kind == "sit_down" and "r_shoulder_pitch" not in sit.joints
    assert (wave.kind, wave.side, wave.joints) == ("wave", "right", BODY_PARTS["right_arm"])
    assert wave.text == "wave with your right hand"
    ((_, left),) = [r.tracks for r in model.interpret("sit down and wave with your left hand")]
    assert (left.side, left.joints) == ("left", BODY_PARTS["left_arm"])


@pytest.mark.parametrize("prompt", ["sit down and wave", "lunge and punch", "stomp and clap"])
def test_actions_no_draw_does_together_are_drawn_apart_and_joined_by_joints(model, prompt):
    # no draw of these passes with every track's text driving one sample; drawn each on its own
    # (a counted one at its own length, then held: one stomp while clapping), a draw on 3 of 3 seeds passes
    for seed in range(3):
        m = model.generate(prompt, seed=seed)[0]
        assert m.metadata["checks"]["failed"] == [], (prompt, seed)
        assert m.metadata.get("tracks_drawn_apart") in (None, True)
    assert any(model.generate(prompt, seed=s)[0].metadata.get("tracks_drawn_apart") for s in range(3))


def test_the_lead_track_moves_as_its_words_alone_and_the_others_follow_it(model):
    from textmotion.robot import JOINT_INDEX

    reading = model.interpret("run in place while nodding")[0]
    run, nod = reading.tracks
    assert len(run.joints) > len(nod.joints)  # the run leads
    both = model.sample_raw(reading.text, 100, seed=0, guidance=3.0, reading=reading)
    alone = model.sample_raw(run.text, 100, seed=0, guidance=3.0)
    lead = [JOINT_INDEX[j] for j in run.joints]
    # the lead reads its own chain: a nodding head does not unsettle the run
    np.testing.assert_allclose(both[:, lead], alone[:, lead], atol=1e-4)
    neck = JOINT_INDEX["neck_pitch"]
    assert np.ptp(both[:, neck]) > np.ptp(alone[:, neck]) + 0.2  # the head nods on the running body


def test_samples_come_out_of_the_sampler_within_the_velocity_limits(model):
    # tracks at a guidance of 3 are sharp: every sampler step's prediction is projected onto the
    # limits, so the sample is made within them rather than clamped afterwards
    from textmotion.motion import RESAMPLE_SPEED

    fps = model.model.config.fps
    for seed in range(2):
        raw = model.sample_raw("march and clap at the same time", 100, seed=seed, guidance=3.0)
        steps = np.abs(np.diff(raw, axis=0)) * fps
        assert (steps <= RESAMPLE_SPEED * VELOCITY_LIMIT * 1.001).all()


def test_the_seam_blend_keeps_the_velocity_limits_and_then_follows_the_segment():
    from textmotion.compose import seam_blend
    from textmotion.motion import RESAMPLE_SPEED

    fps, seam = 25.0, 10
    raw = np.zeros((60, 14), dtype=np.float32)
    raw[seam:, 7] = -1.5  # the new segment starts 1.5 rad away from where the previous one ended
    raw[seam:, 8] = np.linspace(0, 0.2, 50)  # and this joint is already within the limits
    out, took = seam_blend(raw, seam, fps)
    steps = np.abs(np.diff(out, axis=0)) * fps
    assert (steps <= RESAMPLE_SPEED * VELOCITY_LIMIT + 1e-4).all()
    np.testing.assert_array_equal(out[:seam], raw[:seam])
    np.testing.assert_allclose(out[-20:], raw[-20:])  # caught up, then untouched
    assert 0.15 < took < 0.35  # 1.5 rad at 0.85 x 8 rad/s
    np.testing.assert_allclose(seam_blend(out, seam, fps)[0], out, atol=1e-5)  # a blended seam needs no more
