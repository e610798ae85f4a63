"""Physics pass rates: every synthetic kind, and the default model's samples of every kind.

    python eval/validation_rates.py --data data/synthetic [--per-kind 10] [--out eval/results/validation.md]

Synthetic clips are checked kinematically (self-collision, ground); model samples of held-out
captions get every check (limits, kinematic, dynamic, standing where it applies).
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.dataset import load_dataset
from textmotion.sim.validate import check_kinematic, validate
from textmotion.synth import KINDS, sample_clip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--model", type=Path)
    p.add_argument("--per-kind", type=int, default=10)
    p.add_argument("--out", type=Path, default=Path("eval/results/validation.md"))
    args = p.parse_args()

    model = TextMotionModel(args.model)
    cases = defaultdict(list)
    for clip in load_dataset(args.data, split="heldout"):
        if len(cases[clip[2]["kind"]]) < args.per_kind:
            cases[clip[2]["kind"]].append(clip)
    lines = ["| kind | synthetic: kinematic pass | model: all checks pass | model: limits / kinematic / dynamic / standing |",
             "|---|---|---|---|"]
    totals = defaultdict(list)
    for kind in sorted(KINDS):
        synth = [check_kinematic(sample_clip(np.random.default_rng(10_000 + i), kind=kind).motion).passed
                 for i in range(args.per_kind)]
        per_check = defaultdict(list)
        passed = []
        for i, (real, texts, tags) in enumerate(cases[kind]):
            m = model.generate(texts[0], duration=float(np.clip(real.duration, 1, 10)), seed=i, allow_unknown=True)[0]
            m.metadata["tags"] = {"kind": kind}
            report = validate(m)
            passed.append(report.passed)
            for c in report.checks:
                per_check[c.name].append(c.passed)
        totals["synth"] += synth
        totals["model"] += passed
        shares = " / ".join(f"{100 * np.mean(per_check[n]):.0f}%" if per_check[n] else "-"
                            for n in ("limits", "kinematic", "dynamic", "standing"))
        lines.append(f"| {kind} | {100 * np.mean(synth):.0f}% | {100 * np.mean(passed):.0f}% | {shares} |")
        print(lines[-1], flush=True)
    lines.append(f"| all | {100 * np.mean(totals['synth']):.1f}% | {100 * np.mean(totals['model']):.1f}% | |")
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
