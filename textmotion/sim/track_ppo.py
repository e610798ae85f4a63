"""PPO (Stable-Baselines3) for ``TrackMotion-v0``: one policy that executes any generated motion,
its training (resumable, with the best validated checkpoint kept) and ``execute``.

Training tracks clips of every kind: the synthetic library's (``SYNTHETIC_PER_KIND`` each) and the
shipped model's own samples (``MODEL_PER_KIND`` each, and ``MODEL_COMPOSED``: sequences and actions
at the same time), 1-10 s. The policy and its observation normalisation are stored as the walk
policy's are (``sim.ppo``: an SB3 ``.zip`` and JSON statistics, no pickle of ours).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import TextMotionError
from ..motion import Motion
from ..robot import EFFORT_LIMIT, JOINT_NAMES, NUM_JOINTS
from .planar import CONTROL_HZ
from .ppo import (
    Policy,
    checkpoints,
    current_policy,
    default_processes,
    load_policy,
    new_or_resumed,
    policy_files,
    save_policy,
    vectorized,
)
from .track_env import STAND_AFTER, Clip, TrackMotionEnv, clip

SYNTHETIC_PER_KIND = 4  # synthetic clips of each kind trained on
MODEL_PER_KIND = 4  # the shipped model's samples of each kind trained on, each for its own caption
MODEL_COMPOSED = (  # sequences and simultaneous actions, sampled from the shipped model
    "wave, then nod",
    "walk while waving",
    "squat, then jump",
    "raise both arms, then bow",
    "march while clapping",
    "kick with your left leg, then punch with your right",
    "walk forward, then look up",
    "jump twice, then wave",
    "step forward, then squat",
    "run, then bow",
)
VALIDATION_PER_KIND = 1  # held-out clips per kind (synthetic, and the model's) that choose the best checkpoint
TRACK_SEED = 2000
# Where tracking's PPO differs from the walk's (``PPO_DEFAULTS``): 43 kinds of clips give far more
# varied advantages than one stride, and ten full epochs moved the policy by a KL of 0.06 per
# update (45% of ratios clipped); the epochs stop once the KL passes 1.5 x this
TRACK_PPO = {"target_kl": 0.02}


# sha256 of the shipped policy (``train/README.md``): a changed or damaged file is refused
DEFAULT_SHA256 = "589db05ea167ef67398622e675b966e75301b0e21c7f8f8b9cfa1616b90dc8c9"


def default_policy_path() -> Path:
    return Path(str(resources.files("textmotion") / "assets" / "track_policy.zip"))


def references(
    seed: int = TRACK_SEED,
    per_kind: int = SYNTHETIC_PER_KIND,
    generate: Callable[..., list[Motion]] | None = None,
    model_per_kind: int = MODEL_PER_KIND,
    composed: tuple[str, ...] = MODEL_COMPOSED,
) -> list[Clip]:
    """The clips a tracking policy trains on, named by kind: the synthetic library's, and where the
    caller passes the model's ``generate`` (``TextMotionModel.generate``), its samples of every kind,
    each for a caption of the kind's training templates (so that the words vary as users' do), and
    of ``composed`` (sim does not load models: the caller does)."""
    from ..kinds import KINDS
    from ..synth import KINDS as PROGRAMS
    from ..synth import captions, draw_tags, sample_clip

    rng = np.random.default_rng(seed)
    clips = [clip(sample_clip(rng, kind=k).motion, k) for k in KINDS for _ in range(per_kind)]
    if generate is None:
        return clips
    for i, k in enumerate(KINDS):
        for j in range(model_per_kind):
            text = captions(PROGRAMS[k], draw_tags(PROGRAMS[k], rng), rng, 1)[0][0]
            try:
                (m,) = generate(text, seed=seed + 10 * i + j, allow_unknown=True)
            except TextMotionError:  # a caption the model refuses or cannot fit: draw by the kind's name
                (m,) = generate(k.replace("_", " "), seed=seed + 10 * i + j, allow_unknown=True)
            clips.append(clip(m, k))
    for i, text in enumerate(composed):
        clips += [clip(m, "composed") for m in generate(text, seed=seed + 1000 + i)]
    return clips


def validation_clips(generate: Callable[..., list[Motion]] | None = None, seed: int = TRACK_SEED + 1) -> list[Clip]:
    """Clips of every kind that training never sees (other seeds and captions), synthetic and, with
    ``generate``, the model's: what picks the best checkpoint."""
    return references(
        seed, per_kind=VALIDATION_PER_KIND, generate=generate, model_per_kind=VALIDATION_PER_KIND, composed=()
    )


