"""Reading BVH motion capture from any human skeleton into the retargeting's ``HumanPose``.

The hierarchy is parsed by ``bvhio``; the MOTION block, one row of numbers a frame, is read by
numpy in one call: bvhio builds a pose object per joint and frame in Python, which takes about
three times as long as this whole read (``eval/results/bvh_import.md``). Each joint's rotation
channels are intrinsic Euler angles in the order the file lists them (``Zrotation Xrotation
Yrotation`` is Rz @ Rx @ Ry), so any order works.

Bones are placed by their names in the common schemes and then by the skeleton's shape:
- a foot is a bone named foot or ankle; its parent is the shin and the shin's parent the thigh;
- a forearm is named forearm, lowerarm or elbow (else it is the parent of a hand or wrist); its
  parent is the upper arm;
- the pelvis is where the two thighs meet, the chest where the arms meet; the head is named head,
  else it is the end of the chain above the chest that leads to neither arm;
- the side is a left/right or L/R word at either end ("LeftUpLeg", "mixamorig:LeftArm",
  "thigh.L", "l_foot", "LHipJoint"); a ``mixamorig:``-style namespace is dropped.
So CMU, LAFAN1, Mixamo, Rokoko, Xsens, Blender/Rigify and this project's own export are read as
they are; a ``bone map`` (role -> bone name, roles in ``ROLES``) places anything else.

Axes and units come from the rest pose: up is the coordinate axis nearest to feet-to-head, left
the direction from the right thigh to the left one, so Y-up and Z-up files facing any way read
alike; the pelvis trajectory is scaled by the robot's leg length over the capture's, whatever the
unit. The rest pose's legs, spine and head are taken as standing straight; its arms as they are
(a T-pose's or an A-pose's), so a BVH rotation is re-expressed against arms hanging.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from .errors import TextMotionError
from .extras import require
from .retarget import DOWN, HumanPose, swing_pitch, wxyz
from .robot import LEG_LENGTH

SIDED_ROLES = ("thigh", "shin", "foot", "upper_arm", "forearm")
ROLES = ("pelvis", "chest", "head", *(f"{s}_{r}" for s in "lr" for r in SIDED_ROLES))

_FOOT = {"foot", "ankle"}
_FOREARM = {"forearm", "lowerarm", "elbow", "loarm"}
_HAND = {"hand", "wrist"}
_HEAD = {"head"}


class BvhError(TextMotionError):
    """A BVH file that cannot be read or whose skeleton cannot be placed; the message says which."""


@dataclass
class BvhClip:
    """A BVH file as read: joints in file order with their parents (-1 for the root), rest
    offsets [J, 3], the end of each leaf (or ``None``), rotation channels per joint, and per frame
    the root position [T, 3] and each joint's local rotation."""

    names: list[str]
    parents: list[int]
    offsets: np.ndarray
    leaf_ends: list[np.ndarray | None]
    root_position: np.ndarray
    local: list[Rotation]
    frame_time: float

    @property
    def num_frames(self) -> int:
        return len(self.root_position)


def _hierarchy(
    path: Path, text: str
) -> tuple[list[str], list[int], np.ndarray, list[np.ndarray | None], list[list[str]]]:
    require("mocap", "BVH import", "bvhio")
    import bvhio

    if not re.search(r"^\s*MOTION\s*$", text, re.MULTILINE):
        # bvhio reads past the end of a file cut inside its HIERARCHY for ever: say so before calling it
        raise BvhError(f"{path}: not a BVH file (no MOTION section: cut short?)")
    try:
        root = bvhio.readAsBvh(str(path), loadKeyFrames=False).Root
    except (SyntaxError, ValueError, IndexError, TypeError, UnicodeDecodeError) as e:
        where = f" (line {e.args[1][1]})" if len(e.args) > 1 and isinstance(e.args[1], tuple) else ""
        raise BvhError(f"{path}: not a BVH file: {e.args[0] if e.args else e}{where}") from None
    names: list[str] = []
    parents: list[int] = []
    offsets: list[np.ndarray] = []
    ends: list[np.ndarray | None] = []
    channels: list[list[str]] = []

    def walk(joint, parent: int) -> None:
        index = len(names)
        names.append(joint.Name)
        parents.append(parent)
        offsets.append(np.array(joint.Offset.to_list(), dtype=np.float64))
        channels.append(list(joint.Channels))
        ends.append(np.array(joint.EndSite.to_list(), dtype=np.float64) if not joint.Children else None)
        for child in joint.Children:
            walk(child, index)

    walk(root, -1)
    return names, parents, np.array(offsets), ends, channels


