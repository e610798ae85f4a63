"""Scripted-synthetic training data: draw a kind and its modifiers, render the motion, caption it.

``sample_clip`` makes one clip; ``write_dataset`` writes a whole dataset in the on-disk format of
``textmotion.dataset`` (deterministic for a seed, parallel over cores).
"""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import atomic
from ..dataset import write_part
from ..motion import Motion
from .kinds import CAPTION_SIDE, HELD_OUT, KINDS, SPEED_FACTOR, Kind, Params
from .timeline import Timeline, rest_pose

FPS = 50.0
MAX_DURATION = 10.0
MIN_DURATION = 1.0

SPEED_WORDS = {"slow": ["slowly", "in slow motion", "very slowly", "gently and slowly"],
               "fast": ["quickly", "fast", "rapidly", "with speed"]}
COUNT_WORDS = {1: ["once", "one time"], 2: ["twice", "two times"], 3: ["three times", "thrice"],
               4: ["four times"], 5: ["five times"]}
PREFIXES = ["", "", "", "", "please ", "can you ", "now ", "robot, ", "could you ", "go ahead and "]
SUFFIXES = ["", "", "", "", " please", " now", " for me"]


def side_phrases(side: str | None) -> dict[str, str]:
    if side == "both":
        return {"side": "both", "arm": "both arms", "hand": "both hands", "leg": "both legs", "foot": "both feet"}
    s = side or ""
    return {"side": s, "arm": f"your {s} arm", "hand": f"your {s} hand", "leg": f"your {s} leg",
            "foot": f"your {s} foot"}


def names_side(template: str) -> bool:
    """Whether a template says the side (so captions made from it are unambiguous)."""
    return any(f"{{{p}}}" in template for p in ("side", "arm", "hand", "leg", "foot"))


def template_pool(kind: Kind, split: str, side: str | None) -> list[int]:
    """Indices of the templates a clip of this split and side may be captioned with."""
    n = len(kind.templates)
    indices = range(n - HELD_OUT, n) if split == "heldout" else range(n - HELD_OUT)
    pool = []
    for i in indices:
        implied = CAPTION_SIDE.get((kind.name, kind.templates[i]))
        if implied is not None and implied != side:
            continue
        pool.append(i)
    return pool


def caption(kind: Kind, template: int, tags: dict, rng: np.random.Generator) -> str:
    """One caption: a template with its side filled in, the modifiers' words, and some politeness."""
    text = kind.templates[template].format(**side_phrases(tags.get("side")))
    words = []
    if tags.get("speed"):
        words.append(str(rng.choice(SPEED_WORDS[tags["speed"]])))
    if tags.get("count_named"):
        words.append(str(rng.choice(COUNT_WORDS[tags["count"]])))
    if tags.get("size"):
        words.append(str(rng.choice(kind.sizes[tags["size"]])))
    rng.shuffle(words)
    body = " ".join([text] + words)
    return f"{rng.choice(PREFIXES)}{body}{rng.choice(SUFFIXES)}".strip()


@dataclass
class Clip:
    motion: Motion
    texts: list[str]
    tags: dict


def sample_clip(rng: np.random.Generator, kind: str | None = None, split: str = "train",
                num_captions: int = 3, fps: float = FPS, **modifiers) -> Clip:
    """Draw one clip. ``modifiers`` (side, count, speed, size) fix what would otherwise be random;
    a count given here is named in the captions."""
    k = KINDS[kind] if kind else KINDS[str(rng.choice(sorted(KINDS)))]
    side = modifiers.get("side", rng.choice(k.sides) if k.sides != (None,) else None)
    side = None if side is None else str(side)
    count_named = "count" in modifiers or (bool(k.counts) and rng.random() < 0.45)
    if "count" in modifiers:
        count = int(modifiers["count"])
    else:
        count = int(rng.choice(k.counts) if count_named else rng.integers(k.default_count[0], k.default_count[1] + 1))
    speed = modifiers.get("speed", rng.choice(k.speeds) if k.speeds and rng.random() < 0.3 else None)
    size = modifiers.get("size", rng.choice(sorted(k.sizes)) if k.sizes and rng.random() < 0.3 else None)
    speed = None if speed is None else str(speed)
    size = None if size is None else str(size)
    for _ in range(10):
        params = Params(rng, side, count, speed, size, float(rng.uniform(*SPEED_FACTOR[speed])))
        timeline = Timeline(rest_pose(rng))
        k.program(timeline, params)
        duration = max(timeline.t, MIN_DURATION)
        if duration <= MAX_DURATION:
            break
        count = max(1, count - 1)  # too long (slow and many repetitions): one repetition fewer
    else:
        raise RuntimeError(f"kind {k.name} cannot fit in {MAX_DURATION} s")
    tags = {"kind": k.name, "side": side, "count": count, "count_named": count_named,
            "speed": speed, "size": size, "split": split}
    pool = template_pool(k, split, side)
    chosen = rng.choice(pool, size=min(num_captions, len(pool)), replace=False)
    texts = [caption(k, int(i), tags, rng) for i in chosen]
    tags["templates"] = [int(i) for i in chosen]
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


def write_dataset(out: str | Path, num: int, seed: int = 0, heldout_share: float = 0.1,
                  fps: float = FPS, workers: int | None = None, progress: bool = True,
                  shard_size: int | None = None) -> Path:
    """Write ``num`` clips and their ``manifest.jsonl`` into ``out``: one file per clip, or shards
    of ``shard_size`` clips. Clip i depends only on (seed, i), so the result is the same whatever
    the number of workers."""
    from tqdm import tqdm

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    workers = workers or min(os.cpu_count() or 1, 8)
    chunk = shard_size or 250
    jobs = [(str(out), seed, s, min(s + chunk, num), heldout_share, fps, bool(shard_size)) for s in range(0, num, chunk)]
    lines: list[str] = []
    with tqdm(total=num, desc="synth", unit="clip", disable=not progress) as bar:
        if workers == 1:
            results = map(_write_range, jobs)
        else:
            pool = ProcessPoolExecutor(workers)
            results = pool.map(_write_range, jobs)
        for job, part in zip(jobs, results):
            lines.extend(part)
            bar.update(job[3] - job[2])
        if workers != 1:
            pool.shutdown()
    atomic.write_text(out / "manifest.jsonl", "\n".join(lines) + "\n")
    return out


__all__ = ["KINDS", "Clip", "sample_clip", "write_dataset", "caption", "template_pool", "FPS"]
