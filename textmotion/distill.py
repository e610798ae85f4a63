"""Distil a diffusion checkpoint into a few-step student: ``textmotion distill``.

The teacher draws a motion for a training caption as ``generate`` draws it (DPM-Solver++ at its
default steps, each step's prediction kept within the velocity limits). The student starts as a
copy of the teacher and learns to land on the same motion from the same noise in
``student_steps`` DDIM steps: its first step from the noise itself, each later one from the
sample its own previous step led to (detached), which is what it meets when it samples. This is
knowledge distillation along the teacher's deterministic trajectory (Luhman & Luhman 2021, as
MotionLCM's student jumps to the end of the teacher's ODE); no training data is used beyond the
captions and their lengths, so the student copies the teacher's choices rather than the data's.

The student is saved as a checkpoint like any other, with ``sampling`` in its config (the
sampler and steps it was distilled for), which the API then uses by default.
"""

from __future__ import annotations

import copy
import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from torch.nn import functional as F

from .dataset import load_dataset
from .defaults import DEFAULT_STEPS
from .diffusion.model import MotionDiffusion, within_limits
from .diffusion.schedule import DDIMSampler
from .robot import NUM_JOINTS
from .text import TextEncoder, file_sha256
from .training import ClipBank, ConfigError, check_run_folder, load_state, save_state

STUDENT_SAMPLER = "ddim"  # first order: a step uses the prediction alone, with no history to match


@dataclass
class DistillConfig:
    student_steps: int = 2  # DDIM steps the student samples with
    teacher_steps: int = DEFAULT_STEPS  # DPM-Solver++ steps of the teacher's draws it learns to reach
    steps: int = 3000  # optimisation steps
    batch_size: int = 32  # captions per step, each with its own noise
    lr: float = 1e-4  # a tenth of training's: the student starts from the teacher's weights
    ema_decay: float = 0.995  # the saved student is the average of its recent weights
    checkpoint_every: int = 250  # steps between saves of the student and the resumable state
    seed: int = 0

    def check(self) -> None:
        for name, ok in (
            ("student_steps", 1 <= self.student_steps < self.teacher_steps),
            ("teacher_steps", self.teacher_steps >= 2),
            ("steps", self.steps >= 1),
            ("batch_size", self.batch_size >= 1),
            ("lr", self.lr > 0),
            ("ema_decay", 0 <= self.ema_decay < 1),
            ("checkpoint_every", self.checkpoint_every >= 1),
        ):
            if not ok:
                raise ConfigError(f"distill: {name} = {getattr(self, name)!r} is out of range")


def _masked_mse(pred: torch.Tensor, target: torch.Tensor, frames: int) -> torch.Tensor:
    """Over the clip's frames only: the padding after them is cut off from every sample."""
    return F.mse_loss(pred[:, :frames], target[:, :frames])


STATE = "distill_state.safetensors"  # the resumable state in the run folder


def _state_path(out: Path) -> Path:
    return out / STATE


def student_loss(
    student: MotionDiffusion, target: torch.Tensor, noise: torch.Tensor, frames: int, condition, steps: int
) -> torch.Tensor:
    """The mean over the student's ``steps`` DDIM steps of its prediction's distance to the
    teacher's normalised draw ``target`` [B, T, J], starting from the teacher's ``noise``."""
    sampler = DDIMSampler(student.schedule)
    sampler.set_timesteps(steps)
    constrain = within_limits(student.config.fps)
    x, loss = noise, noise.new_zeros(())
    for i, t in enumerate(sampler.timesteps):
        x0 = student.denoise(x, torch.full((len(x),), int(t), dtype=torch.long), condition)
        loss = loss + _masked_mse(x0, target, frames)
        with torch.no_grad():  # the next step starts where this one leads, as when sampling
            kept = torch.cat([student.normalize(constrain(student.denormalize(x0[:, :frames]))), x0[:, frames:]], 1)
            x = sampler.step(kept, i, x)
    return loss / steps


def _weights_sha256(path: str | Path) -> str:
    """The sha256 of a checkpoint's weights file (a run folder's or the file itself)."""
    path = Path(path)
    return file_sha256(path / "model.safetensors" if path.is_dir() else path)


