"""Retargeting a human capture onto the 14-joint robot: one module for every importer.

An importer (DeepMimic, BVH) brings its capture into one form, :class:`HumanPose`: the local
rotation of each limb relative to its parent limb, in one body frame (x forward, y up, z to the
character's right, DeepMimic's own) where the rest pose is standing straight with the arms
hanging, the feet forward and the head up. From there the mapping is the same for all of them:

| robot joint | from | sign | why |
|---|---|---|---|
| hip_pitch | thigh direction about z | + | rotating the leg about z (right) swings it forward |
| knee_pitch | knee bend about z | - | a knee bends backwards: negative about z |
| ankle_pitch | foot direction about z | + | +z lifts the toes (dorsiflexion), as ours |
| shoulder_pitch | arm elevation from hanging | - forward or sideways, + back | no abduction: side raises go in front |
| shoulder_yaw | twist about the arm (y) | + left, - right | +y turns a forearm to the left: outward for the left arm |
| elbow_pitch | elbow bend about z | + | an elbow bends forwards: positive about z |
| waist_yaw | chest twist about y | + | +y turns the chest to the left |
| neck_pitch | head direction about z | - | +z tilts the head back; ours tilts it down |

A pitch is the sagittal angle of the direction the limb points to (robust where Euler angles mix
pitch into roll); a yaw is the twist about the limb's own axis (swing-twist decomposition). What
remains has no joint on the robot: abduction, hip and neck roll and yaw, bending the waist. It is
dropped, and :class:`RetargetReport` says per clip in what share of frames it exceeded
``MATTERS_RAD``. Looping clips (one cycle whose last frame is its first) are repeated to at
least ``MIN_LOOP_SECONDS``. The result is projected onto the robot's limits, and the report says
per joint how much the projection clipped.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from .motion import Motion, project
from .robot import JOINT_NAMES

MIN_LOOP_SECONDS = 4.0
MATTERS_RAD = 0.2  # a dropped degree of freedom beyond this (about 11 degrees) is reported as lost

DOWN = np.array([0.0, -1.0, 0.0])
FORWARD = np.array([1.0, 0.0, 0.0])
UP = np.array([0.0, 1.0, 0.0])

# the limbs a HumanPose carries a rotation for, each relative to its parent limb
LIMBS = ("chest", "neck", "l_hip", "l_ankle", "l_shoulder", "r_hip", "r_ankle", "r_shoulder")


@dataclass
class HumanPose:
    """A capture in the body frame (x forward, y up, z right; rest: standing, arms hanging).

    ``rotations``: limb name (``LIMBS``) -> [T, 4] local rotations as w, x, y, z quaternions;
    ``knee`` / ``elbow``: side ("l", "r") -> [T] bend about z (knees negative when bent, elbows
    positive); ``root``: [T, 3] pelvis position in metres and ``root_rotation`` [T, 4] its
    orientation, in the capture's world (x forward, y up, z right); ``times``: [T] seconds;
    ``loops``: the last frame closes one cycle.
    """

    rotations: dict[str, np.ndarray]
    knee: dict[str, np.ndarray]
    elbow: dict[str, np.ndarray]
    root: np.ndarray
    root_rotation: np.ndarray
    times: np.ndarray
    loops: bool = False


@dataclass
class Clipping:
    """How much the projection onto the limits moved one joint."""

    max_rad: float
    share_frames: float


@dataclass
class RetargetReport:
    """What retargeting one clip changed: per robot joint what the limits clipped, and per
    degree of freedom the robot lacks the share of frames where it exceeded ``MATTERS_RAD``."""

    file: str
    frames: int
    seconds: float
    clipped: dict[str, Clipping]
    lost: dict[str, float] = field(default_factory=dict)

    def summary(self) -> str:
        worst = ", ".join(f"{k} {v.max_rad:.3f}" for k, v in self.clipped.items() if v.max_rad > 1e-3)
        lost = ", ".join(f"{k} {v:.0%}" for k, v in self.lost.items() if v > 0)
        return (
            f"{self.file}: {self.frames} frames ({self.seconds:.2f} s); clipped by the limits (max rad): "
            f"{worst or 'nothing'}; not followed (share of frames): {lost or 'nothing'}"
        )

    def to_json(self) -> dict:
        return {
            "clipped": {k: {"max_rad": v.max_rad, "share_frames": v.share_frames} for k, v in self.clipped.items()},
            "lost": self.lost,
        }


def rotations(quat_wxyz: np.ndarray) -> Rotation:
    return Rotation.from_quat(quat_wxyz[:, [1, 2, 3, 0]])


def wxyz(rotation: Rotation) -> np.ndarray:
    """[T, 4] w, x, y, z quaternions (the order of DeepMimic files and ``HumanPose``) of ``rotation``."""
    return rotation.as_quat()[:, [3, 0, 1, 2]]


def swing_pitch(quat_wxyz: np.ndarray, rest: np.ndarray) -> np.ndarray:
    """Sagittal angle (about z) of a limb whose rest direction is ``rest``: the direction it
    points to, projected on the x-y plane."""
    d = rotations(quat_wxyz).apply(rest)
    return np.arctan2(np.cross(rest, d)[:, 2], (d[:, :2] * rest[:2]).sum(1))


def arm_pitch(quat_wxyz: np.ndarray) -> np.ndarray:
    """Shoulder pitch (robot sign) that keeps the arm's elevation: the robot has no abduction, so
    an arm raised to the side becomes one raised as high in front; one swung back stays back."""
    d = rotations(quat_wxyz).apply(DOWN)
    elevation = np.arccos(np.clip(-d[:, 1], -1.0, 1.0))
    backward = (d[:, 0] < 0) & (np.abs(d[:, 0]) > np.abs(d[:, 2]))
    return np.where(backward, elevation, -elevation)


def twist(quat_wxyz: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Rotation about ``axis`` (swing-twist decomposition), in radians within (-pi, pi]: q and -q
    are the same rotation, and either sign may come from a file."""
    q = quat_wxyz / np.linalg.norm(quat_wxyz, axis=1, keepdims=True)
    q = q * np.where(q[:, :1] < 0, -1.0, 1.0)  # w >= 0 keeps the angle within (-pi, pi]
    return 2 * np.arctan2(q[:, 1:] @ axis, q[:, 0])


