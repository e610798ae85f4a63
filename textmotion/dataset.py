"""The on-disk dataset format, its checker and its loader.

A dataset is a folder with ``manifest.jsonl``, one clip a line::

    {"file": "clips/000001.npz", "text": ["wave goodbye", "wave with your right hand"], "fps": 50,
     "tags": {"kind": "wave", "side": "right"}}

``file`` is relative to the folder (``.npz``, ``.csv`` or ``.json`` motion files), ``text`` a string
or a list of captions, ``fps`` the clip's frame rate (checked against the file), ``tags`` optional.
An optional ``dataset.json`` beside the manifest may hold ``{"joint_map": {"their_name": "our_name"}}``
for data recorded with other joint names or orders.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import TextMotionError
from .motion import Motion, MotionError
from .robot import JOINT_NAMES, LOWER, UPPER

MIN_FRAMES = 10
MIN_DURATION = 0.5  # seconds


class DatasetError(TextMotionError):
    pass


@dataclass
class Entry:
    file: Path
    texts: list[str]
    fps: float
    tags: dict
    line: int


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
    if not isinstance(d, dict) or "file" not in d:
        raise DatasetError(f"{where}: a line needs at least 'file'")
    text = d.get("text")
    texts = [text] if isinstance(text, str) else text
    if not texts or not all(isinstance(t, str) and t.strip() for t in texts):
        raise DatasetError(f"{where}: missing text (a non-empty string or list of strings)")
    fps = d.get("fps")
    if not isinstance(fps, (int, float)) or isinstance(fps, bool) or not np.isfinite(fps) or fps <= 0:
        raise DatasetError(f"{where}: bad or missing fps: {fps!r}")
    return Entry(root / d["file"], texts, float(fps), d.get("tags") or {}, lineno)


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
            motion = Motion.load(entry.file, joint_map=jmap)
        except (DatasetError, MotionError) as e:
            report.errors.append(f"{manifest}:{lineno}: {e}" if not str(e).startswith(str(manifest)) else str(e))
            continue
        where = f"{manifest}:{lineno}: {entry.file.name}"
        report.clips += 1
        report.frames += motion.num_frames
        if abs(motion.fps - entry.fps) > 1e-3 * entry.fps:
            report.errors.append(f"{where}: fps {entry.fps:g} in the manifest but {motion.fps:g} in the file")
        if motion.num_frames < MIN_FRAMES or motion.duration < MIN_DURATION:
            report.errors.append(f"{where}: too short ({motion.num_frames} frames, {motion.duration:.2f} s; "
                                 f"need {MIN_FRAMES} frames and {MIN_DURATION} s)")
        outside = (motion.positions < LOWER - 1e-6) | (motion.positions > UPPER + 1e-6)
        if outside.any():
            joints = sorted({JOINT_NAMES[j] for j in np.flatnonzero(outside.any(axis=0))})
            report.out_of_limits.append(f"{where}: {int(outside.sum())} values outside the limits ({', '.join(joints)})")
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
            motion = Motion.load(entry.file, joint_map=jmap)
        except MotionError as e:
            raise DatasetError(f"{root / 'manifest.jsonl'}:{entry.line}: {e}") from None
        out.append((motion, entry.texts, entry.tags))
    if not out:
        raise DatasetError(f"{root}: no clips" + (f" with split {split!r}" if split else ""))
    return out
