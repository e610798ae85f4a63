"""``textmotion eval``: score a model on a dataset's held-out captions.

* semantic accuracy per kind, by the rule checks of ``semantics`` (side included), with side
  errors (the motion fits the other side) and count accuracy where the caption names a count;
* R-precision (top-1/top-3), FID, diversity and multimodality from the contrastive evaluator,
  with the same figures for the real held-out data beside them;
* physical figures: share of frames the projection changed, velocity-limit violations before
  projection, jerk against the data's.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from . import atomic, evaluator, modifiers, semantics
from .dataset import load_dataset
from .failure import Failure
from .failure import texts as failure_texts
from .motion import Motion
from .timing import clip_duration


def _jerk(m: Motion) -> float:
    return float(np.abs(np.diff(m.positions, n=3, axis=0)).mean() * m.fps**3)


def generate_like(model, text: str, real: Motion, **options) -> tuple[Motion, str | None]:
    """The model's motion for a held-out caption at its clip's length (``clip_duration``), or at
    the predicted lengths where the caption reads as segments too short to share that length,
    with a note saying so."""
    from .api import GenerationError

    try:
        return model.generate(text, duration=clip_duration(real.duration), **options)[0], None
    except GenerationError as e:
        return model.generate(text, duration=None, **options)[0], f"{e}; generated at the predicted lengths"


def heldout_cases(data: str | Path, per_kind: int) -> dict[str, list]:
    """Up to ``per_kind`` held-out clips (motion, captions, tags) of every kind with a rule check."""
    by_kind: dict[str, list] = defaultdict(list)
    for clip in load_dataset(data, split="heldout"):
        kind = clip[2].get("kind")
        if kind in semantics.CHECKS and len(by_kind[kind]) < per_kind:
            by_kind[kind].append(clip)
    return {k: by_kind[k] for k in sorted(by_kind)}


def score(gen: Motion, real: Motion, text: str, tags: dict, note: str | None = None) -> dict:
    """One held-out caption's row: the rule checks of its kind on the generated motion (side and
    named count included) and on the real one, the side error, what the understanding read, the
    projection's figures and the jerk of both. A caption of backward travel is judged backwards,
    its travel included."""
    kind, side, way = tags["kind"], tags.get("side"), tags.get("direction")
    count = tags["count"] if tags.get("count_named") else None
    steps = modifiers.travel_steps(kind, tags.get("count"))

    def judged(m: Motion) -> list[Failure]:
        return semantics.check(m, kind, side, count, way) + modifiers.travel_failures(m, way, steps)

    failed = judged(gen)
    other = semantics.opposite_side(kind, side)
    understood = gen.metadata["understanding"]
    row = {
        "kind": kind,
        "side": side,
        "text": text,
        "passed": not failed,
        "failed": failure_texts(failed),
        "refused": any(u["kind"] is None for u in understood),
        "understood_kind": understood[0]["kind"] if len(understood) == 1 else None,
        "side_error": bool(failed) and other is not None and not semantics.check(gen, kind, other, count, way),
        "real_passed": not judged(real),
        "projection_share": gen.metadata["projection"]["share_changed"],
        "velocity_clips": gen.metadata["projection"]["velocity_clipped"],
        "jerk": _jerk(gen),
        "real_jerk": _jerk(real),
        "note": note,
    }
    if tags.get("count_named") and kind in semantics.COUNTERS:
        row["count"], row["count_found"] = tags["count"], semantics.count(gen, kind, side, way)
    return row


def contrastive_evaluator(
    model, data: str | Path, evaluator_path: str | Path | None, out: Path, progress: bool
) -> evaluator.MotionEncoder:
    """The contrastive evaluator at ``evaluator_path``, or one trained on the training split
    (and saved there, or in ``out``)."""
    if evaluator_path and Path(evaluator_path).exists():
        return evaluator.load_evaluator(evaluator_path)
    train = load_dataset(data, split="train")
    train_pooled = np.stack([e.pooled for e in model.encoder.encode([t[0] for _, t, _ in train])])
    enc = evaluator.train_evaluator(
        [m.resample(evaluator.FPS).positions for m, _, _ in train],
        train_pooled,
        [t.get("kind", "") for _, _, t in train],
        progress=progress,
    )
    evaluator.save_evaluator(enc, evaluator_path or out / "evaluator.safetensors")
    return enc


def kind_table(rows: list[dict]) -> dict[str, dict]:
    """Accuracy, side errors, understanding and the real data's accuracy of every kind."""
    kinds = {}
    for k in dict.fromkeys(r["kind"] for r in rows):
        rs = [r for r in rows if r["kind"] == k]
        kinds[k] = {
            "n": len(rs),
            "accuracy": float(np.mean([r["passed"] for r in rs])),
            "side_errors": int(sum(r["side_error"] for r in rs)),
            "understood": float(np.mean([r["understood_kind"] == k for r in rs])),
            "real_accuracy": float(np.mean([r["real_passed"] for r in rs])),
        }
    return kinds