def _out_of_plane(quat_wxyz: np.ndarray, rest: np.ndarray) -> np.ndarray:
    """Angle between a limb's direction and the sagittal (x-y) plane."""
    return np.abs(np.arcsin(np.clip(rotations(quat_wxyz).apply(rest)[:, 2], -1.0, 1.0)))


def _lost(pose: HumanPose) -> dict[str, float]:
    """Share of frames where a degree of freedom the robot lacks exceeded ``MATTERS_RAD``."""
    r = pose.rotations

    def share(*angles: np.ndarray) -> float:
        return float((np.max(np.abs(np.stack(angles)), axis=0) > MATTERS_RAD).mean())

    # the pelvis turning about the vertical or tipping sideways: a Motion carries no root orientation
    heading = rotations(pose.root_rotation[:1]).inv() * rotations(pose.root_rotation)
    return {
        "pelvis_turn": share(twist(wxyz(heading), UP)),
        "pelvis_tilt_sideways": share(_out_of_plane(pose.root_rotation, UP)),
        "hip_abduction": share(*(_out_of_plane(r[f"{s}_hip"], DOWN) for s in "lr")),
        "hip_twist": share(*(twist(r[f"{s}_hip"], UP) for s in "lr")),
        "shoulder_abduction": share(*(_out_of_plane(r[f"{s}_shoulder"], DOWN) for s in "lr")),
        "waist_bend": share(np.arccos(np.clip(rotations(r["chest"]).apply(UP)[:, 1], -1.0, 1.0))),
        "neck_yaw": share(twist(r["neck"], UP)),
        "neck_roll": share(_out_of_plane(r["neck"], UP)),
    }


