import json
import re

import gymnasium as gym
import numpy as np
import pytest

from textmotion.cli import main
from textmotion.robot import JOINT_INDEX
from textmotion.sim.planar import register
from textmotion.sim.walk_env import WalkTrackEnv, stride
from textmotion.synth import sample_clip


def test_env_passes_the_gymnasium_and_sb3_checkers():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = WalkTrackEnv()
    check_env(env, skip_render_check=True)
    sb3_check_env(WalkTrackEnv(randomize=True, obs_noise=0.05))


def test_registered_and_the_reference_walks_forward():
    register()
    env = gym.make("textmotion/WalkTrack-v0")
    assert "textmotion/TrackMotion-v0" in gym.registry
    obs, _ = env.reset(seed=0)
    assert obs.shape == env.observation_space.shape
    ref = env.unwrapped.ref
    assert ref.speed >= 0.4 and 0.8 <= ref.period <= 1.6
    env.close()


def test_the_pelvis_stays_in_the_sagittal_plane_and_falls_end_episodes():
    env = WalkTrackEnv()
    env.reset(seed=0)
    for _ in range(500):
        _, reward, terminated, _truncated, info = env.step(np.full(14, 1.0))  # push every joint to its extreme
        assert 0.0 <= reward <= 1.0
        if terminated:
            break
    assert terminated and info["fallen"]
    # the only base motion is through root_x, root_z, root_pitch: no lateral drift is possible
    position, _ = env.sim.root()
    assert position.shape == (3,)  # x, z, pitch


def test_a_reference_must_be_a_walk():
    with pytest.raises(ValueError, match="two strides"):
        stride(sample_clip(np.random.default_rng(0), kind="idle").motion)


def test_faults_and_randomisation_run(tmp_path):
    env = WalkTrackEnv(randomize=True, obs_noise=0.2, motor_strength={"l_knee_pitch": 0.5})
    env.reset(seed=1)
    assert env.strength[JOINT_INDEX["l_knee_pitch"]] <= 0.5  # the weakened knee
    for _ in range(20):
        obs, *_ = env.step(env.action_space.sample())
        assert np.isfinite(obs).all()


@pytest.mark.slow
def test_walk_cli_train_run_eval(tmp_path, capsys):
    assert (
        main(
            [
                "walk",
                "train",
                "--timesteps",
                "512",
                "--n-envs",
                "1",
                "--out",
                str(tmp_path / "w"),
                "--model-walks",
                "2",
                "--validate-every",
                "256",
                "--validation-episodes",
                "2",
            ]
        )
        == 0
    )
    assert (tmp_path / "w" / "policy.zip").exists() and (tmp_path / "w" / "vecnormalize.json").exists()
    # the references were the synthetic walks and the model's, and the best validated policy is kept
    best = json.loads((tmp_path / "w" / "best" / "vecnormalize.json").read_text())["info"]
    validations = re.findall(r"validation at \d+ steps: (\d+)/2 falls, ([\d.]+) m", capsys.readouterr().out)
    assert validations and best["validation_episodes"] == 2
    # the kept policy is the validated one with the fewest falls (then the longest distance)
    fewest = min((int(falls), -float(distance)) for falls, distance in validations)
    assert (best["validation_falls"], -round(best["validation_distance_m"], 1)) == (fewest[0], fewest[1])
    assert (tmp_path / "w" / "best" / "policy.zip").exists()
    assert json.loads((tmp_path / "w" / "vecnormalize.json").read_text())["info"]["references"] == 32 + 2
    # go on training it: the step count carries on and the observation statistics are kept
    assert (
        main(
            [
                "walk",
                "train",
                "--init",
                str(tmp_path / "w"),
                "--timesteps",
                "256",
                "--n-envs",
                "1",
                "--out",
                str(tmp_path / "w2"),
                "--model-walks",
                "0",
                "--validation-episodes",
                "1",
            ]
        )
        == 0
    )
    stats = json.loads((tmp_path / "w2" / "vecnormalize.json").read_text())
    assert stats["info"]["timesteps"] == 512 + 256 and stats["info"]["init"] == str(tmp_path / "w")
    assert (
        main(["walk", "run", "--policy", str(tmp_path / "w"), "--seconds", "2", "--out", str(tmp_path / "run.npz")])
        == 0
    )
    assert "walked" in capsys.readouterr().out
    assert (
        main(
            [
                "walk",
                "eval",
                "--policy",
                str(tmp_path / "w"),
                "--episodes",
                "2",
                "--seconds",
                "2",
                "--randomize",
                "--json",
                str(tmp_path / "e.json"),
            ]
        )
        == 0
    )
    result = json.loads((tmp_path / "e.json").read_text())
    assert {"episodes", "falls", "fall_rate", "mean_distance_m", "mean_speed_mps", "tracking_rmse_rad"} <= set(result)
    assert main(["walk", "run", "--policy", str(tmp_path / "nothing")]) == 2
    assert main(["walk", "train", "--init", str(tmp_path / "nothing"), "--out", str(tmp_path / "w3")]) == 2
    assert "no such policy" in capsys.readouterr().err and not (tmp_path / "w3").exists()


def test_episodes_draw_their_reference_from_a_pool_of_closed_strides():
    env = WalkTrackEnv()
    assert len(env.refs) >= 16 and len({round(r.period, 2) for r in env.refs}) > 4  # paces differ
    drawn = set()
    for seed in range(12):
        obs, _ = env.reset(seed=seed)
        drawn.add(id(env.ref))
        assert obs[7] == np.float32(env.ref.speed)  # the policy is told the pace it must walk at
    assert len(drawn) > 3
    for ref in env.refs:  # the loop closes: wrapping from the last frame to the first is one more step
        wrap = np.abs(ref.q[0] - ref.q[-1]).max()
        assert wrap <= 2 * np.abs(np.diff(ref.q, axis=0)).max() + 1e-9
    env.close()


def test_the_shipped_walking_policy_is_refused_when_it_is_not_the_file_pinned(monkeypatch):
    from textmotion.errors import TextMotionError
    from textmotion.sim import walk_ppo

    assert walk_ppo.load_policy().name == "the shipped walking policy"
    monkeypatch.setattr(walk_ppo, "DEFAULT_SHA256", "0" * 64)
    with pytest.raises(TextMotionError, match="pinned sha256"):
        walk_ppo.load_policy()
