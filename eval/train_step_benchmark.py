"""Seconds per training step of a recipe's UNet with each activation (a benchmark, not a test).

    python eval/train_step_benchmark.py [--config train/default.toml] [--rounds 3]
        [--out eval/results/train_step.md]

One step is what ``textmotion train`` spends per step on the model: the loss (forward), its
backward and the AdamW update, on a batch of the recipe's size of ``--frames`` frames (a 5.6-s
clip at 25 fps: the middle of the data's 1-10 s) with random text embeddings. The activations
run in alternation, ``--rounds`` times each, so that a machine whose speed drifts within the
hour slows them alike; each round reports the mean of ``--steps`` steps after 3 to warm up.
CPU timings unless a GPU is present.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

import torch

from textmotion import atomic
from textmotion.diffusion.model import MotionDiffusion
from textmotion.diffusion.unet import ACTIVATIONS
from textmotion.robot import NUM_JOINTS
from textmotion.synth.kinds import KINDS
from textmotion.training import TrainConfig
from textmotion.understanding.negatives import REASONS


def make_step(cfg: TrainConfig, activation: str, frames: int):
    """A closure running one optimisation step of the recipe's model with ``activation``."""
    torch.manual_seed(0)
    # conditioned on the kinds as the shipped model is (labels: the kinds, then the refusal reasons)
    labels = (*KINDS, *REASONS)
    config = replace(cfg.model, activation=activation, kind_labels=labels, kind_count=len(KINDS))
    model = MotionDiffusion(config)
    b, c = cfg.batch_size, config.max_tokens
    x = 0.3 * torch.randn(b, frames, NUM_JOINTS)
    mask = torch.ones(b, frames, dtype=torch.bool)
    pooled, tokens = torch.randn(b, config.text_dim), torch.randn(b, c, config.text_dim)
    pad = torch.arange(c)[None].expand(b, c) >= 12  # captions of 12 tokens
    count = torch.zeros(b, dtype=torch.long)
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr)

    def step() -> None:
        opt.zero_grad(set_to_none=True)
        model(x, mask, pooled, tokens, pad, cfg.cond_drop, count=count).backward()
        opt.step()

    return step


def seconds_per_step(step, steps: int) -> float:
    for _ in range(3):  # warm up: oneDNN builds its kernels for a new shape on the first calls
        step()
    started = time.perf_counter()
    for _ in range(steps):
        step()
    return (time.perf_counter() - started) / steps


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--config", type=Path, default=Path("train/default.toml"))
    p.add_argument("--frames", type=int, default=140)
    p.add_argument("--steps", type=int, default=10, help="timed steps per round")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--out", type=Path, default=Path("eval/results/train_step.md"))
    args = p.parse_args()
    cfg = TrainConfig.from_toml(args.config)
    steps = {name: make_step(cfg, name, args.frames) for name in ACTIVATIONS}
    times: dict[str, list[float]] = {name: [] for name in ACTIVATIONS}
    for _ in range(args.rounds):
        for name, step in steps.items():
            times[name].append(seconds_per_step(step, args.steps))
    lines = [
        f"{args.config}'s UNet, batch {cfg.batch_size} x {args.frames} frames, {torch.get_num_threads()} threads, "
        f"{args.rounds} alternating rounds of {args.steps} steps; {time.strftime('%Y-%m-%d %H:%M')}.",
        "",
        "| activation | seconds per step, each round | mean |",
        "|---|---|---|",
    ]
    for name, ts in times.items():
        lines.append(f"| {name} | {' / '.join(f'{t:.3f}' for t in ts)} | {sum(ts) / len(ts):.3f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    atomic.write_text(args.out, text)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
