"""Importers for users' own recordings: DeepMimic motion files, BVH motion capture and CSV with a
joint-name map, retargeted to the 14-joint robot (``retarget``) and written as a dataset folder.

DeepMimic frames (``humanoid3d_*.txt`` in pybullet_data): duration, root position (3), root
rotation, then chest, neck, right hip, right knee, right ankle, right shoulder, right elbow, left
hip, left knee, left ankle, left shoulder, left elbow; spherical joints are w, x, y, z quaternions,
knees and elbows one angle about z. Its frame is y up, x forward (the walk advances along +x), so z
points to the character's right: ``retarget.HumanPose``'s body frame as it is. Clips that
DeepMimic marks ``"Loop": "wrap"`` (the walk, the run) are one cycle.
"""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path

import numpy as np

from .bvh_import import BvhError, bvh_pose, read_bvh
from .dataset import write_clips
from .errors import TextMotionError
from .motion import Motion
from .retarget import LIMBS, HumanPose, RetargetReport, project_clipped, to_motion
from .timing import FPS

# (name, number of values) in a DeepMimic frame, after the duration
_LAYOUT = [
    ("root_pos", 3),
    ("root_rot", 4),
    ("chest", 4),
    ("neck", 4),
    ("r_hip", 4),
    ("r_knee", 1),
    ("r_ankle", 4),
    ("r_shoulder", 4),
    ("r_elbow", 1),
    ("l_hip", 4),
    ("l_knee", 1),
    ("l_ankle", 4),
    ("l_shoulder", 4),
    ("l_elbow", 1),
]
FRAME_SIZE = 1 + sum(n for _, n in _LAYOUT)


class MocapError(TextMotionError):
    pass


def read_deepmimic(path: str | Path) -> tuple[dict[str, np.ndarray], np.ndarray, bool]:
    """Fields of every frame (name -> [T, n]), the frame times (s), and whether the clip loops."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        frames = np.asarray(data["Frames"], dtype=np.float64)
    except (OSError, json.JSONDecodeError, KeyError, ValueError, TypeError) as e:
        raise MocapError(f"{path}: not a DeepMimic motion file ({e})") from None
    if frames.ndim != 2 or frames.shape[1] != FRAME_SIZE:
        raise MocapError(
            f"{path}: frames must have {FRAME_SIZE} values (humanoid3d layout), got shape {list(frames.shape)}"
        )
    if len(frames) < 2 or not np.isfinite(frames).all() or (frames[:-1, 0] <= 0).any():
        raise MocapError(f"{path}: need at least 2 finite frames with positive durations")
    fields, col = {}, 1
    for name, n in _LAYOUT:
        fields[name] = frames[:, col : col + n]
        col += n
    times = np.concatenate([[0.0], np.cumsum(frames[:-1, 0])])
    return fields, times, data.get("Loop") == "wrap"


def deepmimic_pose(path: str | Path) -> HumanPose:
    """A DeepMimic clip as the retargeting's ``HumanPose`` (its frame is already the body frame)."""
    fields, times, loops = read_deepmimic(path)
    limbs = {limb: fields[limb] for limb in LIMBS}
    knee = {s: fields[f"{s}_knee"][:, 0] for s in "lr"}
    elbow = {s: fields[f"{s}_elbow"][:, 0] for s in "lr"}
    return HumanPose(limbs, knee, elbow, fields["root_pos"], fields["root_rot"], times, loops)


def retarget_deepmimic(path: str | Path, fps: float = FPS, text: str = "") -> tuple[Motion, RetargetReport]:
    """The clip as a robot ``Motion`` at ``fps``, projected onto the limits, and its report."""
    return to_motion(deepmimic_pose(path), fps, text, Path(path).name, "deepmimic")


def default_caption(path: Path) -> str:
    """'humanoid3d_walk.txt' -> 'walk like a person'."""
    word = path.stem.split("_", 1)[-1].replace("_", " ")
    return f"{word} like a person"


def caption_from_name(path: Path) -> str:
    """'walk_fast_01.bvh' -> 'walk fast': the file name's words, without numbers."""
    words = [w for w in re.split(r"[\s_\-.]+", path.stem.lower()) if w and not any(c.isdigit() for c in w)]
    return " ".join(words)


