"""How well the understanding reads prompts it was not trained on.

    python eval/understanding_eval.py [--out eval/results/understanding.md] [--done]

Held-out: captions of the last 10 templates of every kind (never in training data), and the
held-out refusal phrasings with random gibberish, read by the classifier alone and by the whole
plan (``TextMotionModel.interpret``: spelling, negation, second actions, the rules of what this
body cannot do). The development set (``eval/data/understanding_dev.txt``: prompts written as
people talk to a robot, each with its expected reading) is scored per category; with ``--done``
each prompt read right is also generated (seed 0, the default checks) and counted done when the
kept motion fails none of its rule checks. Also everyday prompts, read one by one. Writes a
Markdown table and the JSON beside it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.errors import UnknownActionError
from textmotion.robot import BODY_PARTS
from textmotion.understanding import Reading
from textmotion.understanding.classifier import FitConfig, examples, measure

DEV = Path(__file__).parent / "data" / "understanding_dev.txt"

EVERYDAY = [
    "sit down",
    "run in place",
    "salute",
    "scratch your head",
    "throw a ball",
    "shake your head no",
    "shrug your shoulders",
    "do jumping jacks",
    "wiggle your fingers",
    "do a backflip",
    "make me a sandwich",
    "asdf qwer",
    "wave goodbye",
    "robot, could you give me a hug?",
    "have a seat",
    "put your hands together",
    "wave someone over",
    "do the splits",
    "spin around",
    "step to the side",
]


def dev_set(path: Path = DEV) -> list[tuple[str, str, str]]:
    """(category, prompt, expected) of each line of the development set."""
    out = []
    for line in path.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            category, prompt, expected = (f.strip() for f in line.split("|"))
            out.append((category, prompt, expected))
    return out


def _track_right(expected: str, kind: str | None, side: str | None, r: Reading) -> bool:
    """Whether one expected action ("walk dir=backward hold=arms") is what was read."""
    name, *attrs = expected.split()
    if kind != name:
        return False
    for attr in attrs:
        key, value = attr.split("=")
        if key == "side" and side != value:
            return False
        if key == "count" and r.count != int(value):
            return False
        if key == "dir" and r.direction != value:
            return False
        if key == "secs" and r.seconds != float(value):
            return False
        if key == "m" and (r.metres is None or abs(r.metres - float(value)) > 1e-6):
            return False
        if key == "hold" and not set(BODY_PARTS[value]) <= set(r.holds):
            return False
    return True


def read_right(expected: str, readings: list[Reading]) -> bool:
    """Whether ``readings`` (the plan of a prompt) are the expected reading (``DEV``'s grammar)."""
    if expected.startswith("REFUSE"):
        phrase = expected.partition(":")[2].lower()
        return any(r.refused and phrase in r.why.lower() for r in readings)
    segments = expected.split(" ; ")
    if len(segments) != len(readings) or any(r.refused for r in readings):
        return False
    for segment, r in zip(segments, readings, strict=True):
        tracks = segment.split(" + ")
        if len(tracks) == 1:
            if r.tracks or not _track_right(tracks[0], r.kind, r.side, r):
                return False
        elif len(r.tracks) != len(tracks) or not all(
            any(_track_right(e, t.kind, t.side, r) for t in r.tracks) for e in tracks
        ):
            return False
    return True


def score_dev(model: TextMotionModel, done: bool) -> dict:
    """Per category: prompts read right and (``done``) read right and generated passing their checks."""
    rows: dict[str, dict] = {}
    lines = []
    for category, prompt, expected in dev_set():
        readings = model.interpret(prompt)
        right = read_right(expected, readings)
        row = rows.setdefault(category, {"prompts": 0, "read": 0, "done": 0})
        row["prompts"] += 1
        row["read"] += right
        failed: list[str] = []
        if done and right:
            if expected.startswith("REFUSE"):
                row["done"] += 1
            else:
                try:
                    (motion,) = model.generate(prompt, seed=0)
                    failed = motion.metadata["checks"]["failed"]
                except UnknownActionError as e:
                    failed = [str(e)]
                row["done"] += not failed
        lines.append(
            {
                "category": category,
                "prompt": prompt,
                "expected": expected,
                "read": right,
                "reading": [r.describe() for r in readings],
                "failed": failed,
            }
        )
    return {"per_category": rows, "prompts": lines}


def plan_accuracy(model: TextMotionModel, texts: list[str], truth: list[str]) -> float:
    """Share of held-out captions of a kind that the whole plan reads as one segment of that kind."""
    right = [
        len(rs) == 1 and rs[0].kind == t
        for text, t in zip(texts, truth, strict=True)
        if t in model.interpreter.kinds
        for rs in [model.interpret(text)]
    ]
    return float(np.mean(right))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("eval/results/understanding.md"))
    p.add_argument("--seed", type=int, default=1, help="draws the held-out captions (the fit used seed 0)")
    p.add_argument("--done", action="store_true", help="also generate each development prompt and judge it")
    args = p.parse_args()
    model = TextMotionModel()
    interpreter, encoder = model.interpreter, model.encoder
    texts, truth = examples("heldout", FitConfig(), np.random.default_rng(args.seed))
    result = measure(interpreter.classifier, encoder.pooled(texts), truth)
    plan = plan_accuracy(model, texts, truth)
    dev = score_dev(model, args.done)
    everyday = [r.to_dict() | {"line": r.describe()} for r in interpreter.read(EVERYDAY)]
    total = {k: sum(row[k] for row in dev["per_category"].values()) for k in ("prompts", "read", "done")}
    lines = [
        f"Held-out: {result['positives']} captions of unseen templates, {result['negatives']} prompts to refuse.",
        "",
        "| figure | value | target |",
        "|---|---|---|",
        f"| kind named right (held-out templates, the classifier) | {100 * result['kind_accuracy']:.1f}% | |",
        f"| kind read right (held-out templates, the whole plan) | {100 * plan:.1f}% | |",
        f"| action prompts refused | {100 * result['positives_refused']:.2f}% | <= 2% |",
        f"| prompts to refuse that were refused | {100 * result['negatives_refused']:.1f}% | >= 90% |",
        "",
        f"Development set (`eval/data/understanding_dev.txt`): {total['prompts']} prompts, read right "
        f"{100 * total['read'] / total['prompts']:.1f}%"
        + (f", read right and done {100 * total['done'] / total['prompts']:.1f}%" if args.done else "")
        + " (target 95%).",
        "",
        "| category | prompts | read right |" + (" done |" if args.done else ""),
        "|---|---|---|" + ("---|" if args.done else ""),
    ]
    for category, row in dev["per_category"].items():
        done = f" {100 * row['done'] / row['prompts']:.0f}% |" if args.done else ""
        lines.append(f"| {category} | {row['prompts']} | {100 * row['read'] / row['prompts']:.0f}% |{done}")
    wrong = [d for d in dev["prompts"] if not d["read"] or d["failed"]]
    lines += ["", "Development prompts read wrong or not done:", ""]
    lines += [
        f"- `{d['prompt']}` (expected `{d['expected']}`): "
        + " / ".join(x.splitlines()[0] for x in d["reading"])
        + (f"; fails {'; '.join(d['failed'])}" if d["failed"] else "")
        for d in wrong
    ]
    lines += ["", "| kind | right (and not refused, the classifier) |", "|---|---|"]
    lines += [f"| {k} | {100 * v:.0f}% |" for k, v in result["per_kind"].items()]
    lines += ["", "Everyday prompts:", ""] + [f"- {e['line'].splitlines()[0]}" for e in everyday]
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    out = {"heldout": result, "heldout_plan_accuracy": plan, "dev": dev, "everyday": everyday}
    atomic.write_json(args.out.with_suffix(".json"), out, indent=1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
