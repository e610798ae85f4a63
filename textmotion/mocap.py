"""Importers for users' own recordings: DeepMimic motion files and CSV with a joint-name map,
retargeted to the 14-joint robot and written as a dataset folder.

DeepMimic frames (``humanoid3d_*.txt`` in pybullet_data): duration, root position (3), root
rotation, then chest, neck, right hip, right knee, right ankle, right shoulder, right elbow, left
hip, left knee, left ankle, left shoulder, left elbow; spherical joints are w, x, y, z quaternions.
Its frame is y up, x forward (the walk advances along +x), so z points to the character's right.

Retargeting: a pitch is the sagittal angle (about z) of the direction the limb points to (thighs
and arms rest pointing down, feet forward, chest and head up); a yaw is the twist about the limb's
own long or vertical axis (swing-twist decomposition). What remains, abduction and roll, has no
joint on the robot and is dropped. Clips that DeepMimic marks ``"Loop": "wrap"`` (the walk, the
run) are one cycle and are repeated to at least ``MIN_LOOP_SECONDS``.

| robot joint | from | sign | why |
|---|---|---|---|
| hip_pitch | thigh direction about z | + | rotating the leg about z (right) swings it forward |
| knee_pitch | knee | - | DeepMimic knees are negative when bent |
| ankle_pitch | foot direction about z | + | +z lifts the toes (dorsiflexion), as ours |
| shoulder_pitch | arm elevation from hanging | - forward or sideways, + back | no abduction: side raises go in front |
| shoulder_yaw | twist about the arm (y) | + left, - right | +y turns a forearm to the left: outward for the left arm |
| elbow_pitch | elbow | + | both positive when bent |
| waist_yaw | chest twist about y | + | +y turns the chest to the left |
| neck_pitch | head direction about z | - | +z tilts the head back; ours tilts it down |
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .dataset import write_clips
from .errors import TextMotionError
from .motion import Motion, project
from .robot import JOINT_NAMES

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
MIN_LOOP_SECONDS = 4.0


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


def _rotations(quat_wxyz: np.ndarray):
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(quat_wxyz[:, [1, 2, 3, 0]])


def _swing_pitch(quat_wxyz: np.ndarray, rest: np.ndarray) -> np.ndarray:
    """Sagittal angle (about z) of a limb whose rest direction is ``rest``: the direction it
    points to, projected on the x-y plane. Robust where Euler angles mix pitch into roll."""
    d = _rotations(quat_wxyz).apply(rest)
    return np.arctan2(np.cross(rest, d)[:, 2], (d[:, :2] * rest[:2]).sum(1))


def _arm_pitch(quat_wxyz: np.ndarray) -> np.ndarray:
    """Shoulder pitch (robot sign) that keeps the arm's elevation: the robot has no abduction, so
    an arm raised to the side becomes one raised as high in front; one swung back stays back."""
    d = _rotations(quat_wxyz).apply(_DOWN)
    elevation = np.arccos(np.clip(-d[:, 1], -1.0, 1.0))
    backward = (d[:, 0] < 0) & (np.abs(d[:, 0]) > np.abs(d[:, 2]))
    return np.where(backward, elevation, -elevation)


def _twist(quat_wxyz: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Rotation about ``axis`` (swing-twist decomposition), in radians."""
    q = quat_wxyz / np.linalg.norm(quat_wxyz, axis=1, keepdims=True)
    proj = q[:, 1:] @ axis
    return 2 * np.arctan2(proj, q[:, 0])


_DOWN = np.array([0.0, -1.0, 0.0])
_FORWARD = np.array([1.0, 0.0, 0.0])
_UP = np.array([0.0, 1.0, 0.0])


