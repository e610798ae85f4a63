"""What the two PPO trainers (``walk_ppo``, ``track_ppo``) share: the hyperparameters, the
learning-rate schedule, the vectorised and normalised environments, a policy as a plain callable,
its files, and the callback that writes checkpoints and keeps the best validated policy.

A policy is stored as SB3's ``policy.zip`` with ``vecnormalize.json`` beside it (the observation
statistics as JSON, never a pickle of ours). SB3's loader unpickles parts of the ``.zip``, so
textmotion loads only the shipped policies (pinned by their sha256) and files the user names.
"""

from __future__ import annotations

import json
import os
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

import numpy as np

from .. import atomic
from ..errors import TextMotionError

LEARNING_RATE = 3e-4  # annealed linearly to zero over the run (``annealed``), CleanRL's default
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
CHECKPOINT_EVERY = 100_000  # environment steps between checkpoints (what ``--resume`` goes on from)


def annealed(progress_remaining: float) -> float:
    """SB3 learning-rate schedule: linear from ``LEARNING_RATE`` to zero over the run."""
    return LEARNING_RATE * progress_remaining


# the schedule a saved PPO goes on with, given rather than unpickled from its file: the function
# is named there by the module that held it when it was saved
SCHEDULE = {"learning_rate": annealed, "lr_schedule": annealed}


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


