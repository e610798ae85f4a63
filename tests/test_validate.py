import json

import numpy as np
import pytest

from textmotion.cli import main
from textmotion.motion import Motion
from textmotion.robot import JOINT_INDEX
from textmotion.sim.standing import convex_hull, margin, standing_failures
from textmotion.sim.validate import validate
from textmotion.synth import sample_clip


def ramp(seconds=2.0, fps=50, **angles):
    """Move from zeros to ``angles`` over the first half, then hold."""
    n = int(seconds * fps)
    q = np.zeros((n, 14))
    for name, value in angles.items():
        q[:, JOINT_INDEX[name]] = np.minimum(np.arange(n) / (n / 2), 1.0) * value
    return Motion(q, fps, "planted")


def test_a_valid_motion_passes_everything():
    clip = sample_clip(np.random.default_rng(0), kind="wave")
    report = validate(clip.motion)
    assert report.passed, [c.summary for c in report.checks]
    assert [c.name for c in report.checks] == ["limits", "kinematic", "dynamic", "standing"]


def test_arm_through_the_torso_is_a_self_collision():
    report = validate(ramp(l_elbow_pitch=1.6, l_shoulder_yaw=-1.5), standing=False)
    kin = report.check("kinematic")
    assert not kin.passed
    assert any("l_forearm" in pair and "torso" in pair for pair in kin.details["self_collisions"])


def test_clapping_forearms_are_allowed():
    clip = sample_clip(np.random.default_rng(0), kind="clap")
    assert validate(clip.motion, standing=False).check("kinematic").passed


def test_a_foot_pushed_below_the_ground_is_caught():
    kin = validate(ramp(l_ankle_pitch=-0.8), standing=False).check("kinematic")
    assert not kin.passed and "l_foot" in kin.details["below_ground"]


def test_beyond_the_limits_is_caught():
    q = np.zeros((100, 14))
    q[40:, JOINT_INDEX["r_knee_pitch"]] = 2.6
    lim = validate(Motion(q, 50, "x"), standing=False).check("limits")
    assert not lim.passed
    assert lim.details["position_violations"] == 60 and lim.details["velocity_violations"] >= 1
    assert "r_knee_pitch" in lim.details["joints"]


def test_a_deep_forward_bend_tips_the_floating_base():
    standing = validate(ramp(l_hip_pitch=1.2, r_hip_pitch=1.2), standing=True).check("standing")
    assert not standing.passed and standing.details["fell"]


def test_cli_validate_json_strict_and_bad_input(tmp_path, capsys):
    good = sample_clip(np.random.default_rng(0), kind="nod").motion.save(tmp_path / "good.npz")
    bad = ramp(l_ankle_pitch=-0.8).save(tmp_path / "bad.npz")
    assert main(["validate", str(good), "--json", str(tmp_path / "r.json"), "--strict"]) == 0
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["passed"] and {c["name"] for c in data["checks"]} >= {"limits", "kinematic", "dynamic"}
    assert main(["validate", str(bad), "--strict"]) == 1
    assert main(["validate", str(bad)]) == 0
    np.savez(tmp_path / "nan.npz", positions=np.full((20, 14), np.nan, np.float32), fps=50.0)
    assert main(["validate", str(tmp_path / "nan.npz")]) == 2
    assert "non-finite" in capsys.readouterr().err
    np.savez(tmp_path / "j13.npz", positions=np.zeros((20, 13), np.float32), fps=50.0)
    assert main(["validate", str(tmp_path / "j13.npz")]) == 2
    assert main(["validate", str(tmp_path / "missing.npz")]) == 2


def test_standing_on_one_leg_names_the_missing_hip_roll():
    clip = sample_clip(np.random.default_rng(0), kind="balance")
    report = validate(clip.motion)
    assert report.stance == "one_leg"
    standing = report.check("standing")
    assert not standing.passed and "cannot shift its weight sideways" in standing.details["cause"]
    # a draw that stands on one leg fails the judge of draws with the same cause (``generate``
    # leaves the one-leg kinds out, as no draw of them could pass; a squat that lifts a foot is
    # replaced by one that does not)
    (failure,) = standing_failures(clip.motion)
    assert failure.source == "physics" and "cannot shift its weight sideways" in failure.text


