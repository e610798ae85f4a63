"""BVH export: the robot's skeleton from the URDF and a motion's frames, for Blender and animation tools.

Axes: BVH is Y-up with Z forward, as Blender's importer and most readers expect; the robot is
z-up with x forward and y to its left, so BVH (X, Y, Z) = robot (y, z, x), a rotation of the
axes (handedness kept). Units: centimetres (offsets and root positions; import in Blender with
scale 0.01 to get metres). Hierarchy: the pelvis is the ROOT, with position channels carrying
the grounded root motion (``grounding.ground``: a walk moves forward, a squat goes down) and
rotation channels for the pelvis pitch; every other URDF link is a JOINT placed at its URDF
joint's origin with the usual three rotation channels (Z X Y, degrees; Blender's importer needs
three), of which the one about that joint's axis carries the robot joint angle and the other two
stay 0. Leaves end in End Sites at the head top, the hands and the sole centres
(``robot.POINTS``). Frame time 1 / fps.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import atomic
from ..grounding import ground
from ..motion import Motion
from ..robot import JOINT_INDEX, POINTS, load_robot

UNIT = 100.0  # BVH units per metre (centimetres)
_AXIS_NAMES = ("Xrotation", "Yrotation", "Zrotation")
ROTATION_ORDER = ("Zrotation", "Xrotation", "Yrotation")  # the channels of every joint, the common BVH order


def to_bvh_axes(v: np.ndarray) -> np.ndarray:
    """Robot (x forward, y left, z up) -> BVH (X left, Y up, Z forward)."""
    v = np.asarray(v, dtype=np.float64)
    return np.stack([v[..., 1], v[..., 2], v[..., 0]], axis=-1)


def _channel(axis: np.ndarray) -> tuple[str, float]:
    """The BVH rotation channel of a URDF joint axis, and the sign that maps the angle onto it."""
    a = to_bvh_axes(axis)
    i = int(np.argmax(np.abs(a)))
    if not np.isclose(abs(a[i]), 1.0):
        raise ValueError(f"joint axis {axis} is not along a coordinate axis")
    return _AXIS_NAMES[i], float(np.sign(a[i]))


def _fmt(v: np.ndarray) -> str:
    return " ".join(f"{x:.6f}" for x in v)


def hierarchy() -> tuple[list[str], list[tuple[str, str, float]]]:
    """The HIERARCHY section's lines, and (joint name, its channel, sign) for each JOINT in file order."""
    robot = load_robot()
    children: dict[str, list] = {}
    for joint in robot.joints:
        children.setdefault(joint.parent, []).append(joint)
    ends = {link: offset for link, offset in POINTS.values() if link != "pelvis"}
    lines = [
        "HIERARCHY",
        "ROOT pelvis",
        "{",
        f"\tOFFSET {_fmt(np.zeros(3))}",
        f"\tCHANNELS 6 Xposition Yposition Zposition {' '.join(ROTATION_ORDER)}",
    ]
    channels: list[tuple[str, str, float]] = []

    def walk(link: str, depth: int) -> None:
        tab = "\t" * depth
        for joint in children.get(link, []):
            name, sign = _channel(joint.axis)
            channels.append((joint.name, name, sign))
            lines.extend(
                [
                    f"{tab}JOINT {joint.child}",
                    f"{tab}{{",
                    f"{tab}\tOFFSET {_fmt(UNIT * to_bvh_axes(joint.origin))}",
                    f"{tab}\tCHANNELS 3 {' '.join(ROTATION_ORDER)}",
                ]
            )
            if joint.child in ends and joint.child not in children:
                lines.extend(
                    [
                        f"{tab}\tEnd Site",
                        f"{tab}\t{{",
                        f"{tab}\t\tOFFSET {_fmt(UNIT * to_bvh_axes(np.array(ends[joint.child])))}",
                        f"{tab}\t}}",
                    ]
                )
            walk(joint.child, depth + 1)
            lines.append(f"{tab}}}")

    walk("pelvis", 1)
    lines.append("}")
    return lines, channels


def write_bvh(motion: Motion, path: str | Path) -> Path:
    """Write ``motion`` as BVH (atomically); see the module docstring for axes and units."""
    lines, channels = hierarchy()
    g = ground(motion)
    root = UNIT * to_bvh_axes(g.root_position)  # [T, 3]
    t = motion.num_frames
    rot = np.zeros((t, 1 + len(channels), 3))  # Z X Y per joint, the root's first
    rot[:, 0, ROTATION_ORDER.index("Xrotation")] = np.degrees(g.root_pitch)  # robot pitch (about y) is BVH X
    for k, (joint, channel, sign) in enumerate(channels, start=1):
        rot[:, k, ROTATION_ORDER.index(channel)] = sign * np.degrees(motion.positions[:, JOINT_INDEX[joint]])
    frames = np.concatenate([root, rot.reshape(t, -1)], axis=1)
    lines += ["MOTION", f"Frames: {motion.num_frames}", f"Frame Time: {1.0 / motion.fps:.8f}"]
    lines += [_fmt(row) for row in frames]
    atomic.write_text(Path(path), "\n".join(lines) + "\n")
    return Path(path)
