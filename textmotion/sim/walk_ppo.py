"""PPO (Stable-Baselines3) for ``WalkTrack-v0``: training, the shipped policy, running and evaluating it.

Observations are normalised by ``VecNormalize``; the policy and its statistics are stored as
``sim.ppo`` stores them (an SB3 ``.zip`` and JSON), and the shipped one is pinned by its sha256.

Training tracks synthetic walks and walks sampled from the diffusion model (so that the model's
walks can be executed), anneals the learning rate to zero (CleanRL's default), and keeps the
checkpoint with the fewest falls on validation episodes (SB3's ``EvalCallback`` convention), as
PPO's last iterate is often not its best.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from importlib import resources
from pathlib import Path

import numpy as np

from ..motion import Motion
from ..robot import NUM_JOINTS
from .ppo import Policy, checkpoints, default_processes, new_or_resumed, policy_files, save_policy, vectorized
from .ppo import load_policy as load_policy_files
from .walk_env import CONTROL_HZ, WalkTrackEnv, default_reference, stride, synthetic_walks

# Captions of the diffusion walks trained on; the seeds are not those of eval/walk_from_text.py.
MODEL_WALK_TEXTS = ("walk forward", "walk", "take a walk", "walk ahead", "keep walking", "walk slowly")
MODEL_WALK_SEED = 1000
VALIDATION_SEED = 10_000  # validation episodes; `walk eval` uses seeds from 0


# sha256 of the shipped walking policy (``train/README.md``): a changed or damaged file is refused
DEFAULT_SHA256 = "235e6263e7808e3696e57f565e7985c006444313e7bdba37f0279bd4f9bb43f7"


def default_policy_path() -> Path:
    return Path(str(resources.files("textmotion") / "assets" / "walk_policy.zip"))


def _make_env(references: list[Motion], randomize: bool, seed: int, obs_noise: float):
    def make():
        from stable_baselines3.common.monitor import Monitor

        env = Monitor(WalkTrackEnv(references, randomize=randomize, obs_noise=obs_noise))
        env.reset(seed=seed)
        return env

    return make


def model_walks(generate: Callable[..., list[Motion]], count: int, seed: int = MODEL_WALK_SEED) -> list[Motion]:
    """Up to ``count`` 6-second walks drawn by ``generate`` (a text-to-motion model's, such as
    ``TextMotionModel.generate``: the caller passes it in, so this layer never loads a model), for
    the captions of ``MODEL_WALK_TEXTS`` in turn; samples without two strides to cut are dropped."""
    if count == 0:
        return []
    per_text = -(-count // len(MODEL_WALK_TEXTS))
    walks = []
    for i, text in enumerate(MODEL_WALK_TEXTS):
        for motion in generate(text, duration=6.0, num_samples=per_text, seed=seed + i):
            try:
                stride(motion)
            except ValueError:
                continue
            walks.append(motion)
    return walks[:count]


def train_walk(
    out: str | Path,
    timesteps: int = 2_200_000,
    n_envs: int | None = None,
    reference: Motion | None = None,
    randomize: bool = True,
    obs_noise: float = 0.01,
    seed: int = 0,
    progress: bool = True,
    init: str | Path | None = None,
    generate: Callable[..., list[Motion]] | None = None,
    num_model_walks: int = 32,
    validate_every: int = 200_000,
    validation_episodes: int = 10,
) -> Path:
    """Train a tracking policy; writes ``policy.zip`` and ``vecnormalize.json`` (the last iterate),
    ``best/`` (the checkpoint with the fewest validation falls), checkpoints and TensorBoard logs.

    Without ``reference``, episodes track the synthetic walks and ``num_model_walks`` walks drawn
    by ``generate`` (the diffusion model's; none without it). ``n_envs`` environment processes
    collect experience (default: one per core). ``init``: go on training a saved policy (its
    weights and observation normalisation) for ``timesteps`` more. Every ``validate_every`` steps,
    ``validation_episodes`` randomised 20-second episodes on the training references (seeds from
    ``VALIDATION_SEED``) score the policy."""
    # one function: a CleanRL-style trainer, setup, learn and save in the order they happen, every
    # setting in sight, as ``track_ppo.train_tracker``
    if init is not None:
        policy_files(init)  # a bad path fails before any simulator starts
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    n_envs = n_envs or default_processes()
    drawn = model_walks(generate, num_model_walks) if generate is not None else []
    references = [reference] if reference is not None else synthetic_walks() + drawn
    venv = vectorized([_make_env(references, randomize, seed + i, obs_noise) for i in range(n_envs)])
    model, before = new_or_resumed(venv, seed, out / "tb", start=None if init is None else Path(init))
    started = time.time()
    validation = WalkTrackEnv(references, randomize=randomize)

    def score(policy: Policy) -> tuple[tuple, dict, str]:
        """Fewest falls, then the longest mean distance, over the validation episodes."""
        runs = [rollout(policy, validation, 20.0, seed=VALIDATION_SEED + i) for i in range(validation_episodes)]
        falls, distance = sum(r["fell"] for r in runs), float(np.mean([r["distance_m"] for r in runs]))
        figures = {
            "validation_falls": falls,
            "validation_episodes": validation_episodes,
            "validation_distance_m": distance,
        }
        return (falls, -distance), figures, f"{falls}/{validation_episodes} falls, {distance:.1f} m"

    callback = checkpoints(out, venv, before, validate_every, score)
    try:
        model.learn(total_timesteps=timesteps, progress_bar=progress, callback=callback)
        elapsed = time.time() - started
        info = {
            "timesteps": before + timesteps,
            "n_envs": n_envs,
            "train_seconds": elapsed,
            "steps_per_second": timesteps / elapsed,
            "randomize": randomize,
            "seed": seed,
            "init": str(init) if init else None,
            "references": len(references),
        }
        save_policy(model, venv, out, info)
        callback.validate(info)  # the last iterate competes for best/ too
    finally:
        validation.close()
        venv.close()
    return out


def load_policy(path: str | Path | None = None) -> Policy:
    """The walking policy at ``path`` (a run folder or its ``policy.zip``; the shipped one, its
    sha256 checked, by default) with its observation normalisation."""
    if path is None:
        return load_policy_files(default_policy_path(), "the shipped walking policy", DEFAULT_SHA256)
    return load_policy_files(path, f"the walking policy {path}")


def rollout(policy: Policy, env: WalkTrackEnv, seconds: float, seed: int = 0) -> dict:
    """Run one episode; distance, speed, fall and joint tracking RMSE, plus the executed joint angles."""
    obs, _ = env.reset(seed=seed, options={"random_phase": False})
    steps = int(seconds * CONTROL_HZ)
    joints, root, sq = [], [], []
    fell = False
    for _ in range(steps):
        obs, _, terminated, truncated, info = env.step(policy(obs))
        joints.append(info["q"])
        root.append(info["root"])
        sq.append(info["pose_error"] / NUM_JOINTS)
        if terminated:
            fell = True
            break
        if truncated:
            break
    t = len(joints) / CONTROL_HZ
    distance = float(root[-1][0]) if root else 0.0
    return {
        "fell": fell,
        "seconds": t,
        "distance_m": distance,
        "speed_mps": distance / max(t, 1e-9),
        "tracking_rmse_rad": float(np.sqrt(np.mean(sq))) if sq else float("nan"),
        "motion": Motion(np.array(joints), CONTROL_HZ, "walk (executed)", {"root": np.array(root).tolist()}),
    }


def evaluate_walk(
    policy: Policy,
    episodes: int = 20,
    seconds: float = 20.0,
    randomize: bool = False,
    reference: Motion | None = None,
    obs_noise: float = 0.0,
    motor_strength: dict | None = None,
    seed: int = 0,
) -> dict:
    # the benchmark tracks one fixed walk (the pool's first) unless told which
    env = WalkTrackEnv(
        reference or default_reference(),
        randomize=randomize,
        obs_noise=obs_noise,
        episode_seconds=seconds,
        motor_strength=motor_strength,
    )
    try:
        runs = [rollout(policy, env, seconds, seed=seed + i) for i in range(episodes)]
    finally:
        env.close()
    falls = sum(r["fell"] for r in runs)
    return {
        "episodes": episodes,
        "falls": falls,
        "fall_rate": falls / episodes,
        "mean_distance_m": float(np.mean([r["distance_m"] for r in runs])),
        "mean_speed_mps": float(np.mean([r["speed_mps"] for r in runs])),
        "tracking_rmse_rad": float(np.mean([r["tracking_rmse_rad"] for r in runs])),
        "randomize": randomize,
        "obs_noise": obs_noise,
        "motor_strength": motor_strength or {},
        "seconds": seconds,
    }