def test_the_judge_of_draws_reports_a_fall_in_a_line():
    (failure,) = standing_failures(ramp(l_hip_pitch=1.2, r_hip_pitch=1.2))  # a deep bend at the hips
    assert failure.source == "physics" and failure.text.startswith("standing replay: fell at ")
    assert standing_failures(sample_clip(np.random.default_rng(0), kind="wave").motion) == []


def test_the_support_hull_is_convex_and_counter_clockwise_and_margins_are_signed():
    points = np.random.default_rng(0).normal(size=(8, 2))
    hull = convex_hull(points)
    edges = np.roll(hull, -1, axis=0) - hull
    turns = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
    assert (turns > 0).all()  # every corner turns left
    assert all(margin(p, hull) >= -1e-9 for p in points)  # every point inside or on it
    square = convex_hull(np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]]))
    assert len(square) == 4  # the inner point is no corner
    assert margin(np.array([0.5, 0.25]), square) == pytest.approx(0.25)  # to the nearest edge
    assert margin(np.array([0.5, -0.5]), square) == pytest.approx(-0.5)  # outside: negative


def test_a_walk_is_not_replayed_standing_whatever_its_text_says():
    walk = sample_clip(np.random.default_rng(0), kind="walk").motion
    report = validate(Motion(walk.positions, walk.fps, "wave with the right hand"))
    assert report.stance == "locomotion" and "standing" not in [c.name for c in report.checks]


@pytest.mark.parametrize("kind", ["sit_down", "stand_up"])
def test_sitting_down_and_standing_up_pass_with_a_seat(kind):
    # the seated pose is perched over the feet (this body's hips flex at most 1.2 rad): rising from
    # a seat under level thighs, the trunk tipped back, fell in every replay
    for seed in range(2):
        report = validate(sample_clip(np.random.default_rng(seed), kind=kind).motion)
        standing = report.check("standing")
        assert report.stance == "seated" and standing.details["seat"]["top_m"] > 0.2
        assert report.passed, standing.summary


def test_the_screen_passes_a_still_upper_body_motion_without_the_replay(monkeypatch):
    """A wave on still legs stands well inside its support: no PyBullet replay is run for it. A
    squat moves the legs, a bow's trunk takes the weight forward: both go to the replay."""
    from textmotion.sim import standing as v
    from textmotion.stance import stance

    replayed = []
    monkeypatch.setattr(v, "check_standing", lambda m, *_: replayed.append(m.text) or pytest.fail("replayed"))
    wave = sample_clip(np.random.default_rng(0), "wave").motion
    assert v.support_margin(wave, stance(wave)) >= v.SCREEN_MARGIN_M
    assert standing_failures(wave) == [] and not replayed
    squat = sample_clip(np.random.default_rng(0), "squat").motion
    assert v.support_margin(squat, stance(squat)) is None  # the legs fold: the screen does not judge it
    q = np.zeros((100, 14), np.float32)
    q[:, JOINT_INDEX["l_ankle_pitch"]] = q[:, JOINT_INDEX["r_ankle_pitch"]] = np.linspace(0, -0.2, 100)
    leaning = Motion(q, 50.0, "lean back on still legs")  # the body tips back over the heels
    assert v.support_margin(leaning, stance(leaning)) < v.SCREEN_MARGIN_M


def test_replays_in_threads_at_once_give_the_verdicts_they_give_alone():
    import threading

    motions = [sample_clip(np.random.default_rng(s), kind=k).motion for s, k in enumerate(["wave", "squat", "bow"])]
    alone = [validate(m).to_dict() for m in motions]
    together: list = [None] * len(motions)

    def run(i: int) -> None:
        together[i] = validate(motions[i]).to_dict()

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(motions))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert together == alone  # each thread replays in its own world


def test_a_threads_worlds_are_disconnected_when_it_ends():
    import gc
    import threading

    from textmotion.sim import pybullet
    from textmotion.sim.world import world

    clients: list[int] = []
    thread = threading.Thread(target=lambda: clients.append(world(fixed=False).client))
    thread.start()
    thread.join()
    del thread
    gc.collect()
    pb = pybullet()
    assert not pb.getConnectionInfo(physicsClientId=clients[0])["isConnected"]
    assert pb.getConnectionInfo(physicsClientId=world(fixed=False).client)["isConnected"]  # this thread's stays