def train_tracker(
    out: str | Path,
    timesteps: int = 4_000_000,
    n_envs: int | None = None,
    clips: list[Clip] | None = None,
    randomize: bool = True,
    obs_noise: float = 0.01,
    seed: int = 0,
    resume: bool = False,
    progress: bool = True,
    validate_every: int = 250_000,
    held_out: list[Clip] | None = None,
    init: str | Path | None = None,
) -> Path:
    """Train (or with ``resume`` go on training) a tracking policy into ``out``: ``policy.zip`` and
    ``vecnormalize.json`` (the last iterate), ``best/`` (fewest validation falls), ``checkpoints/``
    every 100 000 steps, TensorBoard logs. ``timesteps`` counts the policy's whole training, resumed
    or not; ``held_out``: the clips whose falls choose ``best/`` (default ``validation_clips()``);
    ``init``: a saved policy (a run folder or its ``policy.zip``) to go on training in a new run, its
    steps counted in ``timesteps`` and its own validation the score that ``best/`` starts from."""
    # one function: a CleanRL-style trainer, setup, learn and save in the order they happen, every
    # setting in sight; the environment factory and the scorer are closures over its settings
    run = Path(out)
    latest = check_run(run, resume)
    if init is not None:
        policy_files(init)  # a bad path fails before any simulator starts
    run.mkdir(parents=True, exist_ok=True)
    clips = clips if clips is not None else references()
    validation_set = held_out if held_out is not None else validation_clips()
    n_envs = n_envs or default_processes()

    def make(i: int):
        def build():
            from stable_baselines3.common.monitor import Monitor

            env = Monitor(TrackMotionEnv(clips, randomize=randomize, obs_noise=obs_noise))
            env.reset(seed=seed + i)
            return env

        return build

    venv = vectorized([make(i) for i in range(n_envs)])
    start = latest if latest is not None else None if init is None else Path(init)
    model, before = new_or_resumed(venv, seed, run / "tb", TRACK_PPO, start)
    if start is not None:
        print(f"{'resuming' if latest else 'going on training'} {start} at {before} steps", flush=True)
    validation = TrackMotionEnv(validation_set, curriculum=False)

    def score(policy: Policy) -> tuple[tuple, dict, str]:
        """Fewest falls on the held-out clips, then the lowest tracking RMSE."""
        runs = [execute_clip(policy, validation, i) for i in range(len(validation_set))]
        falls, rmse = sum(r.fell for r in runs), float(np.mean([r.tracking_rmse_rad for r in runs]))
        figures = {"validation_falls": falls, "validation_clips": len(runs), "rmse": rmse}
        return (falls, rmse), figures, f"{falls}/{len(runs)} falls, RMSE {rmse:.3f} rad"

    best_path = run / "best" / "vecnormalize.json"
    best = None
    if best_path.exists():  # resumed: the best so far is the one to beat
        kept = json.loads(best_path.read_text())["info"]
        best = (kept["validation_falls"], kept.get("rmse", float("inf")))
    elif init is not None:  # a policy trained on must beat where it started, or best/ keeps that
        best, figures, line = score(current_policy(model, venv))
        print(f"validation of {init}: {line}", flush=True)
        save_policy(model, venv, run / "best", {"timesteps": before, "init": str(init)} | figures)
    callback = checkpoints(run, venv, before, validate_every, score, best)
    started = time.time()
    try:
        model.learn(
            total_timesteps=max(0, timesteps - before),
            progress_bar=progress,
            callback=callback,
            reset_num_timesteps=latest is None,
        )
        info = {
            "timesteps": timesteps,
            "n_envs": n_envs,
            "train_seconds": time.time() - started,
            "clips": len(clips),
            "randomize": randomize,
            "seed": seed,
            "init": str(init) if init else None,
        }
        save_policy(model, venv, run, info)
        callback.validate(info)  # the last iterate competes for best/ too
    finally:
        validation.close()
        venv.close()
    return run


