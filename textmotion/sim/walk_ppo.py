"""PPO (Stable-Baselines3) for ``WalkTrack-v0``: training, the shipped policy, running and evaluating it.

Observations are normalised by ``VecNormalize``; its statistics are stored beside the policy as
JSON (not pickle). The policy itself is an SB3 ``.zip``: SB3's loader unpickles parts of it, so
textmotion loads only the shipped policy and files the user names.

Training tracks synthetic walks and walks sampled from the diffusion model (so that the model's
walks can be executed), anneals the learning rate to zero (CleanRL's default), and keeps the
checkpoint with the fewest falls on validation episodes (SB3's ``EvalCallback`` convention), as
PPO's last iterate is often not its best.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, cast

import numpy as np

from .. import atomic
from ..motion import Motion
from ..robot import NUM_JOINTS
from .walk_env import CONTROL_HZ, WalkTrackEnv, default_reference, stride, synthetic_walks

LEARNING_RATE = 3e-4
PPO_DEFAULTS: dict[str, Any] = {
    "n_steps": 1024,  # environment steps per rollout and process (fewer with more processes, below)
    "batch_size": 512,  # minibatch of the PPO update
    "n_epochs": 10,  # passes over each rollout
    "gamma": 0.98,  # discount: about a one-second horizon at 50 Hz
    "gae_lambda": 0.95,  # generalised advantage estimation
    "clip_range": 0.2,  # PPO's ratio clip
    "ent_coef": 0.0,  # no entropy bonus: the exploration is the initial log std
    "vf_coef": 0.5,  # value loss weight
    "max_grad_norm": 0.5,  # gradient clip
    "policy_kwargs": {"net_arch": [256, 256], "log_std_init": -1.0},  # two 256-unit layers; action std e^-1
}
# Captions of the diffusion walks trained on; the seeds are not those of eval/walk_from_text.py.
MODEL_WALK_TEXTS = ("walk forward", "walk", "take a walk", "walk ahead", "keep walking", "walk slowly")
MODEL_WALK_SEED = 1000
VALIDATION_SEED = 10_000  # validation episodes; `walk eval` uses seeds from 0


def annealed(progress_remaining: float) -> float:
    """SB3 learning-rate schedule: linear from ``LEARNING_RATE`` to zero over the run."""
    return LEARNING_RATE * progress_remaining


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
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.running_mean_std import RunningMeanStd
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    torch.set_num_threads(1)  # a 256x256 MLP: more threads only contend with the simulators
    files = _policy_files(init) if init is not None else None  # a bad path fails before any simulator starts
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    n_envs = n_envs or os.cpu_count() or 1
    drawn = model_walks(generate, num_model_walks) if generate is not None else []
    references = [reference] if reference is not None else synthetic_walks() + drawn
    makers = [_make_env(references, randomize, seed + i, obs_noise) for i in range(n_envs)]
    envs = SubprocVecEnv(makers) if n_envs > 1 else DummyVecEnv(makers)
    venv = VecNormalize(envs, norm_obs=True, norm_reward=True, clip_obs=10.0, gamma=PPO_DEFAULTS["gamma"])
    params = dict(PPO_DEFAULTS)
    params["n_steps"] = max(64, params["n_steps"] // max(1, n_envs // 2))
    if files is None:
        model = PPO(
            "MlpPolicy",
            venv,
            learning_rate=annealed,
            seed=seed,
            verbose=1,
            tensorboard_log=str(out / "tb"),
            device="cpu",
            **params,
        )
        before = 0
    else:
        policy_path, stats_path = files
        stats = json.loads(stats_path.read_text())
        before = int(stats.get("info", {}).get("timesteps", 0))
        rms = cast(RunningMeanStd, venv.obs_rms)  # one observation space: one running mean
        rms.mean, rms.var = np.array(stats["mean"]), np.array(stats["var"])
        rms.count = float(max(before, 1))  # the statistics carry their own weight on
        model = PPO.load(str(policy_path), env=venv, device="cpu", tensorboard_log=str(out / "tb"))
    started = time.time()
    validation = WalkTrackEnv(references, randomize=randomize)
    callback = _checkpoint_callback(
        out,
        every=100_000,
        validate_every=validate_every,
        venv=venv,
        validation=validation,
        episodes=validation_episodes,
        before=before,
    )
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


def _validation_falls(model, venv, env: WalkTrackEnv, episodes: int) -> tuple[int, float]:
    """Falls and mean distance of the deterministic policy over ``episodes`` validation episodes."""
    policy = Policy(model, venv.obs_rms.mean.copy(), venv.obs_rms.var.copy(), venv.clip_obs, venv.epsilon)
    runs = [rollout(policy, env, 20.0, seed=VALIDATION_SEED + i) for i in range(episodes)]
    return sum(r["fell"] for r in runs), float(np.mean([r["distance_m"] for r in runs]))


def _checkpoint_callback(
    out: Path, every: int, validate_every: int, venv, validation: WalkTrackEnv, episodes: int, before: int
):
    """Every ``every`` environment steps a usable policy in ``checkpoints/`` (``policy.zip`` and its
    JSON normalisation); every ``validate_every`` steps a validation, the best so far in ``best/``
    (fewest falls, then the longest mean distance). ``before``: steps of the policy trained on."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Checkpoint(BaseCallback):
        def __init__(self):
            super().__init__()
            self.next, self.next_validation = every, validate_every
            self.best: tuple[int, float] | None = None

        def validate(self, info: dict) -> None:
            falls, distance = _validation_falls(self.model, venv, validation, episodes)
            print(f"validation at {self.num_timesteps} steps: {falls}/{episodes} falls, {distance:.1f} m", flush=True)
            if self.best is None or (falls, -distance) < (self.best[0], -self.best[1]):
                self.best = (falls, distance)
                save_policy(
                    self.model,
                    venv,
                    out / "best",
                    info
                    | {"validation_falls": falls, "validation_episodes": episodes, "validation_distance_m": distance},
                )

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next:
                self.next += every
                save_policy(
                    self.model,
                    venv,
                    out / "checkpoints" / f"step_{before + self.num_timesteps}",
                    {"timesteps": before + self.num_timesteps},
                )
            if self.num_timesteps >= self.next_validation:
                self.next_validation += validate_every
                self.validate({"timesteps": before + self.num_timesteps})
            return True

    return Checkpoint()


