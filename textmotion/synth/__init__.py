"""Scripted-synthetic training data: draw a kind and its modifiers, render the motion, caption it.

``sample_clip`` makes one clip; ``write_dataset`` writes a whole dataset in the on-disk format of
``textmotion.dataset`` (deterministic for a seed, parallel over cores).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import atomic, words
from ..dataset import existing_lines, write_part
from ..motion import Motion
from ..timing import FPS, MAX_DURATION, MIN_DURATION
from . import everyday_kinds  # noqa: F401  (registers the everyday kinds beside the foundation's)
from .kinds import KINDS, SPEED_FACTOR, Kind, Params
from .phrasings import BACKWARD_HELD_OUT, HELD_OUT, IMPLIED_SIDE
from .timeline import Timeline, rest_pose

SPEED_WORDS = {
    "slow": ["slowly", "in slow motion", "very slowly", "gently and slowly", "nice and slow", "at a slow pace"],
    "fast": ["quickly", "fast", "rapidly", "with speed", "as fast as you can", "at a quick pace"],
}
COUNT_WORDS = {
    1: ["once", "one time", "1 time", "just once"],
    2: ["twice", "two times", "2 times", "a couple of times"],
    3: ["three times", "thrice", "3 times"],
    4: ["four times", "4 times"],
    5: ["five times", "5 times"],
}
NUMBER_WORDS = {
    1: ["one", "a single"],
    2: ["two", "2", "a couple of"],
    3: ["three", "3"],
    4: ["four", "4"],
    5: ["five", "5"],
}
UNCOUNTED_WORDS = ["a few times", "several times", "repeatedly"]  # repetition words that fix no number
# Noun forms of a count ("do three squats", "throw two jabs with your left hand"): verb, singular,
# plural and, for kinds with a side, how the side is said.
NOUNS = {
    "squat": [("do", "squat", "squats", "")],
    "jump": [("do", "jump", "jumps", ""), ("do", "hop", "hops", "")],
    "nod": [("give", "nod", "nods", ""), ("do", "nod", "nods", "")],
    "clap": [("give", "clap", "claps", "")],
    "wave": [("give", "wave", "waves", " with {hand}")],
    "kick": [("do", "kick", "kicks", " with {leg}")],
    "punch": [("throw", "punch", "punches", " with {hand}"), ("throw", "jab", "jabs", " with {hand}")],
    "bow": [("take", "bow", "bows", ""), ("do", "bow", "bows", "")],
    "stomp": [("do", "stomp", "stomps", " with {foot}")],
    "step": [("take", "step", "steps", " forward, leading with {foot}")],
    "bicep_curl": [("do", "bicep curl", "bicep curls", " with {arm}"), ("do", "curl", "curls", " with {arm}")],
    "tap_foot": [("do", "foot tap", "foot taps", " with {foot}"), ("give", "tap", "taps", " of {foot}")],
    "push": [("do", "push", "pushes", ""), ("give", "shove", "shoves", "")],
    "throw": [("make", "throw", "throws", " with {hand}"), ("do", "throw", "throws", " with {arm}")],
}
NOUN_SHARE = 0.35  # of the captions that name a count
BACKWARD_SHARE = 0.3  # of the clips of a kind with backward templates that travel backwards
# The frames of a request; a question frame ends in "?".
PREFIXES = [
    "",
    "",
    "",
    "",
    "",
    "",
    "please ",
    "can you ",
    "could you ",
    "now ",
    "robot, ",
    "go ahead and ",
    "i want you to ",
    "i'd like you to ",
    "okay, ",
    "hey robot, ",
    "would you ",
    "try to ",
    "next, ",
    "alright, ",
    "show me how you ",
    "you should ",
    "will you ",
    "let's see you ",
    "ok, now ",
]
QUESTIONS = {"can you ", "could you ", "would you ", "will you "}
FRAMED = ("robot", "please", "can you", "could you", "i want", "go ahead", "i'd like", "okay", "ok", "now ", "hey")
SUFFIXES = ["", "", "", "", "", " please", " now", " for me", ", please", " right now", "!", "."]


def side_phrases(side: str | None) -> dict[str, str]:
    if side == "both":
        return {"side": "both", "arm": "both arms", "hand": "both hands", "leg": "both legs", "foot": "both feet"}
    s = side or ""
    return {
        "side": s,
        "arm": f"your {s} arm",
        "hand": f"your {s} hand",
        "leg": f"your {s} leg",
        "foot": f"your {s} foot",
    }


def names_side(template: str) -> bool:
    """Whether a template says the side (so captions made from it are unambiguous)."""
    return any(f"{{{p}}}" in template for p in ("side", "arm", "hand", "leg", "foot"))


def templates(kind: Kind, direction: str | None) -> list[str]:
    """The caption templates of ``kind`` travelling in ``direction``."""
    return kind.backward_templates if direction == "backward" else kind.templates


def template_pool(kind: Kind, split: str, side: str | None, direction: str | None = None) -> list[int]:
    """Indices of the templates (``templates``) a clip of this split, side and direction may be
    captioned with."""
    texts = templates(kind, direction)
    n, held_out = len(texts), BACKWARD_HELD_OUT if direction == "backward" else HELD_OUT
    indices = range(n - held_out, n) if split == "heldout" else range(n - held_out)
    pool = []
    for i in indices:
        template = texts[i]
        implied = IMPLIED_SIDE.get((kind.name, template))
        if implied is None and not names_side(template):
            # the words may say it without a placeholder ("lower your arms": both)
            implied = words.side(template, kind.spec.sides) or kind.spec.unnamed_side
        if implied is not None and implied != side:
            continue
        pool.append(i)
    return pool


def _noun_phrase(kind: Kind, tags: dict, rng: np.random.Generator) -> str:
    verb, one, many, side = NOUNS[kind.name][rng.integers(len(NOUNS[kind.name]))]
    n = tags["count"]
    number = str(rng.choice(NUMBER_WORDS[n]))
    return f"{verb} {number} {one if n == 1 else many}{side if tags.get('side') else ''}"


def caption(kind: Kind, template: int, tags: dict, rng: np.random.Generator) -> str:
    """One caption: a template (or, for a named count, now and then a noun form such as "do three
    squats") with its side filled in, the modifiers' words, and a frame."""
    words = []
    backward = tags.get("direction") == "backward"  # the noun forms say "forward"
    if tags.get("count_named") and kind.name in NOUNS and not backward and rng.random() < NOUN_SHARE:
        text = _noun_phrase(kind, tags, rng)
    else:
        text = templates(kind, tags.get("direction"))[template]
        if tags.get("count_named"):
            words.append(str(rng.choice(COUNT_WORDS[tags["count"]])))
        elif kind.spec.counts and rng.random() < 0.1:
            words.append(str(rng.choice(UNCOUNTED_WORDS)))
    text = text.format(**side_phrases(tags.get("side")))
    if tags.get("speed"):
        words.append(str(rng.choice(SPEED_WORDS[tags["speed"]])))
    if tags.get("size"):
        words.append(str(rng.choice(kind.spec.sizes[tags["size"]])))
    rng.shuffle(words)
    body = " ".join([text.rstrip("?"), *words])
    prefix, suffix = str(rng.choice(PREFIXES)), str(rng.choice(SUFFIXES))
    if text.startswith(FRAMED):  # the template has its own frame ("robot, wave", "can you nod?")
        prefix = ""
    if prefix in QUESTIONS or text.endswith("?"):
        suffix = "?"
    return f"{prefix}{body}{suffix}".strip()


@dataclass
class Clip:
    motion: Motion
    texts: list[str]
    tags: dict


def draw_tags(k: Kind, rng: np.random.Generator, split: str = "train", **modifiers) -> dict:
    """A clip's modifiers, drawn at random except those given in ``modifiers`` (side, count, speed,
    size, direction); a count given is named in the captions."""
    side = modifiers.get("side", str(rng.choice(np.asarray(k.spec.sides))) if k.spec.sides != (None,) else None)
    count_named = "count" in modifiers or (bool(k.spec.counts) and rng.random() < 0.45)
    if "count" in modifiers:
        count = int(modifiers["count"])
    else:
        count = int(
            rng.choice(k.spec.counts)
            if count_named
            else rng.integers(k.spec.default_count[0], k.spec.default_count[1] + 1)
        )
    speed = modifiers.get("speed", rng.choice(k.spec.speeds) if k.spec.speeds and rng.random() < 0.3 else None)
    size = modifiers.get("size", rng.choice(sorted(k.spec.sizes)) if k.spec.sizes and rng.random() < 0.3 else None)
    # drawn last and only for such kinds, so that every other clip of a seed stays as it was
    backward = bool(k.backward_templates) and rng.random() < BACKWARD_SHARE
    direction = modifiers.get("direction", "backward" if backward else None)
    if direction not in (None, "backward") or (direction and not k.backward_templates):
        raise ValueError(f"kind {k.name} has no program that travels {direction!r}")
    return {
        "kind": k.name,
        "side": None if side is None else str(side),
        "count": count,
        "count_named": count_named,
        "speed": None if speed is None else str(speed),
        "size": None if size is None else str(size),
        "direction": direction,
        "split": split,
    }


def captions(k: Kind, tags: dict, rng: np.random.Generator, num: int) -> tuple[list[str], list[int]]:
    """Up to ``num`` captions of a clip with these tags, from distinct templates of its split."""
    pool = template_pool(k, tags["split"], tags["side"], tags["direction"])
    chosen = [int(i) for i in rng.choice(pool, size=min(num, len(pool)), replace=False)]
    return [caption(k, i, tags, rng) for i in chosen], chosen


def sample_clip(
    rng: np.random.Generator,
    kind: str | None = None,
    split: str = "train",
    num_captions: int = 3,
    fps: float = FPS,
    **modifiers,
) -> Clip:
    """Draw one clip. ``modifiers`` (side, count, speed, size, direction) fix what would otherwise
    be random; a count given here is named in the captions."""
    k = KINDS[kind] if kind else KINDS[str(rng.choice(sorted(KINDS)))]
    tags = draw_tags(k, rng, split, **modifiers)
    speed_factor = float(rng.uniform(*SPEED_FACTOR[tags["speed"]]))
    for attempt in range(14):
        params = Params(rng, tags["side"], tags["count"], tags["speed"], tags["size"], speed_factor, tags["direction"])
        timeline = Timeline(rest_pose(rng))
        k.program(timeline, params)
        duration = max(timeline.t, MIN_DURATION)
        if duration <= MAX_DURATION:
            break
        # too long (many repetitions, slowly): move faster first, so that the count the words
        # name still fits; only then one repetition fewer
        if attempt < 6 and speed_factor > SPEED_FACTOR["fast"][0]:
            speed_factor = max(0.85 * speed_factor, SPEED_FACTOR["fast"][0])
        else:
            tags["count"] = max(1, tags["count"] - 1)
    else:
        raise RuntimeError(f"kind {k.name} cannot fit in {MAX_DURATION} s")
    texts, tags["templates"] = captions(k, tags, rng, num_captions)
    motion = Motion(timeline.render(fps, duration), fps, texts[0], {"tags": tags})
    return Clip(motion, texts, tags)


def _clip_seed(seed: int, index: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([seed, index]))


def _write_range(args: tuple[str, int, int, int, float, float, bool]) -> list[str]:
    out, seed, start, stop, heldout_share, fps, shard = args
    clips = []
    for i in range(start, stop):
        rng = _clip_seed(seed, i)
        split = "heldout" if rng.random() < heldout_share else "train"
        clip = sample_clip(rng, split=split, fps=fps)
        clips.append((clip.motion, clip.texts, clip.tags))
    return write_part(out, start, clips, shard)  # one shard per job when sharded


def write_dataset(
    out: str | Path,
    num: int,
    seed: int = 0,
    heldout_share: float = 0.1,
    fps: float = FPS,
    workers: int | None = None,
    progress: bool = True,
    shard_size: int | None = None,
    mode: str = "new",
) -> Path:
    """Write ``num`` clips and their ``manifest.jsonl`` into ``out``: one file per clip, or shards
    of ``shard_size`` clips. Clip i depends only on (seed, i), so the result is the same whatever
    the number of workers; ``mode="append"`` adds clips n .. n+num-1 to a dataset of n clips
    (``dataset.existing_lines``)."""
    from tqdm import tqdm

    out = Path(out)
    lines: list[str] = existing_lines(out, mode)
    out.mkdir(parents=True, exist_ok=True)
    workers = workers or min(os.cpu_count() or 1, 8)
    chunk = shard_size or 250
    first = len(lines)
    jobs = [
        (str(out), seed, s, min(s + chunk, first + num), heldout_share, fps, bool(shard_size))
        for s in range(first, first + num, chunk)
    ]
    with tqdm(total=num, desc="synth", unit="clip", disable=not progress) as bar:
        results: Iterator[list[str]]
        if workers == 1:
            results = map(_write_range, jobs)
        else:
            pool = ProcessPoolExecutor(workers)
            results = pool.map(_write_range, jobs)
        for job, part in zip(jobs, results, strict=False):
            lines.extend(part)
            bar.update(job[3] - job[2])
        if workers != 1:
            pool.shutdown()
    atomic.write_text(out / "manifest.jsonl", "\n".join(lines) + "\n")
    return out


__all__ = [
    "FPS",
    "KINDS",
    "Clip",
    "caption",
    "captions",
    "draw_tags",
    "sample_clip",
    "template_pool",
    "templates",
    "write_dataset",
]
