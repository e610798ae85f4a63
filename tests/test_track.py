"""The tracking environment, its training and ``execute``: what the robot did when a policy ran a motion."""

from __future__ import annotations

import json

import numpy as np
import pytest

from textmotion.cli import main
from textmotion.motion import Motion
from textmotion.sim import ppo
from textmotion.sim.planar import CONTROL_HZ
from textmotion.sim.track_env import OBS_DIM, STAND_AFTER, Curriculum, TrackMotionEnv, clip
from textmotion.sim.track_ppo import PDTargets, default_tracker, execute_clip, references, train_tracker
from textmotion.synth import sample_clip


def test_a_clip_is_the_motion_then_a_second_of_its_last_pose():
    m = sample_clip(np.random.default_rng(0), kind="squat").motion
    c = clip(m, "squat")
    assert c.frames == round(m.duration * CONTROL_HZ) + int(STAND_AFTER * CONTROL_HZ)
    np.testing.assert_allclose(c.q[-1], c.q[-int(STAND_AFTER * CONTROL_HZ)])
    assert c.root[:, 1].min() < -0.05  # a squat lowers the grounded pelvis


def test_the_environment_passes_the_gymnasium_and_sb3_checkers():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check

    env = TrackMotionEnv(references(per_kind=1)[:3], randomize=True, obs_noise=0.05)
    try:
        check_env(env, skip_render_check=True)
        sb3_check(env, warn=False)
        obs, _ = env.reset(seed=0)
        assert obs.shape == (OBS_DIM,)
    finally:
        env.close()


def test_the_curriculum_starts_more_episodes_where_they_fell():
    clips = [clip(sample_clip(np.random.default_rng(i), kind=k).motion, k) for i, k in enumerate(("wave", "jump"))]
    curriculum = Curriculum(clips)
    for _ in range(50):
        curriculum.record(1, 0, fell=True)
        curriculum.record(0, 0, fell=False)
    rng = np.random.default_rng(0)
    draws = [curriculum.draw(rng) for _ in range(2000)]
    assert sum(d == (1, 0) for d in draws) > 3 * sum(d == (0, 0) for d in draws)


def test_a_fall_is_explained_by_the_feet_on_the_floor_and_the_motors_at_their_limit():
    run = sample_clip(np.random.default_rng(0), kind="run").motion  # the PD targets alone cannot run
    env = TrackMotionEnv([clip(run, "run")], curriculum=False)
    try:
        result = execute_clip(PDTargets(), env, 0)
    finally:
        env.close()
    assert result.fell and result.cause is not None
    assert "off the reference" in result.cause and "left foot down" in result.cause
    assert "N m limit" in result.cause or "no motor at its limit" in result.cause
    assert result.to_dict()["cause"] == result.cause


def test_executing_a_still_pose_stands_and_reports_what_the_robot_did():
    still = Motion(np.zeros((100, 14), dtype=np.float32), 50.0, "stand still")
    env = TrackMotionEnv([clip(still)], curriculum=False)
    try:
        result = execute_clip(PDTargets(), env, 0)
    finally:
        env.close()
    assert not result.fell and result.fall_time_s is None
    assert result.tracking_rmse_rad < 0.02 and result.pelvis_error_m < 0.05
    assert (
        result.motion.num_frames == env.clips[0].frames and len(result.motion.metadata["pelvis"]) == env.clips[0].frames
    )
    assert set(result.to_dict()) >= {"fell", "fall_time_s", "tracking_rmse_rad", "pelvis_error_m", "joint_rmse_rad"}
    assert result.executed_by == PDTargets.name