def read_bvh(path: str | Path) -> BvhClip:
    """Parse a BVH file: its hierarchy, and every frame's root position and local rotations."""
    path = Path(path)
    if not path.is_file():
        raise BvhError(f"{path}: no such BVH file")
    text = path.read_text(encoding="utf-8", errors="replace")
    names, parents, offsets, ends, channels = _hierarchy(path, text)
    match = re.search(r"^\s*Frames:\s*(\d+)\s*$\s*^\s*Frame Time:\s*(\S+)\s*$", text, re.MULTILINE)
    if match is None:
        raise BvhError(f"{path}: no 'Frames:' and 'Frame Time:' lines after MOTION")
    count, frame_time = int(match.group(1)), float(match.group(2))
    width = sum(len(c) for c in channels)
    try:
        values = np.array(text[match.end() :].split(), dtype=np.float64)
    except ValueError as e:
        raise BvhError(f"{path}: a frame holds something that is not a number ({e})") from None
    if count < 2 or values.size != count * width or not np.isfinite(values).all() or frame_time <= 0:
        raise BvhError(
            f"{path}: expected {count} frames of {width} finite values and a positive frame time, "
            f"got {values.size} values (need at least 2 frames)"
        )
    frames = values.reshape(count, width)
    local, root_position, col = [], np.tile(offsets[0], (count, 1)), 0
    for j, chans in enumerate(channels):
        order = "".join(c[0].upper() for c in chans if c.lower().endswith("rotation"))
        rot_cols = [col + k for k, c in enumerate(chans) if c.lower().endswith("rotation")]
        if j == 0:
            for k, c in enumerate(chans):
                if c.lower().endswith("position"):
                    root_position[:, "XYZ".index(c[0].upper())] = frames[:, col + k]
        local.append(
            Rotation.from_euler(order, frames[:, rot_cols], degrees=True) if order else Rotation.identity(count)
        )
        col += len(chans)
    return BvhClip(names, parents, offsets, ends, root_position, local, frame_time)


def _side_and_base(name: str) -> tuple[str | None, str]:
    """('l' | 'r' | None, the bone's word without side, namespace, separators or digits)."""
    bare = name.split(":")[-1]
    low = bare.lower()
    side, rest = None, low
    for s, word in (("l", "left"), ("r", "right")):
        if low.startswith(word) or low.endswith(word):
            side, rest = s, low.removeprefix(word).removesuffix(word)
            break
        if re.match(rf"^{s}[._\- ]", low) or re.search(rf"[._\- ]{s}$", low):
            side, rest = s, re.sub(rf"^{s}[._\- ]|[._\- ]{s}$", "", low)
            break
        if len(bare) > 1 and bare[0] == s.upper() and bare[1].isupper():  # CMU's "LHipJoint"
            side, rest = s, low[1:]
            break
    return side, re.sub(r"[^a-z]", "", rest)


def place_bones(names: list[str], parents: list[int], bone_map: dict[str, str] | None = None) -> dict[str, int]:
    """Role (``ROLES``) -> joint index. Raises ``BvhError`` naming the roles it could not place."""
    # one function: a list of naming rules tried in order (the bone map, then names, then the
    # tree's shape), each filling only the roles the ones before it left open
    index = {n: i for i, n in enumerate(names)}
    roles: dict[str, int] = {}
    for role, bone in (bone_map or {}).items():
        if role not in ROLES:
            raise BvhError(f"bone map: unknown role {role!r} (roles: {', '.join(ROLES)})")
        if bone not in index:
            raise BvhError(f"bone map: no bone {bone!r} in the file for {role}")
        roles[role] = index[bone]
    read = [_side_and_base(n) for n in names]

    def named(side: str | None, words: set[str]) -> int | None:
        found = [i for i, (s, base) in enumerate(read) if s == side and base in words]
        return found[0] if found else None

    def parent(i: int | None) -> int | None:
        return parents[i] if i is not None and parents[i] >= 0 else None

    for s in "lr":
        foot = roles.get(f"{s}_foot", named(s, _FOOT))
        shin = roles.get(f"{s}_shin", parent(foot))
        thigh = roles.get(f"{s}_thigh", parent(shin))
        forearm = roles.get(f"{s}_forearm", named(s, _FOREARM))
        forearm = forearm if forearm is not None else parent(named(s, _HAND))
        upper = roles.get(f"{s}_upper_arm", parent(forearm))
        for role, i in (("foot", foot), ("shin", shin), ("thigh", thigh), ("forearm", forearm), ("upper_arm", upper)):
            if i is not None:
                roles[f"{s}_{role}"] = i
    head = roles.get("head", named(None, _HEAD))
    if head is not None:
        roles["head"] = head

    def ancestors(i: int) -> list[int]:
        chain = []
        while i >= 0:
            chain.append(i)
            i = parents[i]
        return chain

    def meet(a: str, b: str) -> int | None:
        if a not in roles or b not in roles:
            return None
        chain = ancestors(roles[a])
        i = parents[roles[b]]
        while i >= 0 and i not in chain:
            i = parents[i]
        return i if i >= 0 else None

    for role, (a, b) in (("pelvis", ("l_thigh", "r_thigh")), ("chest", ("l_upper_arm", "r_upper_arm"))):
        where = roles.get(role, meet(a, b))
        if where is not None:
            roles[role] = where
    if "head" not in roles and "chest" in roles:  # unnamed (Blender's metarig: spine.006): the spine's end
        arms = {roles[r] for r in ("l_upper_arm", "r_upper_arm")}
        above = [
            i
            for i in range(len(names))
            if roles["chest"] in ancestors(i)[1:]
            and not arms & set(ancestors(i))
            and not any(i in ancestors(a) for a in arms)
        ]
        if above:
            roles["head"] = max(above, key=lambda i: len(ancestors(i)))
    # the pelvis and chest follow from the legs and arms: name them only where those were placed
    follows = {"pelvis": ("l_thigh", "r_thigh"), "chest": ("l_upper_arm", "r_upper_arm")}
    missing = [r for r in ROLES if r not in roles and all(p in roles for p in follows.get(r, ()))]
    if missing:
        raise BvhError(
            f"could not place the bones for {', '.join(missing)} (bones in the file: {', '.join(names)}); "
            "name them with a bone map (--bone-map map.json: role -> bone)"
        )
    return roles


