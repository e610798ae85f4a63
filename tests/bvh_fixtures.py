"""BVH files written from a DeepMimic capture through a skeleton's own forward kinematics, in the
naming, axes, units, rest pose and rotation order of a common motion-capture source.

Each limb's world rotation is composed down DeepMimic's chain (pelvis, chest, head; thighs,
shins, feet; upper arms, forearms); a bone that DeepMimic does not have (a clavicle, a second
spine or neck bone, a toe, a hand) turns with its parent. A rest pose with the arms raised (a
T-pose, an A-pose) holds each arm bone turned up from hanging, so the file's rotation of an arm is
the capture's turned back by that raise: what any exporter of such a rig writes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from textmotion.mocap import read_deepmimic

# (name, parent, offset in the body frame in metres: x forward, y up, z right; the DeepMimic limb it moves with)
Bone = tuple[str, str | None, tuple[float, float, float], str]


def _skeleton(names: dict[str, str], spine: list[str], neck: list[str], arm: float) -> list[Bone]:
    """A human skeleton whose bones are called ``names[role]`` (``{s}`` is the side's word);
    ``arm``: the rest arms' raise from hanging, radians (pi/2 a T-pose)."""
    bones: list[Bone] = [(names["hips"], None, (0.0, 0.0, 0.0), "pelvis")]
    parent = names["hips"]
    for i, name in enumerate(spine):
        bones.append((name, parent, (0.0, 0.1, 0.0), "chest" if i == len(spine) - 1 else "pelvis"))
        parent = name
    chest = parent
    for name in neck:
        bones.append((name, parent, (0.01, 0.08, 0.0), "chest"))
        parent = name
    bones.append((names["head"], parent, (0.01, 0.07, 0.0), "head"))
    down = np.array([0.0, -np.cos(arm), np.sin(arm)])  # the right arm's rest direction; the left is mirrored
    for side, word, z in (("l", names["left"], -1.0), ("r", names["right"], 1.0)):
        d = down * np.array([1.0, 1.0, z])
        hip = names.get("hipjoint")
        top = names["hips"]
        if hip:
            bones.append((hip.format(i=word[0]), top, (0.0, 0.0, 0.0), "pelvis"))
            top = hip.format(i=word[0])
        bones += [
            (names["thigh"].format(s=word), top, (0.0, -0.05, 0.09 * z), f"{side}_thigh"),
            (names["shin"].format(s=word), names["thigh"].format(s=word), (0.0, -0.42, 0.0), f"{side}_shin"),
            (names["foot"].format(s=word), names["shin"].format(s=word), (0.0, -0.41, 0.0), f"{side}_foot"),
            (names["toe"].format(s=word), names["foot"].format(s=word), (0.13, -0.05, 0.0), f"{side}_foot"),
            (names["clavicle"].format(s=word), chest, (0.0, 0.1, 0.04 * z), "chest"),
            (names["arm"].format(s=word), names["clavicle"].format(s=word), (0.0, 0.0, 0.14 * z), f"{side}_upper_arm"),
            (names["forearm"].format(s=word), names["arm"].format(s=word), tuple(0.28 * d), f"{side}_forearm"),
            (names["hand"].format(s=word), names["forearm"].format(s=word), tuple(0.25 * d), f"{side}_forearm"),
        ]
    return bones


CMU = {
    "hips": "Hips", "head": "Head", "left": "Left", "right": "Right", "hipjoint": "{i}HipJoint",
    "thigh": "{s}UpLeg", "shin": "{s}Leg", "foot": "{s}Foot", "toe": "{s}ToeBase", "clavicle": "{s}Shoulder",
    "arm": "{s}Arm", "forearm": "{s}ForeArm", "hand": "{s}Hand",
}  # fmt: skip
MIXAMO = {k: (f"mixamorig:{v}" if k not in ("left", "right") else v) for k, v in CMU.items() if k != "hipjoint"}


@dataclass
class Layout:
    """How a source writes its files: the body frame's axes in the file's (rows x, y, z), the
    units per metre, the rotation channels' order, the names, spine and neck bones, the arms' raise."""

    axes: np.ndarray
    unit: float
    order: str
    names: dict[str, str]
    spine: list[str]
    neck: list[str]
    arm: float


RIGIFY = {
    "hips": "spine", "head": "spine.006", "left": "L", "right": "R", "thigh": "thigh.{s}", "shin": "shin.{s}",
    "foot": "foot.{s}", "toe": "toe.{s}", "clavicle": "shoulder.{s}", "arm": "upper_arm.{s}",
    "forearm": "forearm.{s}", "hand": "hand.{s}",
}  # fmt: skip
# Blender's metarig: Z-up, facing -Y, metres, a T-pose, channels X Y Z; the head is not called head
RIGIFY_LAYOUT = Layout(
    np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]),
    1.0,
    "XYZ",
    RIGIFY,
    ["spine.001", "spine.002", "spine.003"],
    ["spine.004", "spine.005"],
    np.pi / 2,
)
# CMU: Z-up, facing -Y, centimetres, a T-pose, channels Z Y X
CMU_LAYOUT = Layout(
    np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]),
    100.0,
    "ZYX",
    CMU,
    ["LowerBack", "Spine", "Spine1"],
    ["Neck", "Neck1"],
    np.pi / 2,
)
# Mixamo: Y-up, facing +Z, centimetres, an A-pose (arms 45 degrees down), channels Z X Y
MIXAMO_LAYOUT = Layout(
    np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),
    100.0,
    "ZXY",
    MIXAMO,
    ["mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2"],
    ["mixamorig:Neck"],
    np.pi / 4,
)


