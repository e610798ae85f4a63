"""A few-step student distilled from a checkpoint: it reaches the teacher's draws in its own steps,
samples with them by default, and its run folder is guarded and resumable as training's is."""

import copy

import numpy as np
import pytest
import torch

from textmotion.api import load_model
from textmotion.cli import main
from textmotion.dataset import load_dataset
from textmotion.diffusion.model import MotionDiffusion, within_limits
from textmotion.distill import DistillConfig, distill, student_loss
from textmotion.text import TextEncoder
from textmotion.training import ClipBank, ConfigError


def _distance(student: MotionDiffusion, teacher: MotionDiffusion, bank: ClipBank, steps: int) -> float:
    """The student's ``student_loss`` against the teacher's draws of four batches of captions."""
    rng, total = np.random.default_rng(7), 0.0
    for _ in range(4):
        _, mask, pooled, tokens, pad, count = bank.batch(rng, 8)
        frames = int(mask.sum(1).min())
        n = teacher.padded_frames(frames)
        noise = torch.randn(len(pooled), n, 14, generator=torch.Generator().manual_seed(int(rng.integers(1000))))
        target = teacher.normalize(
            teacher.sample(pooled, tokens, pad, frames, count=count, constrain=within_limits(25.0), start=noise)
        )
        with torch.no_grad():
            condition = student.sampling_condition(frames, n, pooled, tokens, pad, 1.0, count)
            total += float(student_loss(student, target, noise, frames, condition, steps))
    return total / 4


def test_the_student_lands_nearer_the_teachers_draws_in_two_steps_and_samples_with_them(tiny_run, tmp_path):
    data, teacher_path, _ = tiny_run
    config = DistillConfig(steps=60, batch_size=8, lr=1e-3, checkpoint_every=30)
    out = distill(teacher_path, data, tmp_path / "student", config, progress=False)
    teacher = MotionDiffusion.load(teacher_path)[0]
    student = MotionDiffusion.load(out)[0]
    bank = ClipBank(load_dataset(data, split="train"), 25.0, TextEncoder(), 32, teacher.frame_multiple, False)
    before = _distance(copy.deepcopy(teacher), teacher, bank, 2)  # the teacher's own weights in two steps
    after = _distance(student, teacher, bank, 2)
    assert after < 0.8 * before, (before, after)

    model = load_model(out, jit=False)
    assert model.sampling == {"sampler": "ddim", "steps": 2}
    motion = model.generate("wave goodbye", duration=2.0, seed=0, physics=False)[0]
    assert (motion.metadata["sampler"], motion.metadata["steps"]) == ("ddim", 2)
    asked = model.generate("wave goodbye", duration=2.0, seed=0, physics=False, steps=4, sampler="dpmpp")[0]
    assert (asked.metadata["sampler"], asked.metadata["steps"]) == ("dpmpp", 4)  # what is asked wins


def test_a_student_run_is_neither_replaced_nor_resumed_from_nothing(tiny_run, tmp_path, capsys):
    data, teacher_path, _ = tiny_run
    config = DistillConfig(steps=2, batch_size=4, checkpoint_every=1)
    distill(teacher_path, data, tmp_path / "s", config, progress=False)
    with pytest.raises(ConfigError, match="already holds"):
        distill(teacher_path, data, tmp_path / "s", config, progress=False)
    args = ["distill", "--data", str(data), "--model", str(teacher_path), "--steps", "2"]
    assert main([*args, "--out", str(tmp_path / "none"), "--resume"]) == 2
    assert "no run to resume" in capsys.readouterr().err
    resumed = distill(teacher_path, data, tmp_path / "s", DistillConfig(steps=3, batch_size=4), resume=True)
    assert MotionDiffusion.load(resumed)[1]["step"] == 3
    with pytest.raises(ConfigError, match="student_steps"):
        DistillConfig(student_steps=8, teacher_steps=8).check()