def check_run(run: Path, resume: bool) -> Path | None:
    """The checkpoint to resume from (None for a new run), or a ``TextMotionError``: ``--resume``
    without a run, or a new run over one. Callers check before the work of gathering clips."""
    latest = _latest_checkpoint(run) if resume else None
    if resume and latest is None:
        raise TextMotionError(f"{run}: no run to resume (no checkpoints/ there)")
    if not resume and ((run / "policy.zip").exists() or (run / "checkpoints").exists()):
        raise TextMotionError(f"{run} holds a run: --resume it or choose another --out")
    return latest


def _latest_checkpoint(out: Path) -> Path | None:
    found = sorted((out / "checkpoints").glob("step_*/policy.zip"))
    return found[-1].parent if found else None


class PDTargets:
    """No policy: zero residuals, so the motors follow the reference's PD targets alone. What
    ``execute`` runs where no tracking policy is shipped or named, and the baseline a policy must beat."""

    name = "the reference's PD targets (no policy)"

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.zeros(NUM_JOINTS, dtype=np.float32)


def default_tracker() -> Policy | PDTargets:
    """The shipped tracking policy, or ``PDTargets`` where none is shipped."""
    return load_tracker() if default_policy_path().exists() else PDTargets()


def load_tracker(path: str | Path | None = None) -> Policy:
    """The tracking policy at ``path`` (a run folder or its ``policy.zip``; the shipped one, its
    sha256 checked, by default) with its observation normalisation."""
    if path is None:
        shipped = default_policy_path()
        stat = shipped.stat()
        return _shipped(str(shipped), stat.st_mtime_ns, stat.st_size, DEFAULT_SHA256)
    return load_policy(path, f"the tracking policy {path}")


@lru_cache(maxsize=1)
def _shipped(path: str, mtime_ns: int, size: int, sha256: str) -> Policy:
    # loaded and its hash checked once per file as it is (about 30 ms): the judge of
    # ``generate(..., execute=True)`` executes several draws; a changed file or pin loads again
    return load_policy(path, "the shipped tracking policy", sha256)


@dataclass
class Execution:
    """What the robot did when the policy executed a motion (``execute``)."""

    motion: Motion  # the executed joint angles; ``metadata["pelvis"]``: x, height change, pitch per frame
    reference: Motion  # what it tracked: the motion at the control rate, then its last pose held
    fell: bool
    fall_time_s: float | None
    tracking_rmse_rad: float
    pelvis_error_m: float  # RMS distance of the pelvis (x and height) from the reference's
    joint_rmse_rad: dict[str, float] = field(default_factory=dict)
    reference_s: float = 0.0  # the clip's length, without the standing after it
    executed_by: str = ""  # the policy, in words
    cause: str | None = None  # what the fall shows in figures: feet on the floor, motors at their limit

    def to_dict(self) -> dict:
        return {
            "executed_by": self.executed_by,
            "fell": self.fell,
            "fall_time_s": self.fall_time_s,
            "tracking_rmse_rad": self.tracking_rmse_rad,
            "pelvis_error_m": self.pelvis_error_m,
            "joint_rmse_rad": self.joint_rmse_rad,
            "reference_s": self.reference_s,
            "stand_after_s": STAND_AFTER,
            "cause": self.cause,
        }


