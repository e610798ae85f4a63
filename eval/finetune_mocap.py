"""Fine-tune the shipped model on real motion capture and measure what changed.

    python eval/finetune_mocap.py --synthetic data/synthetic [--steps 1000] [--out eval/results/finetune.md]

1. imports the captures, each with a new caption ("walk like a person", ...): every DeepMimic clip
   of PyBullet's that stays upright and in the sagittal plane (walk, run, jump, kick, punch; not
   the flips, cartwheels, crawls, get-ups, rolls, spins and the turning dances), by
   ``import-deepmimic``, and the Mixamo walk of ``tests/data/bvh`` (bvhtoolbox's example capture,
   MIT) by ``import-bvh``. Its MocapBank sit is left out: 15.2 s, over one action's 10 s;
2. fine-tunes the default model on them mixed with the synthetic data (``--mix``);
3. for each new caption, compares samples of the default and the fine-tuned model with the
   imported clip: the contrastive evaluator's motion-embedding cosine, and the distance between
   per-joint (mean, std) profiles (radians), a model-free measure of a motion's character;
4. scores both models' semantic accuracy on the synthetic held-out captions (does it collapse?).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from textmotion import atomic, evaluator
from textmotion.api import TextMotionModel, default_model_path
from textmotion.dataset import load_dataset
from textmotion.evaluation import evaluate
from textmotion.mocap import import_bvh, import_deepmimic
from textmotion.timing import clip_duration
from textmotion.training import TrainConfig, train

DEEPMIMIC = {
    "humanoid3d_walk": "walk like a person",
    "humanoid3d_run": "run like a person",
    "humanoid3d_jump": "jump like a person",
    "humanoid3d_kick": "kick like a person",
    "humanoid3d_punch": "punch like a person",
}
BVH = {"mixamo_walk_turn_around": "stroll about like a person"}
CLIPS = DEEPMIMIC | BVH


def profile(positions: np.ndarray) -> np.ndarray:
    return np.concatenate([positions.mean(0), positions.std(0)])


def main() -> None:
    import pybullet_data

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--synthetic", type=Path, required=True)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--mix", type=float, nargs=2, default=(0.3, 0.7), help="shares of mocap and synthetic batches")
    p.add_argument("--samples", type=int, default=10)
    p.add_argument("--per-kind", type=int, default=5)
    p.add_argument("--work", type=Path, default=Path("runs/finetune"))
    p.add_argument("--evaluator", type=Path, default=Path("eval/results/evaluator.safetensors"))
    p.add_argument("--out", type=Path, default=Path("eval/results/finetune.md"))
    args = p.parse_args()

    motions = Path(pybullet_data.getDataPath()) / "data" / "motions"
    bvh = Path(__file__).resolve().parents[1] / "tests" / "data" / "bvh"
    mocap = args.work / "mocap"
    for name, text in DEEPMIMIC.items():  # one dataset per clip keeps its own caption
        import_deepmimic([motions / f"{name}.txt"], mocap / name, text=text, mode="overwrite")
    for name, text in BVH.items():
        import_bvh([bvh / f"{name}.bvh"], mocap / name, text=text, mode="overwrite")
    cfg = TrainConfig(steps=args.steps, warmup=50, lr=3e-4, checkpoint_every=args.steps)
    started = time.time()
    shares = [args.mix[0] / len(CLIPS)] * len(CLIPS) + [args.mix[1]]
    run = train(
        [mocap / n for n in CLIPS] + [args.synthetic],
        args.work / "run",
        cfg,
        init=default_model_path(),
        mix=shares,
        overwrite=True,
    )
    train_s = time.time() - started

    enc = evaluator.load_evaluator(args.evaluator)
    models = {"default": TextMotionModel(), "fine-tuned": TextMotionModel(run)}
    rows = []
    for name, text in CLIPS.items():
        real = load_dataset(mocap / name)[0][0]
        real_f = evaluator.features(enc, [real.resample(evaluator.FPS).positions])[0]
        row = {"caption": text}
        for label, model in models.items():
            gen = model.generate(
                text, duration=clip_duration(real.duration), num_samples=args.samples, seed=0, allow_unknown=True
            )
            f = evaluator.features(enc, [m.resample(evaluator.FPS).positions for m in gen])
            cos = f @ real_f / (np.linalg.norm(f, axis=1) * np.linalg.norm(real_f))
            dist = [np.linalg.norm(profile(m.resample(real.fps).positions) - profile(real.positions)) for m in gen]
            row[label] = {"cosine": float(cos.mean()), "profile_distance_rad": float(np.mean(dist))}
        rows.append(row)
        print(row, flush=True)
    quality = {}
    for label, path in (("default", None), ("fine-tuned", run)):
        res = evaluate(
            path,
            args.synthetic,
            args.work / f"eval_{label}",
            per_kind=args.per_kind,
            evaluator_path=args.evaluator,
            progress=False,
        )["summary"]
        quality[label] = {k: res[k] for k in ("semantic_accuracy", "side_error_rate", "count_accuracy", "fid")}
        print(label, quality[label], flush=True)

    lines = [
        f"Fine-tuned from the default model for {args.steps} steps ({train_s / 60:.1f} min on this machine's CPU), "
        f"batches {args.mix[0]:.0%} motion capture / {args.mix[1]:.0%} synthetic. "
        "Measured by `python eval/finetune_mocap.py`.",
        "",
        f"Samples of the new captions against the imported clip ({args.samples} each; cosine: higher is closer, "
        "profile distance: lower is closer):",
        "",
        "| caption | default: cosine | fine-tuned: cosine | default: profile distance | fine-tuned: profile distance |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        d, f = r["default"], r["fine-tuned"]
        lines.append(
            f"| {r['caption']} | {d['cosine']:.3f} | {f['cosine']:.3f} | {d['profile_distance_rad']:.3f} | "
            f"{f['profile_distance_rad']:.3f} |"
        )
    lines += [
        "",
        f"Synthetic held-out captions ({args.per_kind} per kind):",
        "",
        "| model | semantic accuracy | side errors | count accuracy | FID |",
        "|---|---|---|---|---|",
    ]
    for label, q in quality.items():
        lines.append(
            f"| {label} | {100 * q['semantic_accuracy']:.1f}% | {100 * q['side_error_rate']:.1f}% | "
            f"{100 * q['count_accuracy']:.1f}% | {q['fid']:.3f} |"
        )
    atomic.write_results(
        args.out,
        lines,
        {"rows": rows, "quality": quality, "train_s": train_s, "steps": args.steps, "mix": list(args.mix)},
    )


if __name__ == "__main__":
    main()