def retarget_deepmimic(path: str | Path, fps: float = 50.0, text: str = "") -> tuple[Motion, dict]:
    """The clip as a robot ``Motion`` at ``fps``, projected onto the limits, and a per-joint report
    of how much the projection clipped (max rad and share of frames)."""
    fields, times, loops = read_deepmimic(path)
    q = np.zeros((len(times), len(JOINT_NAMES)))
    col = {n: i for i, n in enumerate(JOINT_NAMES)}
    for s in "lr":
        q[:, col[f"{s}_hip_pitch"]] = _swing_pitch(fields[f"{s}_hip"], _DOWN)
        q[:, col[f"{s}_knee_pitch"]] = -fields[f"{s}_knee"][:, 0]
        q[:, col[f"{s}_ankle_pitch"]] = _swing_pitch(fields[f"{s}_ankle"], _FORWARD)
        q[:, col[f"{s}_shoulder_pitch"]] = _arm_pitch(fields[f"{s}_shoulder"])
        q[:, col[f"{s}_shoulder_yaw"]] = _twist(fields[f"{s}_shoulder"], _UP) * (1 if s == "l" else -1)
        q[:, col[f"{s}_elbow_pitch"]] = fields[f"{s}_elbow"][:, 0]
    q[:, col["waist_yaw"]] = _twist(fields["chest"], _UP)
    q[:, col["neck_pitch"]] = -_swing_pitch(fields["neck"], _UP)
    root_pos = fields["root_pos"]
    if loops:  # one cycle whose last frame is its first: repeat it, carrying the root forward
        reps = int(np.ceil(MIN_LOOP_SECONDS / times[-1]))
        shift = root_pos[-1] - root_pos[0]
        shift[1] = 0.0  # height does not accumulate
        q = np.concatenate([q[:-1]] * reps + [q[-1:]])
        root_pos = np.concatenate(
            [root_pos[:-1] + k * shift for k in range(reps)] + [root_pos[-1:] + (reps - 1) * shift]
        )
        times = np.concatenate(
            [times[:-1] + k * times[-1] for k in range(reps)] + [times[-1:] + (reps - 1) * times[-1]]
        )
    # the file's frames may be unevenly spaced: interpolate to an even grid first
    native = 1.0 / float(np.median(np.diff(times)))
    grid = np.arange(round(times[-1] * native) + 1) / native
    even = np.stack([np.interp(grid, times, q[:, j]) for j in range(q.shape[1])], axis=1)
    root = np.stack([np.interp(grid, times, root_pos[:, j]) for j in range(3)], axis=1)
    meta = {
        "source": str(Path(path).name),
        "format": "deepmimic",
        # root in the robot's frame (x forward, y left, z up) for walking references
        "root_position": np.stack([root[:, 0], -root[:, 2], root[:, 1]], axis=1)[:: max(1, int(native // 10))]
        .round(4)
        .tolist(),
    }
    motion = Motion(even, native, text, meta).resample(fps)
    projected, report = project(motion)
    clipped = {
        n: {
            "max_rad": report.per_joint_max_change[n],
            "share_frames": float((np.abs(projected.positions[:, i] - motion.positions[:, i]) > 1e-6).mean()),
        }
        for i, n in enumerate(JOINT_NAMES)
    }
    projected.metadata["clipped"] = clipped
    return projected, clipped


def default_caption(path: Path) -> str:
    """'humanoid3d_walk.txt' -> 'walk like a person'."""
    word = path.stem.split("_", 1)[-1].replace("_", " ")
    return f"{word} like a person"


def import_deepmimic(
    files: list[str | Path],
    out: str | Path,
    text: str | None = None,
    fps: float = 50.0,
    shard_size: int | None = None,
    mode: str = "new",
) -> tuple[Path, list[dict]]:
    clips, reports = [], []
    for f in files:
        f = Path(f)
        caption = text or default_caption(f)
        motion, clipped = retarget_deepmimic(f, fps, caption)
        clips.append((motion, [caption], {"source": f.name, "split": "train"}))
        reports.append({"file": str(f), "frames": motion.num_frames, "seconds": motion.duration, "clipped": clipped})
    return write_clips(clips, out, shard_size, mode), reports


def import_csv(
    files: list[str | Path],
    out: str | Path,
    joint_map: dict[str, str] | None,
    text: str,
    fps: float = 50.0,
    shard_size: int | None = None,
    mode: str = "new",
) -> tuple[Path, list[dict]]:
    """CSV clips (a ``time`` column, then joint columns named as in ``joint_map`` or as the robot's)."""
    clips, reports = [], []
    for f in files:
        motion = Motion.load(f, joint_map=joint_map).resample(fps)
        motion.text = text
        projected, report = project(motion)
        clips.append((projected, [text], {"source": Path(f).name, "split": "train"}))
        reports.append(
            {
                "file": str(f),
                "frames": projected.num_frames,
                "seconds": projected.duration,
                "clipped": report.per_joint_max_change,
            }
        )
    return write_clips(clips, out, shard_size, mode), reports
