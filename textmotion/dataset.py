"""The on-disk dataset format, its checker and its loader.

A dataset is a folder with ``manifest.jsonl``, one clip a line::

    {"file": "clips/000001.npz", "text": ["wave goodbye", "wave with your right hand"], "fps": 50,
     "tags": {"kind": "wave", "side": "right"}}

``file`` is relative to the folder (``.npz``, ``.csv`` or ``.json`` motion files), ``text`` a string
or a list of captions, ``fps`` the clip's frame rate (checked against the file), ``tags`` optional.
An optional ``dataset.json`` beside the manifest may hold ``{"joint_map": {"their_name": "our_name"}}``
for data recorded with other joint names or orders.

Datasets larger than memory are sharded: many clips' frames in one ``[frames, 14]`` float32
``.npy`` (memory-mapped when read), each clip a line naming its rows::

    {"shard": "shards/00003000.npy", "start": 1200, "stop": 1450, "text": "nod twice", "fps": 50}

``ShardStream`` reads a sharded dataset shard by shard, each training process its own share.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import atomic
from .errors import TextMotionError
from .motion import Motion, MotionError
from .robot import JOINT_NAMES, LOWER, UPPER

MIN_FRAMES = 10
MIN_DURATION = 0.5  # seconds


class DatasetError(TextMotionError):
    pass


@dataclass
class Entry:
    file: Path  # the motion file, or the shard
    texts: list[str]
    fps: float
    tags: dict
    line: int
    rows: tuple[int, int] | None = None  # the clip's rows [start, stop) of a shard


@dataclass
class CheckReport:
    clips: int = 0
    frames: int = 0
    errors: list[str] = field(default_factory=list)
    out_of_limits: list[str] = field(default_factory=list)  # counted; errors only under --strict

    def ok(self, strict: bool = False) -> bool:
        return not self.errors and not (strict and self.out_of_limits)


def joint_map(root: Path) -> dict[str, str] | None:
    meta = root / "dataset.json"
    if not meta.exists():
        return None
    return json.loads(meta.read_text(encoding="utf-8")).get("joint_map")


def _parse_line(root: Path, raw: str, lineno: int) -> Entry:
    where = f"{root / 'manifest.jsonl'}:{lineno}"
    try:
        d = json.loads(raw)
    except json.JSONDecodeError as e:
        raise DatasetError(f"{where}: bad JSON: {e.msg}") from None
    if not isinstance(d, dict) or ("file" not in d and "shard" not in d):
        raise DatasetError(f"{where}: a line needs 'file' (or 'shard' with 'start' and 'stop')")
    text = d.get("text")
    texts = [text] if isinstance(text, str) else text if isinstance(text, list) else None
    if not texts or not all(isinstance(t, str) and t.strip() for t in texts):
        raise DatasetError(f"{where}: missing text (a non-empty string or list of strings)")
    fps = d.get("fps")
    if not isinstance(fps, (int, float)) or isinstance(fps, bool) or not np.isfinite(fps) or fps <= 0:
        raise DatasetError(f"{where}: bad or missing fps: {fps!r}")
    if "shard" in d:
        start, stop = d.get("start"), d.get("stop")
        if not (isinstance(start, int) and isinstance(stop, int) and 0 <= start < stop):
            raise DatasetError(f"{where}: a shard clip needs integer 'start' < 'stop', got {start!r}, {stop!r}")
        return Entry(root / d["shard"], texts, float(fps), d.get("tags") or {}, lineno, (start, stop))
    return Entry(root / d["file"], texts, float(fps), d.get("tags") or {}, lineno)


@lru_cache(maxsize=64)
def _shard(path: Path) -> np.ndarray:
    try:
        data = np.load(path, mmap_mode="r")
    except (OSError, ValueError) as e:
        raise DatasetError(f"{path}: cannot read shard: {e}") from None
    if data.ndim != 2 or data.shape[1] != len(JOINT_NAMES):
        raise DatasetError(f"{path}: a shard holds [frames, {len(JOINT_NAMES)}] joint angles, got {list(data.shape)}")
    return data


def load_entry(entry: Entry, jmap: dict[str, str] | None = None) -> Motion:
    """The motion a manifest line names: a motion file, or rows of a shard."""
    if entry.rows is None:
        return Motion.load(entry.file, joint_map=jmap)
    start, stop = entry.rows
    data = _shard(entry.file)
    if stop > len(data):
        raise DatasetError(f"{entry.file}: rows {start}:{stop} asked, the shard has {len(data)}")
    return Motion(np.array(data[start:stop], dtype=np.float64), entry.fps, entry.texts[0])


def write_shard(root: str | Path, name: str, motions: list[Motion]) -> list[dict]:
    """Write ``motions`` as ``shards/<name>.npy`` (atomically); returns each clip's manifest fields."""
    rel = f"shards/{name}.npy"
    data = np.concatenate([m.positions for m in motions]).astype(np.float32)

    def save(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.save(f, data)

    atomic.write_with(Path(root) / rel, save)
    bounds = np.cumsum([0] + [m.num_frames for m in motions])
    return [{"shard": rel, "start": int(a), "stop": int(b)} for a, b in itertools.pairwise(bounds)]


def write_part(root: str | Path, start: int, clips: list[tuple[Motion, list[str], dict]], shard: bool) -> list[str]:
    """Write clips ``start``, ``start + 1``, ... of a dataset, as one shard or a file each (every
    file atomically); returns their manifest lines."""
    root = Path(root)
    if shard:  # named by its first clip
        where = write_shard(root, f"{start:08d}", [m for m, _, _ in clips])
    else:
        where = [{"file": f"clips/{start + i:06d}.npz"} for i in range(len(clips))]
        for (m, _, _), w in zip(clips, where, strict=False):
            m.save(root / w["file"])
    return [
        json.dumps(w | {"text": texts, "fps": m.fps, "tags": tags})
        for (m, texts, tags), w in zip(clips, where, strict=True)
    ]


WRITE_MODES = ("new", "overwrite", "append")


def existing_lines(root: str | Path, mode: str = "new") -> list[str]:
    """The manifest lines a write into ``root`` keeps, and so where its clip numbers start:
    "new" refuses a folder that already holds a dataset, "overwrite" deletes its clips, shards
    and manifest first, "append" keeps them all."""
    if mode not in WRITE_MODES:
        raise ValueError(f"mode must be one of {WRITE_MODES}, got {mode!r}")
    root = Path(root)
    if root.exists() and not root.is_dir():
        raise DatasetError(f"{root} is a file; name a folder")
    manifest = root / "manifest.jsonl"
    if not manifest.exists():
        return []
    lines = [line for line in manifest.read_text(encoding="utf-8").splitlines() if line.strip()]
    if mode == "new":
        raise DatasetError(
            f"{root} already holds a dataset ({len(lines)} clips): --overwrite replaces it, --append adds to it"
        )
    if mode == "overwrite":
        import shutil

        for sub in ("clips", "shards"):
            shutil.rmtree(root / sub, ignore_errors=True)
        manifest.unlink()
        return []
    return lines


def write_clips(
    clips: list[tuple[Motion, list[str], dict]], root: str | Path, shard_size: int | None = None, mode: str = "new"
) -> Path:
    """A dataset folder from (motion, captions, tags): one file per clip, or shards of
    ``shard_size`` clips; the manifest is written last. ``mode``: see ``existing_lines``."""
    kept = existing_lines(root, mode)
    step = shard_size or max(1, len(clips))
    lines = [
        line
        for s in range(0, len(clips), step)
        for line in write_part(root, len(kept) + s, clips[s : s + step], bool(shard_size))
    ]
    atomic.write_text(Path(root) / "manifest.jsonl", "\n".join(kept + lines) + "\n")
    return Path(root)


def read_manifest(root: str | Path) -> list[Entry]:
    """Parse the manifest; raise :class:`DatasetError` with ``file:line`` on the first bad line."""
    root = Path(root)
    manifest = root / "manifest.jsonl"
    if not manifest.exists():
        raise DatasetError(f"{manifest}: no manifest (a dataset folder needs manifest.jsonl)")
    lines = manifest.read_text(encoding="utf-8").splitlines()
    return [_parse_line(root, raw, i) for i, raw in enumerate(lines, start=1) if raw.strip()]


def check_dataset(root: str | Path) -> CheckReport:
    """Read every clip and report every problem, ``file:line`` first. Never writes."""
    root = Path(root)
    report = CheckReport()
    manifest = root / "manifest.jsonl"
    if not manifest.exists():
        report.errors.append(f"{manifest}: no manifest (a dataset folder needs manifest.jsonl)")
        return report
    try:
        jmap = joint_map(root)
    except (OSError, json.JSONDecodeError) as e:
        report.errors.append(f"{root / 'dataset.json'}: {e}")
        return report
    for lineno, raw in enumerate(manifest.read_text(encoding="utf-8").splitlines(), start=1):
        if not raw.strip():
            continue
        try:
            entry = _parse_line(root, raw, lineno)
            motion = load_entry(entry, jmap)
        except (DatasetError, MotionError) as e:
            report.errors.append(f"{manifest}:{lineno}: {e}" if not str(e).startswith(str(manifest)) else str(e))
            continue
        where = f"{manifest}:{lineno}: {entry.file.name}"
        report.clips += 1
        report.frames += motion.num_frames
        if abs(motion.fps - entry.fps) > 1e-3 * entry.fps:
            report.errors.append(f"{where}: fps {entry.fps:g} in the manifest but {motion.fps:g} in the file")
        if motion.num_frames < MIN_FRAMES or motion.duration < MIN_DURATION:
            report.errors.append(
                f"{where}: too short ({motion.num_frames} frames, {motion.duration:.2f} s; "
                f"need {MIN_FRAMES} frames and {MIN_DURATION} s)"
            )
        outside = (motion.positions < LOWER - 1e-6) | (motion.positions > UPPER + 1e-6)
        if outside.any():
            joints = sorted({JOINT_NAMES[j] for j in np.flatnonzero(outside.any(axis=0))})
            report.out_of_limits.append(
                f"{where}: {int(outside.sum())} values outside the limits ({', '.join(joints)})"
            )
    if report.clips == 0 and not report.errors:
        report.errors.append(f"{manifest}: no clips")
    return report


def load_dataset(root: str | Path, split: str | None = None) -> list[tuple[Motion, list[str], dict]]:
    """All clips as (motion, captions, tags); ``split`` keeps clips whose ``tags.split`` matches
    (clips without a split tag count as training data)."""
    root = Path(root)
    jmap = joint_map(root)
    out = []
    for entry in read_manifest(root):
        if split is not None and entry.tags.get("split", "train") != split:
            continue
        try:
            motion = load_entry(entry, jmap)
        except (MotionError, DatasetError) as e:
            raise DatasetError(f"{root / 'manifest.jsonl'}:{entry.line}: {e}") from None
        out.append((motion, entry.texts, entry.tags))
    if not out:
        raise DatasetError(f"{root}: no clips" + (f" with split {split!r}" if split else ""))
    return out


def is_sharded(root: str | Path) -> bool:
    return any(e.rows is not None for e in read_manifest(root))


class ShardStream:
    """One training process's share of a sharded dataset, as an endless stream of
    (motion, captions, tags). Every epoch the shard order is shuffled with (seed, epoch), the same
    in every process, and process ``rank`` of ``world`` reads shards rank, rank + world, ...;
    the clips of a shard come in random order. Only the shards being read are mapped in memory.
    """

    def __init__(self, root: str | Path, rank: int = 0, world: int = 1, seed: int = 0, split: str = "train"):
        self.root = Path(root)
        self.jmap = joint_map(self.root)
        self.entries = [e for e in read_manifest(self.root) if e.tags.get("split", "train") == split]
        if any(e.rows is None for e in self.entries):
            raise DatasetError(f"{self.root}: streaming needs a sharded dataset (write it with --shard-size)")
        shards: dict[Path, list[Entry]] = {}
        for e in self.entries:
            shards.setdefault(e.file, []).append(e)
        self.shards = [shards[k] for k in sorted(shards)]
        if len(self.shards) < world:
            raise DatasetError(
                f"{self.root}: {len(self.shards)} shards for {world} processes; write at least one shard per process"
            )
        self.rank, self.world, self.seed = rank, world, seed
        self.epoch = 0

    def epoch_shards(self, epoch: int) -> list[list[Entry]]:
        order = np.random.default_rng([self.seed, epoch]).permutation(len(self.shards))
        # drop the remainder so that every process reads the same number of shards per epoch
        usable = len(order) - len(order) % self.world
        return [self.shards[i] for i in order[self.rank : usable : self.world]]

    def __iter__(self) -> Iterator[tuple[Motion, list[str], dict]]:
        while True:
            rng = np.random.default_rng([self.seed, self.epoch, self.rank])
            for shard in self.epoch_shards(self.epoch):
                for i in rng.permutation(len(shard)):
                    e = shard[i]
                    yield load_entry(e, self.jmap), e.texts, e.tags
            self.epoch += 1
