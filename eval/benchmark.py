"""Sampling speed and quality of a model on this machine (a benchmark, not a test).

    python eval/benchmark.py --data data/synthetic [--model M] [--out eval/results/benchmark.md]

Prints, per number of sampler steps: ms per 4-second clip of one draw at batch 1, with the UNet
traced as the API runs it and eager as a one-off `textmotion sample` runs it (the mean of 50
draws after 3 to warm up), and clips/s at batch 64 (the sampler's own speed: one candidate, no
balance projection); at the default settings (up to 8 draws checked by their words and the
standing replay, the balance projection), the semantic accuracy on held-out captions and the mean
ms per motion; then the cold `textmotion sample` wall time, with the prompt's embedding uncached
and cached, textmotion's bytecode compiled first as `pip install` compiles it (where
PYTHONDONTWRITEBYTECODE is set, as on this project's machines, every run would otherwise compile
textmotion's modules again). CPU timings unless a GPU is present.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

import textmotion
from textmotion import atomic, semantics
from textmotion.api import TextMotionModel
from textmotion.dataset import load_dataset
from textmotion.timing import clip_duration

# one draw as it is, without the balance projection: the sampler's own speed
ONE_DRAW = {"candidates": 1, "balance": False}


def time_generate(model: TextMotionModel, batch: int, steps: int, repeats: int) -> float:
    for _ in range(3):  # warm up: oneDNN builds its kernels for a new shape on the first calls
        model.generate("wave goodbye", duration=4.0, num_samples=batch, seed=0, steps=steps, **ONE_DRAW)
    started = time.perf_counter()
    for i in range(repeats):
        model.generate("wave goodbye", duration=4.0, num_samples=batch, seed=i, steps=steps, **ONE_DRAW)
    return (time.perf_counter() - started) / repeats


def accuracy(model: TextMotionModel, cases: list, steps: int) -> tuple[float, float]:
    """Semantic accuracy at the default settings (checked draws, balance) and the mean seconds
    per motion they take."""
    ok, seconds = [], []
    for i, (real, texts, tags) in enumerate(cases):
        started = time.perf_counter()
        m = model.generate(texts[0], duration=clip_duration(real.duration), seed=i, steps=steps, allow_unknown=True)[0]
        seconds.append(time.perf_counter() - started)
        count = tags["count"] if tags.get("count_named") else None
        ok.append(not semantics.check(m, tags["kind"], tags.get("side"), count))
    return float(np.mean(ok)), float(np.mean(seconds))


def cold_sample(env: dict) -> float:
    """Seconds of a `textmotion sample` in a new process."""
    started = time.perf_counter()
    subprocess.run(
        [
            sys.executable,
            "-m",
            "textmotion",
            "sample",
            "wave goodbye",
            "--out",
            str(Path(tempfile.mkdtemp()) / "w.npz"),
        ],
        check=True,
        env=env,
        capture_output=True,
    )
    return time.perf_counter() - started


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--model", type=Path)
    p.add_argument("--per-kind", type=int, default=5)
    p.add_argument("--steps", type=int, nargs="+", default=[8, 10, 20, 50, 1000])
    p.add_argument("--out", type=Path, default=Path("eval/results/benchmark.md"))
    args = p.parse_args()

    model, eager = TextMotionModel(args.model), TextMotionModel(args.model, jit=False)
    by_kind: dict[str, list] = {}
    for clip in load_dataset(args.data, split="heldout"):
        by_kind.setdefault(clip[2]["kind"], [])
        if len(by_kind[clip[2]["kind"]]) < args.per_kind:
            by_kind[clip[2]["kind"]].append(clip)
    cases = [c for k in sorted(by_kind) for c in by_kind[k]]
    device = "GPU" if torch.cuda.is_available() else f"CPU ({torch.get_num_threads()} threads)"
    lines = [
        f"Device: {device}. Model: {model.path}. "
        f"Accuracy on {len(cases)} held-out captions ({args.per_kind} per kind).",
        "",
        "| steps | ms per 4 s clip, one draw (batch 1) | the same, eager (one-off CLI sample) | clips/s, one draw "
        "(batch 64) | semantic accuracy, default settings | ms per motion, default settings |",
        "|---|---|---|---|---|---|",
    ]
    for steps in args.steps:
        repeats = 50 if steps <= 50 else 2
        one, one_eager = time_generate(model, 1, steps, repeats), time_generate(eager, 1, steps, repeats)
        many = time_generate(model, 64, steps, repeats=2 if steps <= 50 else 1)
        acc, per_motion = accuracy(model, cases if steps <= 50 else cases[:: max(1, len(cases) // 22)], steps)
        lines.append(
            f"| {steps} | {1000 * one:.1f} | {1000 * one_eager:.1f} | {64 / many:.1f} | {100 * acc:.1f}% "
            f"| {1000 * per_motion:.0f} |"
        )
        print(lines[-1], flush=True)
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(Path(textmotion.__file__).parent)], check=True)
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, TEXTMOTION_CACHE=cache)
        uncached = cold_sample(env)
        cached = cold_sample(env)
    lines += [
        "",
        f'Cold `textmotion sample "wave goodbye"` (new process): {uncached:.2f} s with the prompt\'s embedding '
        f"uncached, {cached:.2f} s cached.",
    ]
    print("\n".join(lines[-1:]))
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