def _q(wxyz: np.ndarray) -> Rotation:
    return Rotation.from_quat(wxyz[:, [1, 2, 3, 0]])


def write_from_deepmimic(deepmimic: Path, out: Path, layout: Layout) -> Path:
    """Write the DeepMimic clip as a BVH file laid out as ``layout`` says."""
    f, times, _ = read_deepmimic(deepmimic)
    n = len(times)
    rz = {
        k: Rotation.from_rotvec(np.outer(f[k][:, 0], [0.0, 0.0, 1.0]))
        for k in ("l_knee", "r_knee", "l_elbow", "r_elbow")
    }
    world = {"pelvis": _q(f["root_rot"])}
    world["chest"] = world["pelvis"] * _q(f["chest"])
    world["head"] = world["chest"] * _q(f["neck"])
    for s in "lr":
        world[f"{s}_thigh"] = world["pelvis"] * _q(f[f"{s}_hip"])
        world[f"{s}_shin"] = world[f"{s}_thigh"] * rz[f"{s}_knee"]
        world[f"{s}_foot"] = world[f"{s}_shin"] * _q(f[f"{s}_ankle"])
        raise_ = Rotation.from_rotvec([(1.0 if s == "l" else -1.0) * layout.arm, 0.0, 0.0])
        world[f"{s}_upper_arm"] = world["chest"] * _q(f[f"{s}_shoulder"]) * raise_.inv()
        world[f"{s}_forearm"] = world["chest"] * _q(f[f"{s}_shoulder"]) * rz[f"{s}_elbow"] * raise_.inv()
    bones = _skeleton(layout.names, layout.spine, layout.neck, layout.arm)
    to_file = Rotation.from_matrix(layout.axes).inv()  # body -> file axes
    lines, rows = ["HIERARCHY"], [to_file.apply(f["root_pos"]) * layout.unit]
    channels = " ".join(f"{a}rotation" for a in layout.order)
    children: dict[str | None, list[Bone]] = {}
    for b in bones:
        children.setdefault(b[1], []).append(b)

    def write(bone: Bone, depth: int) -> None:
        name, parent, offset, limb = bone
        tab = "\t" * depth
        head = f"ROOT {name}" if parent is None else f"JOINT {name}"
        pos = "Xposition Yposition Zposition " if parent is None else ""
        count = 6 if parent is None else 3
        o = to_file.apply(np.array(offset)) * layout.unit
        lines.extend([f"{tab}{head}", f"{tab}{{", f"{tab}\tOFFSET {o[0]:.6f} {o[1]:.6f} {o[2]:.6f}"])
        lines.append(f"{tab}\tCHANNELS {count} {pos}{channels}")
        up = next(b for b in bones if b[0] == parent)[3] if parent else None
        local = world[limb] if up is None else world[up].inv() * world[limb]
        rows.append((to_file * local * to_file.inv()).as_euler(layout.order, degrees=True))
        for child in children.get(name, []):
            write(child, depth + 1)
        if name not in children:
            lines.extend(
                [f"{tab}\tEnd Site", f"{tab}\t{{", f"{tab}\t\tOFFSET 0.0 {layout.unit * 0.05:.6f} 0.0", f"{tab}\t}}"]
            )
        lines.append(f"{tab}}}")

    write(bones[0], 0)
    step = float(np.median(np.diff(times)))
    lines += ["MOTION", f"Frames: {n}", f"Frame Time: {step:.8f}"]
    frames = np.concatenate(rows, axis=1)
    lines += [" ".join(f"{v:.6f}" for v in row) for row in frames]
    out.write_text("\n".join(lines) + "\n")
    return out