def _rest_positions(clip: BvhClip) -> np.ndarray:
    pos = np.zeros_like(clip.offsets)
    for j, p in enumerate(clip.parents):
        pos[j] = clip.offsets[j] + (pos[p] if p >= 0 else 0.0)
    return pos


def _child_position(clip: BvhClip, rest: np.ndarray, j: int) -> np.ndarray:
    """Where the bone of joint ``j`` ends at rest: its first child, or its end site."""
    children = [c for c, p in enumerate(clip.parents) if p == j]
    if children:
        return rest[children[0]]
    end = clip.leaf_ends[j]
    return rest[j] + (end if end is not None else np.zeros(3))


def body_axes(rest: np.ndarray, roles: dict[str, int]) -> np.ndarray:
    """The 3x3 matrix whose rows are the body frame's x forward, y up, z right in the file's axes."""
    feet = (rest[roles["l_foot"]] + rest[roles["r_foot"]]) / 2
    rise = rest[roles["head"]] - feet
    up = np.zeros(3)
    up[int(np.argmax(np.abs(rise)))] = np.sign(rise[np.argmax(np.abs(rise))])
    left = rest[roles["l_thigh"]] - rest[roles["r_thigh"]]
    left = left - (left @ up) * up
    if np.linalg.norm(left) < 1e-9:
        raise BvhError("the rest pose's thighs do not stand apart: cannot tell left from right")
    left /= np.linalg.norm(left)
    return np.stack([np.cross(left, up), up, -left])


def _hanging(direction: np.ndarray) -> Rotation:
    """The smallest rotation taking a hanging arm (``DOWN``) to ``direction``."""
    d = direction / np.linalg.norm(direction)
    axis = np.cross(DOWN, d)
    angle = np.arctan2(np.linalg.norm(axis), DOWN @ d)
    if np.linalg.norm(axis) < 1e-9:
        return Rotation.identity() if angle < 1.0 else Rotation.from_rotvec(np.pi * np.array([1.0, 0.0, 0.0]))
    return Rotation.from_rotvec(axis / np.linalg.norm(axis) * angle)


def bvh_pose(clip: BvhClip, bone_map: dict[str, str] | None = None) -> HumanPose:
    """The clip as the retargeting's ``HumanPose``; see the module docstring."""
    roles = place_bones(clip.names, clip.parents, bone_map)
    rest = _rest_positions(clip)
    axes = body_axes(rest, roles)
    to_body = Rotation.from_matrix(axes)
    world: list[Rotation] = []
    for j, p in enumerate(clip.parents):
        world.append(clip.local[j] if p < 0 else world[p] * clip.local[j])

    body: dict[str, Rotation] = {}  # each limb's rotation in the body frame, from standing with the arms hanging
    for role, j in roles.items():
        body[role] = to_body * world[j] * to_body.inv()
        if role.endswith("arm"):
            body[role] = body[role] * _hanging(axes @ (_child_position(clip, rest, j) - rest[j]))

    def local(child: str, parent: str) -> np.ndarray:
        return wxyz(body[parent].inv() * body[child])

    rotations = {
        "chest": local("chest", "pelvis"),
        "neck": local("head", "chest"),
        **{f"{s}_hip": local(f"{s}_thigh", "pelvis") for s in "lr"},
        **{f"{s}_ankle": local(f"{s}_foot", f"{s}_shin") for s in "lr"},
        **{f"{s}_shoulder": local(f"{s}_upper_arm", "chest") for s in "lr"},
    }
    knee = {s: swing_pitch(local(f"{s}_shin", f"{s}_thigh"), DOWN) for s in "lr"}
    elbow = {s: swing_pitch(local(f"{s}_forearm", f"{s}_upper_arm"), DOWN) for s in "lr"}
    legs = [
        np.linalg.norm(rest[roles[f"{s}_shin"]] - rest[roles[f"{s}_thigh"]])
        + np.linalg.norm(rest[roles[f"{s}_foot"]] - rest[roles[f"{s}_shin"]])
        for s in "lr"
    ]
    scale = LEG_LENGTH / float(np.mean(legs))
    root = clip.root_position @ axes.T * scale
    times = np.arange(clip.num_frames) * clip.frame_time
    pelvis = wxyz(body["pelvis"])
    return HumanPose(rotations, knee, elbow, root, pelvis, times)