def vectorized(makers: list[Callable[[], Any]]):
    """The environments of ``makers`` in processes (one each, or in this process for one) behind
    ``VecNormalize``: observations and rewards normalised by running statistics."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    envs = SubprocVecEnv(makers) if len(makers) > 1 else DummyVecEnv(makers)
    return VecNormalize(envs, norm_obs=True, norm_reward=True, clip_obs=10.0, gamma=PPO_DEFAULTS["gamma"])


def new_or_resumed(venv, seed: int, tensorboard: Path, overrides: dict | None = None, start: Path | None = None):
    """(PPO, environment steps it was trained for): a new PPO on ``venv`` (``PPO_DEFAULTS`` with
    ``overrides``; the rollout shortened as processes are added, so an update sees about the
    same number of steps), or the policy saved at ``start`` with its observation statistics."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    torch.set_num_threads(1)  # a 256x256 MLP: more threads only contend with the simulators
    if start is None:
        params = PPO_DEFAULTS | (overrides or {})
        params["n_steps"] = max(64, params["n_steps"] // max(1, venv.num_envs // 2))
        model = PPO("MlpPolicy", venv, learning_rate=annealed, seed=seed, verbose=0, device="cpu", **params)
        model.tensorboard_log = str(tensorboard)
        return model, 0
    model, stats = _read_policy(start, env=venv, tensorboard_log=str(tensorboard))
    before = int(stats.get("info", {}).get("timesteps", 0))
    rms = cast(RunningMeanStd, venv.obs_rms)  # one observation space: one running mean
    rms.mean, rms.var = np.array(stats["mean"]), np.array(stats["var"])
    rms.count = float(max(before, 1))  # the statistics carry their own weight on
    return model, before


def current_policy(model, venv) -> Policy:
    """The deterministic policy of ``model`` with ``venv``'s observation statistics as they are now."""
    return Policy(model, venv.obs_rms.mean.copy(), venv.obs_rms.var.copy(), venv.clip_obs, venv.epsilon)


def checkpoints(
    out: Path,
    venv,
    before: int,
    validate_every: int,
    score: Callable[[Policy], tuple[tuple, dict, str]],
    best: tuple | None = None,
):
    """An SB3 callback: every ``CHECKPOINT_EVERY`` environment steps a usable policy in
    ``out/checkpoints/step_N``; every ``validate_every`` steps ``score`` (the policy -> a key,
    lower is better, the figures to store and a line to print) and the best so far in
    ``out/best`` (SB3's ``EvalCallback`` convention: PPO's last iterate is often not its best).
    ``before``: steps the policy was trained for already; ``best``: the key to beat."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Checkpoints(BaseCallback):
        def __init__(self):
            super().__init__()
            self.next, self.next_validation, self.best = CHECKPOINT_EVERY, validate_every, best
            self.started = 0

        def _on_training_start(self) -> None:
            # a resumed PPO counts its steps on from its file's, a fine-tuned one from zero: the
            # steps of this call are what is counted past ``started``
            self.started = self.num_timesteps

        @property
        def steps(self) -> int:
            """Environment steps of this call."""
            return self.num_timesteps - self.started

        def validate(self, info: dict | None = None) -> None:
            """Score the policy now; kept in ``best/`` where it beats the best so far."""
            steps = before + self.steps
            key, figures, line = score(current_policy(self.model, venv))
            print(f"validation at {steps} steps: {line}", flush=True)
            if self.best is None or key < self.best:
                self.best = key
                save_policy(self.model, venv, out / "best", (info or {"timesteps": steps}) | figures)

        def _on_step(self) -> bool:
            steps = before + self.steps
            if self.steps >= self.next:
                self.next += CHECKPOINT_EVERY
                save_policy(self.model, venv, out / "checkpoints" / f"step_{steps:09d}", {"timesteps": steps})
            if self.steps >= self.next_validation:
                self.next_validation += validate_every
                self.validate()
            return True

    return Checkpoints()


def save_policy(model, venv, out: Path, info: dict) -> None:
    """``policy.zip`` and ``vecnormalize.json`` (the observation statistics and ``info``) in ``out``."""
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


def policy_files(path: str | Path) -> tuple[Path, Path]:
    """The policy ``.zip`` and its normalisation ``.json`` for a run folder or a policy file."""
    path = Path(path)
    if not path.exists():
        raise TextMotionError(f"{path}: no such policy (give a run folder or its policy.zip)")
    if path.is_dir():
        path = path / "policy.zip"
    stats_path = path.with_name("vecnormalize.json") if path.name == "policy.zip" else path.with_suffix(".json")
    if not path.exists() or not stats_path.exists():
        raise TextMotionError(f"{path}: no policy there (need {path.name} and {stats_path.name})")
    if not zipfile.is_zipfile(path):  # a truncated download or copy, caught before any work starts
        raise TextMotionError(f"{path}: not a policy file (SB3 saves a policy as a .zip archive)")
    return path, stats_path


def _read_policy(path: str | Path, name: str | None = None, sha256: str | None = None, **load: Any) -> tuple[Any, dict]:
    """(the SB3 PPO saved at ``path``, a run folder or its ``policy.zip``, loaded with ``load``;
    its statistics file as a dict): a damaged file is a ``TextMotionError`` naming it, not
    SB3's traceback. A shipped one (``name``, ``sha256``) is checked before SB3 unpickles it."""
    from stable_baselines3 import PPO

    policy_path, stats_path = policy_files(path)
    if sha256 is not None:
        from ..text import check_pinned

        check_pinned(policy_path, sha256, name or str(policy_path), TextMotionError)
    try:
        stats = json.loads(stats_path.read_text())
        if not all(key in stats for key in ("mean", "var", "clip_obs", "epsilon")):
            raise ValueError("its statistics lack mean, var, clip_obs or epsilon")
        model = PPO.load(str(policy_path), device="cpu", custom_objects=SCHEDULE, **load)
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as e:  # json's decode error is a ValueError
        raise TextMotionError(f"{policy_path}: cannot read the policy: {e}") from None
    return model, stats


def load_policy(path: str | Path, name: str, sha256: str | None = None) -> Policy:
    """The policy at ``path`` (a run folder or its ``policy.zip``) with its normalisation, called
    ``name``; a shipped one is checked against its ``sha256`` before SB3 unpickles it."""
    model, stats = _read_policy(path, name, sha256)
    return Policy(
        model,
        np.array(stats["mean"]),
        np.array(stats["var"]),
        stats["clip_obs"],
        stats["epsilon"],
        name,
    )


def default_processes() -> int:
    """One environment process per core."""
    return os.cpu_count() or 1
