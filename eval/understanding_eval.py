"""How well the shipped understanding classifier reads prompts it was not trained on.

    python eval/understanding_eval.py [--out eval/results/understanding.md]

Held-out: captions of the last 10 templates of every kind (never in training data), and the
held-out refusal phrasings with random gibberish. Also the everyday prompts of the vocabulary
issue, read one by one. Writes a Markdown table and the JSON beside it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.text import TextEncoder
from textmotion.understanding import Interpreter
from textmotion.understanding.classifier import FitConfig, examples, measure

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


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("eval/results/understanding.md"))
    p.add_argument("--seed", type=int, default=1, help="draws the held-out captions (the fit used seed 0)")
    args = p.parse_args()
    encoder = TextEncoder()
    interpreter = Interpreter(encoder)
    texts, truth = examples("heldout", FitConfig(), np.random.default_rng(args.seed))
    result = measure(interpreter.classifier, encoder.pooled(texts), truth)
    everyday = [r.to_dict() | {"line": r.describe()} for r in interpreter.read(EVERYDAY)]
    lines = [
        f"Held-out: {result['positives']} captions of unseen templates, {result['negatives']} prompts to refuse.",
        "",
        "| figure | value | target |",
        "|---|---|---|",
        f"| kind named right (held-out templates) | {100 * result['kind_accuracy']:.1f}% | |",
        f"| action prompts refused | {100 * result['positives_refused']:.2f}% | <= 2% |",
        f"| prompts to refuse that were refused | {100 * result['negatives_refused']:.1f}% | >= 90% |",
        "",
        "| kind | right (and not refused) |",
        "|---|---|",
    ]
    lines += [f"| {k} | {100 * v:.0f}% |" for k, v in result["per_kind"].items()]
    lines += ["", "Everyday prompts:", ""] + [f"- {e['line']}" for e in everyday]
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    atomic.write_json(args.out.with_suffix(".json"), {"heldout": result, "everyday": everyday}, indent=1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
