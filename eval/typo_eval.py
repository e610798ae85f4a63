"""Does a spelling mistake change what a prompt is read as?

    python eval/typo_eval.py [--out eval/results/typos.md] [--seeds 2]

The held-out captions (the last templates of every kind, never in training; ``examples("heldout")``
without its refusal phrasings) are read clean and with one typo in one of their words of four
letters or more: a letter left out, doubled, swapped with the next or replaced by a neighbour on
the keyboard, drawn at random for each of ``--seeds`` seeds. A typo is read right when the plan
reads it as the clean caption is read: the same kinds, sides, counts and directions, or refused
alike. Writes a Markdown table and the JSON beside it (the counts, and every typo read otherwise).
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.kinds import KINDS
from textmotion.understanding import Reading
from textmotion.understanding.classifier import FitConfig, examples

# the keys beside each letter on a QWERTY keyboard: the substitutions people make
NEIGHBOURS = {
    "q": "wa", "w": "qes", "e": "wrd", "r": "etf", "t": "ryg", "y": "tuh", "u": "yij", "i": "uok",
    "o": "ipl", "p": "ol", "a": "qsz", "s": "awdz", "d": "sefx", "f": "drgc", "g": "fthv", "h": "gyjb",
    "j": "hukn", "k": "jilm", "l": "kop", "z": "asx", "x": "zsdc", "c": "xdfv", "v": "cfgb", "b": "vghn",
    "n": "bhjm", "m": "njk",
}  # fmt: skip
KINDS_OF_TYPO = ("left out", "doubled", "swapped", "neighbour")


def typo(text: str, rng: np.random.Generator) -> tuple[str, str] | None:
    """``text`` with one typo in one of its words of four letters or more, and the kind of typo;
    None where it has no such word."""
    words = text.split(" ")
    long = [i for i, w in enumerate(words) if len(w) >= 4 and w.isalpha()]
    if not long:
        return None
    i = int(rng.choice(long))
    w = words[i]
    at = int(rng.integers(0, len(w) - 1))
    how = KINDS_OF_TYPO[int(rng.integers(len(KINDS_OF_TYPO)))]
    if how == "left out":
        w = w[:at] + w[at + 1 :]
    elif how == "doubled":
        w = w[: at + 1] + w[at:]
    elif how == "swapped":
        w = w[:at] + w[at + 1] + w[at] + w[at + 2 :]
    else:
        w = w[:at] + str(rng.choice(list(NEIGHBOURS.get(w[at].lower(), w[at])))) + w[at + 1 :]
    words[i] = w
    return " ".join(words), how


def gist(readings: list[Reading]) -> list[tuple]:
    """What a plan asks, for comparing two readings: per segment its kind (or refusal), side,
    count, direction and tracks."""
    return [
        ("refused",)
        if r.refused
        else (r.kind, r.side, r.count, r.direction, tuple((t.kind, t.side, t.count) for t in r.tracks))
        for r in readings
    ]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("eval/results/typos.md"))
    p.add_argument("--seeds", type=int, default=2, help="typos drawn per caption")
    p.add_argument("--seed", type=int, default=0, help="draws the held-out captions, as understanding_eval")
    args = p.parse_args()

    model = TextMotionModel()
    texts, truth = examples("heldout", FitConfig(), np.random.default_rng(args.seed))
    captions = [t for t, label in zip(texts, truth, strict=True) if label in KINDS]
    rows, by_how, wrong = [], Counter(), []
    for n, text in enumerate(captions):
        clean = gist(model.interpret(text))
        for s in range(args.seeds):
            made = typo(text, np.random.default_rng([args.seed, n, s]))
            if made is None:
                continue
            typed, how = made
            right = gist(model.interpret(typed)) == clean
            rows.append({"text": text, "typed": typed, "how": how, "right": right})
            by_how[how, right] += 1
            if not right:
                wrong.append((text, typed))
    total = len(rows)
    right = sum(r["right"] for r in rows)
    lines = [
        f"One typo in each of {len(captions)} held-out captions, {args.seeds} draws each, read by "
        f"`python eval/typo_eval.py` ({time.strftime('%Y-%m-%d')}): **{right} of {total} "
        f"({100 * right / max(1, total):.1f}%)** read as the clean caption is (kinds, sides, counts, directions).",
        "",
        "| typo | typed | read as clean |",
        "|---|---|---|",
        *(
            f"| {how} | {by_how[how, True] + by_how[how, False]} | "
            f"{100 * by_how[how, True] / max(1, by_how[how, True] + by_how[how, False]):.1f}% |"
            for how in KINDS_OF_TYPO
        ),
        "",
        "The first 30 typos read otherwise:",
        "",
        *(f"- `{typed}` (clean: `{text}`)" for text, typed in wrong[:30]),
    ]
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    by_typo = {
        how: {"typed": by_how[how, True] + by_how[how, False], "read_as_clean": by_how[how, True]}
        for how in KINDS_OF_TYPO
    }
    read_otherwise = [r for r in rows if not r["right"]]
    summary = {"typed": total, "read_as_clean": right, "by_typo": by_typo, "read_otherwise": read_otherwise}
    atomic.write_json(args.out.with_suffix(".json"), summary)
    print("\n".join(lines[:8]))


if __name__ == "__main__":
    main()