def distill_step(teacher: MotionDiffusion, student: MotionDiffusion, opt, batch: tuple, cfg: DistillConfig) -> float:
    """One optimisation step on a ``ClipBank`` batch: the teacher draws each caption's motion
    from fresh noise, and the student learns to reach it from the same noise (``student_loss``)."""
    _, mask, pooled, tokens, pad, count = batch
    frames = int(mask.sum(1).min())  # the batch's shortest clip: a draw has one length
    n = teacher.padded_frames(frames)
    noise = torch.randn(len(pooled), n, NUM_JOINTS)
    constrain = within_limits(teacher.config.fps)
    target = teacher.sample(
        pooled, tokens, pad, frames, steps=cfg.teacher_steps, count=count, constrain=constrain, start=noise
    )
    condition = student.sampling_condition(frames, n, pooled, tokens, pad, 1.0, count)
    loss = student_loss(student, teacher.normalize(target), noise, frames, condition, cfg.student_steps)
    opt.zero_grad(set_to_none=True)
    loss.backward()
    torch.nn.utils.clip_grad_norm_(student.unet.parameters(), 1.0)
    opt.step()
    return loss.item()


def distill(
    teacher_path: str | Path,
    data: str | Path,
    out: str | Path,
    config: DistillConfig | None = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: bool = True,
) -> Path:
    """Distil the checkpoint at ``teacher_path`` on the captions of ``data``'s training split into
    ``out`` (a checkpoint folder, resumable with ``resume``); returns the folder."""
    # one function: a trainer read top to bottom as ``training.train`` is (setup, loop, files)
    from tqdm import tqdm

    cfg = config or DistillConfig()
    cfg.check()
    out = Path(out)
    check_run_folder(out, resume, overwrite, state_name=STATE)
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    teacher, teacher_config = MotionDiffusion.load(teacher_path)
    teacher.requires_grad_(False)
    student = copy.deepcopy(teacher).train()
    # only the UNet learns: the text, kind and count embeddings stay the teacher's
    student.requires_grad_(False)
    student.unet.requires_grad_(True)
    ema = copy.deepcopy(student).eval()
    opt = torch.optim.AdamW(student.unet.parameters(), lr=cfg.lr)
    encoder = TextEncoder()
    bank = ClipBank(
        load_dataset(data, split="train"),
        teacher.config.fps,
        encoder,
        teacher.config.max_tokens,
        teacher.frame_multiple,
        progress,
        count_levels=teacher.config.count_levels,
    )
    out.mkdir(parents=True, exist_ok=True)
    step = 0
    if resume:
        step, rng_state = load_state(_state_path(out), student, ema, opt, "cpu")
        rng.bit_generator.state = rng_state
    sampling = {"sampler": STUDENT_SAMPLER, "steps": cfg.student_steps}
    extra = {
        key: value
        for key, value in teacher_config.items()
        if key not in asdict(teacher.config)  # the teacher's heads, data and training record
    } | {"sampling": sampling, "distilled": {"teacher_sha256": _weights_sha256(teacher_path), "config": asdict(cfg)}}
    bar = tqdm(total=cfg.steps, initial=step, desc="distill", unit="step", disable=not progress, dynamic_ncols=True)
    started, smoothed = time.time(), float("nan")
    try:
        while step < cfg.steps:
            loss = distill_step(teacher, student, opt, bank.batch(rng, cfg.batch_size), cfg)
            with torch.no_grad():
                for e, p in zip(ema.unet.parameters(), student.unet.parameters(), strict=True):
                    e.lerp_(p, 1 - min(cfg.ema_decay, (1 + step) / (10 + step)))
            step += 1
            smoothed = loss if math.isnan(smoothed) else 0.98 * smoothed + 0.02 * loss
            bar.set_postfix(loss=f"{smoothed:.4f}")
            bar.update(1)
            if step % 50 == 0:
                record = {"step": step, "loss": smoothed, "time_s": round(time.time() - started, 1)}
                with open(out / "log.jsonl", "a") as f:
                    f.write(json.dumps(record) + "\n")
            if step % cfg.checkpoint_every == 0 or step == cfg.steps:
                ema.save(out, extra | {"step": step})
                save_state(_state_path(out), student, ema, opt, step, rng, {"config": json.dumps(asdict(cfg))})
    finally:
        bar.close()
    return out