def save_policy(model, venv, out: Path, info: dict) -> None:
    out.mkdir(parents=True, exist_ok=True)
    atomic.write_with(out / "policy.zip", lambda tmp: model.save(str(tmp)))
    stats = {
        "mean": venv.obs_rms.mean.tolist(),
        "var": venv.obs_rms.var.tolist(),
        "clip_obs": venv.clip_obs,
        "epsilon": venv.epsilon,
        "info": info,
    }
    atomic.write_json(out / "vecnormalize.json", stats, indent=None)


@dataclass
class Policy:
    """A trained policy with its observation normalisation, as a plain callable obs -> action."""

    model: Any  # a stable-baselines3 PPO (or anything with its ``predict``)
    mean: np.ndarray
    var: np.ndarray
    clip: float
    epsilon: float
    name: str = "a PPO policy"  # what it is, in words

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        norm = np.clip((obs - self.mean) / np.sqrt(self.var + self.epsilon), -self.clip, self.clip)
        action, _ = self.model.predict(norm.astype(np.float32), deterministic=True)
        return action


def _policy_files(path: str | Path) -> tuple[Path, Path]:
    """The policy ``.zip`` and its normalisation ``.json`` for a run folder or a policy file."""
    from ..errors import TextMotionError

    path = Path(path)
    if not path.exists():
        raise TextMotionError(f"{path}: no such policy (give a run folder or its policy.zip)")
    if path.is_dir():
        path = path / "policy.zip"
    stats_path = path.with_name("vecnormalize.json") if path.name == "policy.zip" else path.with_suffix(".json")
    if not path.exists() or not stats_path.exists():
        raise TextMotionError(f"{path}: no policy there (need {path.name} and {stats_path.name})")
    return path, stats_path


def load_policy(path: str | Path | None = None) -> Policy:
    """Load ``policy.zip`` (the shipped one by default) and the ``vecnormalize.json`` beside it."""
    from stable_baselines3 import PPO

    path, stats_path = _policy_files(path or default_policy_path())
    stats = json.loads(stats_path.read_text())
    model = PPO.load(str(path), device="cpu")
    return Policy(model, np.array(stats["mean"]), np.array(stats["var"]), stats["clip_obs"], stats["epsilon"])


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