def _repeat_cycle(q: np.ndarray, root: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, ...]:
    """One cycle whose last frame is its first, repeated to ``MIN_LOOP_SECONDS``, carrying the
    root forward (height does not accumulate)."""
    reps = int(np.ceil(MIN_LOOP_SECONDS / times[-1]))
    shift = root[-1] - root[0]
    shift[1] = 0.0
    q = np.concatenate([q[:-1]] * reps + [q[-1:]])
    root = np.concatenate([root[:-1] + k * shift for k in range(reps)] + [root[-1:] + (reps - 1) * shift])
    times = np.concatenate([times[:-1] + k * times[-1] for k in range(reps)] + [times[-1:] + (reps - 1) * times[-1]])
    return q, root, times


def joint_angles(pose: HumanPose) -> np.ndarray:
    """[T, 14] robot joint angles (before the limits) of a capture; see the module's table."""
    r = pose.rotations
    q = np.zeros((len(pose.times), len(JOINT_NAMES)))
    col = {n: i for i, n in enumerate(JOINT_NAMES)}
    for s in "lr":
        q[:, col[f"{s}_hip_pitch"]] = swing_pitch(r[f"{s}_hip"], DOWN)
        q[:, col[f"{s}_knee_pitch"]] = -pose.knee[s]
        q[:, col[f"{s}_ankle_pitch"]] = swing_pitch(r[f"{s}_ankle"], FORWARD)
        q[:, col[f"{s}_shoulder_pitch"]] = arm_pitch(r[f"{s}_shoulder"])
        q[:, col[f"{s}_shoulder_yaw"]] = twist(r[f"{s}_shoulder"], UP) * (1 if s == "l" else -1)
        q[:, col[f"{s}_elbow_pitch"]] = pose.elbow[s]
    q[:, col["waist_yaw"]] = twist(r["chest"], UP)
    q[:, col["neck_pitch"]] = -swing_pitch(r["neck"], UP)
    return q


def project_clipped(motion: Motion) -> tuple[Motion, dict[str, Clipping]]:
    """``motion`` projected onto the limits, and per joint how much the projection moved it."""
    projected, limits = project(motion)
    moved = np.abs(projected.positions - motion.positions) > 1e-6
    clipped = {
        n: Clipping(limits.per_joint_max_change[n], float(moved[:, i].mean())) for i, n in enumerate(JOINT_NAMES)
    }
    return projected, clipped


def to_motion(pose: HumanPose, fps: float, text: str, source: str, fmt: str) -> tuple[Motion, RetargetReport]:
    """The capture as a robot ``Motion`` at ``fps``, projected onto the limits, with its report.
    ``metadata["root_position"]`` holds the pelvis in the robot's frame (x forward, y left, z up)
    at about 10 Hz, for walking references; ``metadata["retarget"]`` the report."""
    q, root, times = joint_angles(pose), pose.root, pose.times
    if pose.loops:
        q, root, times = _repeat_cycle(q, root.copy(), times)
    # the file's frames may be unevenly spaced: interpolate to an even grid first
    native = 1.0 / float(np.median(np.diff(times)))
    grid = np.arange(round(times[-1] * native) + 1) / native
    even = np.stack([np.interp(grid, times, q[:, j]) for j in range(q.shape[1])], axis=1)
    root = np.stack([np.interp(grid, times, root[:, j]) for j in range(3)], axis=1)
    meta = {
        "source": source,
        "format": fmt,
        "root_position": np.stack([root[:, 0], -root[:, 2], root[:, 1]], axis=1)[:: max(1, int(native // 10))]
        .round(4)
        .tolist(),
    }
    projected, clipped = project_clipped(Motion(even, native, text, meta).resample(fps))
    report = RetargetReport(source, projected.num_frames, projected.duration, clipped, _lost(pose))
    projected.metadata["clipped"] = report.to_json()["clipped"]
    projected.metadata["lost"] = report.lost
    return projected, report