def execute_clip(policy: Policy | PDTargets, env: TrackMotionEnv, index: int, seed: int = 0) -> Execution:
    """Run ``policy`` on ``env``'s clip ``index`` from its first frame to the end of its standing."""
    assert env.sim is not None
    obs, _ = env.reset(seed=seed, options={"clip": index})
    ref = env.clips[index]
    joints, roots, torques, feet, fell_at = [ref.q[0]], [ref.root[0]], [], [], None
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        joints.append(info["q"])
        roots.append(info["root"])
        torques.append(env.sim.torques())
        feet.append(env.sim.feet_down())
        if terminated:
            fell_at = info["frame"] / CONTROL_HZ
            break
        if truncated:
            break
    q, root = np.array(joints), np.array(roots)
    err = q - ref.q[: len(q)]
    pelvis = root[:, :2] - ref.root[: len(q), :2]
    executed = Motion(
        q.astype(np.float32),
        CONTROL_HZ,
        f"{ref.name} (executed)",
        {"pelvis": root.tolist(), "fell": fell_at is not None},
    )
    cause = None
    if fell_at is not None:
        cause = fall_cause(
            np.array(torques), EFFORT_LIMIT * env.strength, np.array(feet), root[-1] - ref.root[len(q) - 1]
        )
    return Execution(
        executed,
        Motion(ref.q.astype(np.float32), CONTROL_HZ, ref.name),
        fell_at is not None,
        fell_at,
        float(np.sqrt((err**2).mean())),
        float(np.sqrt((pelvis**2).sum(1).mean())),
        {n: float(np.sqrt((err[:, j] ** 2).mean())) for j, n in enumerate(JOINT_NAMES)},
        ref.frames / CONTROL_HZ - STAND_AFTER,
        policy.name,
        cause,
    )


CAUSE_WINDOW = 0.5  # s before a fall whose contacts and torques explain it
AT_LIMIT = 0.95  # of a motor's effort limit: the motor gives all it has


def fall_cause(torques: np.ndarray, limits: np.ndarray, feet: np.ndarray, error: np.ndarray) -> str:
    """A fall in figures, from the last ``CAUSE_WINDOW`` s of the control steps: how far the pelvis
    was off the reference's, which feet were on the floor, and the motors at their effort limit.

    ``torques`` [T, 14] applied N m, ``limits`` [14] N m, ``feet`` [T, 2] (left, right down),
    ``error`` the pelvis (x, height, pitch) minus the reference's at the fall."""
    n = max(1, int(CAUSE_WINDOW * CONTROL_HZ))
    t, f = torques[-n:], feet[-n:]
    saturated = (np.abs(t) >= AT_LIMIT * limits).mean(0)
    worst = [j for j in np.argsort(-saturated) if saturated[j] >= 0.2][:2]
    motors = (
        ", ".join(
            f"{JOINT_NAMES[j]} at its {limits[j]:.0f} N m limit {100 * saturated[j]:.0f}% of the time" for j in worst
        )
        or "no motor at its limit"
    )
    left, right = f.mean(0)
    contact = f"left foot down {100 * left:.0f}%, right {100 * right:.0f}%, both off {100 * (~f.any(1)).mean():.0f}%"
    return (
        f"pelvis {error[0]:+.2f} m forward, {error[1]:+.2f} m up and {error[2]:+.2f} rad pitch off the reference; "
        f"in the {CAUSE_WINDOW:g} s before: {contact}; {motors}"
    )


def execute(
    motion: Motion, policy: Policy | PDTargets | None = None, randomize: bool = False, seed: int = 0
) -> Execution:
    """Execute ``motion`` in physics with a tracking policy (default: ``default_tracker``): what the
    robot actually did, and whether it fell, in the sagittal plane."""
    env = TrackMotionEnv([clip(motion)], randomize=randomize, curriculum=False)
    try:
        return execute_clip(policy or default_tracker(), env, 0, seed=seed)
    finally:
        env.close()