def read_captions(path: str | Path) -> dict[str, str]:
    """A captions CSV of ``file,text`` rows (a header row naming them is allowed): file name -> text."""
    path = Path(path)
    try:
        rows = list(csv.reader(io.StringIO(path.read_text(encoding="utf-8"))))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise MocapError(f"{path}: cannot read the captions: {e}") from None
    if rows and [c.strip().lower() for c in rows[0][:2]] == ["file", "text"]:
        rows = rows[1:]
    captions = {}
    for line, row in enumerate(rows, start=1):
        if not row:
            continue
        if len(row) < 2 or not row[0].strip() or not row[1].strip():
            raise MocapError(f"{path}:{line}: a captions row is file,text")
        captions[Path(row[0].strip()).name] = row[1].strip()
    return captions


def bvh_files(paths: list[str | Path]) -> list[Path]:
    """The BVH files given, folders searched recursively (sorted)."""
    found: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            inside = sorted(f for f in p.rglob("*") if f.suffix.lower() == ".bvh")
            if not inside:
                raise MocapError(f"{p}: a folder with no .bvh file")
            found += inside
        elif p.is_file():
            found.append(p)
        else:
            raise MocapError(f"{p}: no such file or folder")
    return found


def retarget_bvh(
    path: str | Path, fps: float = FPS, text: str = "", bone_map: dict[str, str] | None = None
) -> tuple[Motion, RetargetReport]:
    """A BVH capture of any human skeleton (``bvh_import``) as a robot ``Motion``, and its report."""
    try:
        pose = bvh_pose(read_bvh(path), bone_map)
    except BvhError as e:
        raise BvhError(str(e) if str(e).startswith(str(path)) else f"{path}: {e}") from None
    return to_motion(pose, fps, text, Path(path).name, "bvh")


def _caption(path: Path, text: str | None, captions: dict[str, str] | None) -> str:
    caption = text or (captions or {}).get(path.name) or caption_from_name(path)
    if not caption:
        raise MocapError(f"{path}: no caption (its name has no words): give --text or a --captions row for it")
    return caption


def import_bvh(
    paths: list[str | Path],
    out: str | Path,
    text: str | None = None,
    captions: dict[str, str] | None = None,
    bone_map: dict[str, str] | None = None,
    fps: float = FPS,
    shard_size: int | None = None,
    mode: str = "new",
) -> tuple[Path, list[RetargetReport]]:
    """BVH files (and folders of them) retargeted into a dataset. Each clip's caption is ``text``,
    else its row in ``captions`` (file name -> text), else its file name's words."""
    clips, reports = [], []
    for f in bvh_files(paths):
        caption = _caption(f, text, captions)
        motion, report = retarget_bvh(f, fps, caption, bone_map)
        clips.append((motion, [caption], {"source": f.name, "split": "train"}))
        reports.append(report)
    return write_clips(clips, out, shard_size, mode), reports


def import_deepmimic(
    files: list[str | Path],
    out: str | Path,
    text: str | None = None,
    fps: float = FPS,
    shard_size: int | None = None,
    mode: str = "new",
) -> tuple[Path, list[RetargetReport]]:
    clips, reports = [], []
    for f in map(Path, files):
        caption = text or default_caption(f)
        motion, report = retarget_deepmimic(f, fps, caption)
        clips.append((motion, [caption], {"source": f.name, "split": "train"}))
        reports.append(report)
    return write_clips(clips, out, shard_size, mode), reports


def import_csv(
    files: list[str | Path],
    out: str | Path,
    joint_map: dict[str, str] | None,
    text: str,
    fps: float = FPS,
    shard_size: int | None = None,
    mode: str = "new",
) -> tuple[Path, list[RetargetReport]]:
    """CSV clips (a ``time`` column, then joint columns named as in ``joint_map`` or as the robot's)."""
    clips, reports = [], []
    for f in files:
        motion = Motion.load(f, joint_map=joint_map).resample(fps)
        motion.text = text
        projected, clipped = project_clipped(motion)
        clips.append((projected, [text], {"source": Path(f).name, "split": "train"}))
        reports.append(RetargetReport(Path(f).name, projected.num_frames, projected.duration, clipped))
    return write_clips(clips, out, shard_size, mode), reports