@pytest.mark.slow
def test_train_resume_and_execute_from_the_cli(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(ppo, "CHECKPOINT_EVERY", 1024)  # checkpoints within a test's few steps
    run = tmp_path / "track"
    clips = references(per_kind=1)[:4]
    train_tracker(run, timesteps=2048, n_envs=1, clips=clips, progress=False, validate_every=10**9)
    assert (run / "policy.zip").exists() and (run / "best" / "policy.zip").exists()
    with pytest.raises(Exception, match="holds a run"):
        train_tracker(run, timesteps=2048, n_envs=1, clips=clips, progress=False)
    # resumed, the run counts on from its last checkpoint: each step once, a checkpoint every 1024
    train_tracker(run, timesteps=4096, n_envs=1, clips=clips, progress=False, resume=True, held_out=clips[:1])
    assert sorted(int(p.name[5:]) for p in (run / "checkpoints").iterdir()) == [1024, 2048, 3072, 4096]
    assert main(["track", "train", "--out", str(tmp_path / "none"), "--resume", "--no-model-samples"]) == 2
    # a new run from a trained policy counts its steps on from that policy's and starts best/ at its score
    more = tmp_path / "more"
    train_tracker(more, timesteps=5120, n_envs=1, clips=clips, progress=False, init=run, held_out=clips[:1])
    assert sorted(int(p.name[5:]) for p in (more / "checkpoints").iterdir()) == [5120]
    started = json.loads((more / "best" / "vecnormalize.json").read_text())["info"]
    assert started["validation_clips"] == 1 and started["timesteps"] in (4096, 5120)
    assert main(["track", "train", "--out", str(tmp_path / "x"), "--init", str(tmp_path / "nothing")]) == 2

    motion = tmp_path / "wave.npz"
    sample_clip(np.random.default_rng(0), kind="wave").motion.save(motion)
    report = tmp_path / "report.json"
    executed = tmp_path / "executed.npz"
    recording = tmp_path / "execution.rrd"
    argv = ["execute", str(motion), "--policy", str(run), "--out", str(executed), "--json", str(report)]
    assert main([*argv, "--rerun", str(recording)]) == 0
    assert recording.stat().st_size > 0
    data = json.loads(report.read_text())
    assert data["fell"] is False and data["tracking_rmse_rad"] < 0.2
    assert Motion.load(executed).num_frames > 0
    assert main(argv) == 2  # nothing a user has is overwritten without --overwrite
    assert main([*argv, "--overwrite", "--strict"]) == 0  # it stood: --strict passes

    still = tmp_path / "lean.npz"  # a pose no body stays up in: bent forward at the hips, knees straight
    lean = np.zeros((100, 14), dtype=np.float32)
    lean[:, [1, 4]] = np.linspace(0.0, 1.2, 100)[:, None]
    lean[:, [3, 6]] = -0.8
    Motion(lean, 50.0, "fall over").save(still)
    assert main(["execute", str(still), "--policy", str(run), "--strict"]) == 1


@pytest.mark.slow
def test_generate_and_sample_execute_what_they_make(tmp_path, capsys):
    import textmotion

    (m,) = textmotion.generate("nod twice", seed=0, execute=True)
    run = m.metadata["execution"]
    assert run["fell"] is False and run["tracking_rmse_rad"] < 0.1 and run["executed_by"]
    assert main(["sample", "nod twice", "--seed", "0", "--out", str(tmp_path / "nod.npz"), "--execute"]) == 0
    assert f"executed by {run['executed_by']}: stood to the end" in capsys.readouterr().out


def test_validate_execute_reports_what_the_tracker_did_and_fails_strict_on_a_fall(tmp_path, capsys):
    still = tmp_path / "still.npz"
    Motion(np.zeros((100, 14), dtype=np.float32), 50.0, "stand still").save(still)
    assert main(["validate", str(still), "--execute", "--strict", "--json", str(tmp_path / "r.json")]) == 0
    out = capsys.readouterr().out
    assert f"executed by {default_tracker().name} in the sagittal plane: stood to the end" in out
    (executed,) = [c for c in json.loads((tmp_path / "r.json").read_text())["checks"] if c["name"] == "executed"]
    assert executed["passed"] and executed["details"]["fell"] is False
    fall = tmp_path / "lean.npz"  # a pose no body stays up in: bent forward at the hips, knees straight
    lean = np.zeros((100, 14), dtype=np.float32)
    lean[:, [1, 4]] = np.linspace(0.0, 1.2, 100)[:, None]
    lean[:, [3, 6]] = -0.8
    Motion(lean, 50.0, "fall over").save(fall)
    assert main(["validate", str(fall), "--execute", "--strict"]) == 1
    assert "fell at" in capsys.readouterr().out


def test_the_shipped_tracking_policy_is_refused_when_it_is_not_the_file_pinned(monkeypatch):
    from textmotion.errors import TextMotionError
    from textmotion.sim import track_ppo

    assert track_ppo.default_tracker().name == "the shipped tracking policy"
    monkeypatch.setattr(track_ppo, "DEFAULT_SHA256", "0" * 64)
    with pytest.raises(TextMotionError, match="pinned sha256"):
        track_ppo.load_tracker()
    with pytest.raises(TextMotionError, match="pinned sha256"):  # loaded before, and still checked
        track_ppo.default_tracker()


def test_validate_reports_the_standing_replay_but_does_not_fail_what_the_tracker_executes():
    from textmotion.sim.validate import validate

    # balancing on one leg: the PD replay, with no balance strategy, falls; the tracker stands
    # (a property of the shipped policy over three draws, as eval/results/execute.md measures)
    for seed in range(3):
        balance = sample_clip(np.random.default_rng(seed), kind="balance").motion
        assert not validate(balance).check("standing").passed
        report = validate(balance, executed=True)
        standing = report.check("standing")
        assert report.passed and standing.details["superseded_by"] == "executed"
        assert "the PD replay alone" in standing.summary


def test_sample_execute_chooses_a_draw_the_tracker_executes():
    import textmotion

    (kick,) = textmotion.generate("kick with your left leg", seed=0, execute=True)
    assert kick.metadata["checks"]["physics"] == "executed by the tracker"
    failed = kick.metadata["checks"]["failed"]  # a fall of the kept draw is listed with what it fails
    assert not kick.metadata["execution"]["fell"] or any(f.startswith("execution: fell") for f in failed)
    (seq,) = textmotion.generate("wave, then nod", seed=0, execute=True)  # a sequence: drawn whole again
    assert seq.metadata["checks"]["physics"] == "executed by the tracker" and "segments" in seq.metadata
    failed = seq.metadata["checks"]["failed"]
    assert not seq.metadata["execution"]["fell"] or any(f.startswith("execution: fell") for f in failed)
    (plain,) = textmotion.generate("kick with your left leg", seed=0)
    assert plain.metadata["checks"]["physics"].startswith("not judged")  # the standing replay cannot pass a kick


def test_a_damaged_policy_file_is_bad_input_for_every_command_that_loads_one(tmp_path, capsys):
    from textmotion.sim.track_ppo import default_policy_path

    motion = tmp_path / "wave.npz"
    sample_clip(np.random.default_rng(0), kind="wave").motion.save(motion)
    shipped = default_policy_path()
    truncated = tmp_path / "truncated.zip"  # a download cut short: SB3 raised "wasn't a zip-file"
    truncated.write_bytes(shipped.read_bytes()[:100])
    truncated.with_suffix(".json").write_text(shipped.with_suffix(".json").read_text())
    stats = tmp_path / "stats.zip"  # a good policy beside statistics cut short: json raised
    stats.write_bytes(shipped.read_bytes())
    stats.with_suffix(".json").write_text('{"mean": [1')
    for policy in (truncated, stats):
        assert main(["execute", str(motion), "--policy", str(policy)]) == 2
        assert str(policy) in capsys.readouterr().err
    # track train refuses it before drawing any sample
    assert main(["track", "train", "--init", str(truncated), "--out", str(tmp_path / "run")]) == 2
    assert not (tmp_path / "run").exists()