def summarize(
    rows: list[dict],
    enc: evaluator.MotionEncoder,
    gen_f: np.ndarray,
    real_f: np.ndarray,
    pooled: np.ndarray,
    groups: list[np.ndarray],
    seed: int,
) -> dict[str, Any]:
    """The headline figures of the rows and of the contrastive features of the generated and
    the real held-out motions (``real_f``, ``gen_f``; ``pooled``: their captions' embeddings;
    ``groups``: several samples of one caption each, for multimodality)."""
    # the real data against itself, on a random halving (the cases are sorted by kind)
    perm = np.random.default_rng(seed).permutation(len(real_f))
    half_a, half_b = real_f[perm[: len(perm) // 2]], real_f[perm[len(perm) // 2 :]]
    return {
        "cases": len(rows),
        "semantic_accuracy": float(np.mean([r["passed"] for r in rows])),
        "real_semantic_accuracy": float(np.mean([r["real_passed"] for r in rows])),
        "side_error_rate": float(np.mean([r["side_error"] for r in rows if r["side"] is not None] or [0.0])),
        "count_accuracy": _mean([r["count"] == r["count_found"] for r in rows if "count" in r]),
        "refused": float(np.mean([r["refused"] for r in rows])),
        "understood_kind": float(np.mean([r["understood_kind"] == r["kind"] for r in rows])),
        "r_precision": dict(zip(("top1", "top3"), evaluator.r_precision(enc, gen_f, pooled), strict=False)),
        "real_r_precision": dict(zip(("top1", "top3"), evaluator.r_precision(enc, real_f, pooled), strict=False)),
        "fid": evaluator.fid(real_f, gen_f),
        "real_fid_half_vs_half": evaluator.fid(half_a, half_b),
        "diversity": evaluator.diversity(gen_f),
        "real_diversity": evaluator.diversity(real_f),
        "multimodality": evaluator.multimodality(groups),
        "projection_share_changed": float(np.mean([r["projection_share"] for r in rows])),
        "velocity_violations_per_clip": float(np.mean([r["velocity_clips"] for r in rows])),
        "jerk": float(np.mean([r["jerk"] for r in rows])),
        "real_jerk": float(np.mean([r["real_jerk"] for r in rows])),
    }


def evaluate(
    model_path: str | Path | None,
    data: str | Path,
    out: str | Path,
    per_kind: int = 20,
    seed: int = 0,
    steps: int | None = None,
    guidance: float | None = None,
    sampler: str | None = None,
    candidates: int | None = None,
    evaluator_path: str | Path | None = None,
    progress: bool = True,
) -> dict:
    """Score the model at ``model_path`` on ``per_kind`` held-out captions of every kind of
    ``data`` (each at its clip's length, seed ``seed`` + its index): ``results.json`` and
    ``results.md`` in ``out``, and the result returned."""
    # one function: the evaluation in the order it is run (cases, draws, scores, tables), its
    # figures gathered as it goes into the one results file
    from tqdm import tqdm

    from .api import DEFAULT_CANDIDATES, TextMotionModel

    candidates = DEFAULT_CANDIDATES if candidates is None else candidates
    out = Path(out)
    model = TextMotionModel(model_path)
    sampler = sampler or model.sampling["sampler"]  # recorded as it ran
    by_kind = heldout_cases(data, per_kind)
    cases = [c for clips in by_kind.values() for c in clips]
    options: dict[str, Any] = {"steps": steps, "guidance": guidance, "sampler": sampler, "candidates": candidates}

    rows, generated = [], []
    for i, (real, texts, tags) in enumerate(tqdm(cases, desc="eval", disable=not progress)):
        # allow_unknown: a held-out caption the understanding would refuse is still scored (and counted as refused)
        gen, note = generate_like(model, texts[0], real, seed=seed + i, fps=real.fps, allow_unknown=True, **options)
        rows.append(score(gen, real, texts[0], tags, note))
        generated.append(gen)

    # the contrastive evaluator: trained on the training split, scored on held-out captions
    enc = contrastive_evaluator(model, data, evaluator_path, out, progress)
    pooled = np.stack([e.pooled for e in model.encoder.encode([texts[0] for _, texts, _ in cases])])
    real_f = evaluator.features(enc, [m.resample(evaluator.FPS).positions for m, _, _ in cases])
    gen_f = evaluator.features(enc, [m.resample(evaluator.FPS).positions for m in generated])
    groups = []  # five samples of one caption of each of the first ten kinds
    for j, (real, texts, _) in enumerate([clips[0] for clips in by_kind.values()][:10]):
        ms = model.generate(
            texts[0],
            duration=clip_duration(real.duration),
            num_samples=5,
            seed=10_000 + j,
            allow_unknown=True,
            **options,
        )
        groups.append(evaluator.features(enc, [m.resample(evaluator.FPS).positions for m in ms]))
    summary = {
        "model": str(model.path),
        "data": str(data),
        "steps": steps,
        "guidance": guidance,
        "sampler": sampler,
        "candidates": candidates,
    } | summarize(rows, enc, gen_f, real_f, pooled, groups, seed)
    result = {"summary": summary, "kinds": kind_table(rows), "rows": rows}
    out.mkdir(parents=True, exist_ok=True)
    atomic.write_json(out / "results.json", result)
    atomic.write_text(out / "results.md", to_markdown(result))
    return result


def _mean(values: list) -> float | None:
    """The mean, or None (JSON null) when there is nothing to average."""
    return float(np.mean(values)) if values else None


def _pct(value: float | None, digits: int = 1) -> str:
    return "n/a (no such captions)" if value is None else f"{100 * value:.{digits}f}%"


def to_markdown(result: dict) -> str:
    s = result["summary"]
    lines = [
        "| kind | n | semantic accuracy | side errors | understood as the kind | real data |",
        "|---|---|---|---|---|---|",
    ]
    for k, v in result["kinds"].items():
        lines.append(
            f"| {k} | {v['n']} | {100 * v['accuracy']:.0f}% | {v['side_errors']} | {100 * v['understood']:.0f}% "
            f"| {100 * v['real_accuracy']:.0f}% |"
        )
    lines += [
        "",
        "| metric | generated | real held-out |",
        "|---|---|---|",
        f"| semantic accuracy | {100 * s['semantic_accuracy']:.1f}% | {100 * s['real_semantic_accuracy']:.1f}% |",
        f"| side errors | {100 * s['side_error_rate']:.1f}% | |",
        f"| count accuracy (captions naming a count) | {_pct(s['count_accuracy'])} | |",
        f"| held-out captions refused by the understanding | {_pct(s['refused'], 2)} | |",
        f"| held-out captions understood as their kind | {_pct(s['understood_kind'])} | |",
        f"| R-precision top-1 / top-3 | {s['r_precision']['top1']:.3f} / {s['r_precision']['top3']:.3f} | "
        f"{s['real_r_precision']['top1']:.3f} / {s['real_r_precision']['top3']:.3f} |",
        f"| FID (vs real held-out) | {s['fid']:.3f} | {s['real_fid_half_vs_half']:.3f} (half vs half) |",
        f"| diversity | {s['diversity']:.3f} | {s['real_diversity']:.3f} |",
        f"| multimodality | {s['multimodality']:.3f} | |",
        f"| frames changed by the projection | {100 * s['projection_share_changed']:.2f}% | |",
        f"| velocity-limit violations before projection (per clip) | {s['velocity_violations_per_clip']:.2f} | |",
        f"| mean jerk (rad/s^3) | {s['jerk']:.1f} | {s['real_jerk']:.1f} |",
        "",
        f"{s['cases']} held-out captions; sampler {s['sampler']}, steps {s['steps'] or 'default'}, "
        f"guidance {s['guidance'] or 'default'}, at most {s.get('candidates', 1)} candidates per motion "
        "(1: the model's first draw as it is).",
    ]
    return "\n".join(lines) + "\n"
