"""Does the walking policy execute walks that the diffusion model generates?

    python eval/walk_from_text.py [--samples 10] [--out eval/results/walk_from_text.json]

Samples "walk forward" from the default model, cuts a stride from each and runs the shipped
policy on it for 20 s (one episode each, no randomisation).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.sim.walk_ppo import evaluate_walk, load_policy


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--samples", type=int, default=10)
    p.add_argument("--text", default="walk forward")
    p.add_argument("--out", type=Path, default=Path("eval/results/walk_from_text.json"))
    args = p.parse_args()
    model, policy = TextMotionModel(), load_policy()
    runs = []
    for i, motion in enumerate(model.generate(args.text, duration=6.0, num_samples=args.samples, seed=0)):
        try:
            result = evaluate_walk(policy, episodes=1, seconds=20.0, reference=motion, seed=i)
        except ValueError as e:  # not enough strides to cut a reference from
            result = {"error": str(e), "falls": 1}
        runs.append(result)
        print(i, {k: result.get(k) for k in ("falls", "mean_speed_mps", "tracking_rmse_rad", "error")}, flush=True)
    summary = {
        "text": args.text,
        "samples": args.samples,
        "without_fall": sum(r["falls"] == 0 for r in runs) / args.samples,
        "mean_speed_mps": float(np.mean([r.get("mean_speed_mps", 0.0) for r in runs])),
        "runs": runs,
    }
    atomic.write_json(args.out, summary)
    print(
        f"{100 * summary['without_fall']:.0f}% of {args.samples} sampled walks executed without a fall; "
        f"wrote {args.out}"
    )


if __name__ == "__main__":
    main()
