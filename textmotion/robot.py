"""The 14-joint humanoid: joint order, limits, sign conventions, URDF and forward kinematics.

This module is the contract every other part of textmotion stands on. Joint order and position
limits are fixed here in Python; the shipped URDF (``assets/humanoid14.urdf``) holds the geometry
and must agree with these constants (tested). Frames: x forward, y to the robot's left, z up.

Sign conventions (all zeros = standing straight, arms at the sides, looking ahead):
  * hip_pitch > 0 swings the thigh forward, knee_pitch > 0 bends the knee,
    ankle_pitch > 0 lifts the toes (dorsiflexion);
  * shoulder_pitch < 0 raises the arm forward and up (-pi/2 horizontal, -2.0 above the head),
    shoulder_yaw (after pitch, about the upper arm's long axis) > 0 turns the forearm outward,
    elbow_pitch > 0 bends the elbow;
  * waist_yaw > 0 turns the torso to the robot's left, neck_pitch > 0 tilts the head down.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

JOINT_NAMES: tuple[str, ...] = (
    "waist_yaw",
    "l_hip_pitch",
    "l_knee_pitch",
    "l_ankle_pitch",
    "r_hip_pitch",
    "r_knee_pitch",
    "r_ankle_pitch",
    "l_shoulder_pitch",
    "l_shoulder_yaw",
    "l_elbow_pitch",
    "r_shoulder_pitch",
    "r_shoulder_yaw",
    "r_elbow_pitch",
    "neck_pitch",
)
NUM_JOINTS = len(JOINT_NAMES)
JOINT_INDEX: dict[str, int] = {name: i for i, name in enumerate(JOINT_NAMES)}
# the body parts words name ("keep your legs", "walk while waving" gives the arms to the wave)
BODY_PARTS: dict[str, list[str]] = {
    "arms": [n for n in JOINT_NAMES if "shoulder" in n or "elbow" in n],
    "left_arm": ["l_shoulder_pitch", "l_shoulder_yaw", "l_elbow_pitch"],
    "right_arm": ["r_shoulder_pitch", "r_shoulder_yaw", "r_elbow_pitch"],
    "legs": [n for n in JOINT_NAMES if "hip" in n or "knee" in n or "ankle" in n],
    "waist": ["waist_yaw"],
    "head": ["neck_pitch"],
}

# (lower, upper) in radians, by joint type; the contract of the foundation issue.
_TYPE_LIMITS = {
    "waist_yaw": (-math.pi / 4, math.pi / 4),
    "hip_pitch": (-0.5, 1.2),
    "knee_pitch": (0.0, 2.0),
    "ankle_pitch": (-0.8, 0.5),
    "shoulder_pitch": (-2.0, 2.0),
    "shoulder_yaw": (-1.5, 1.5),
    "elbow_pitch": (0.0, 2.5),
    "neck_pitch": (-0.8, 0.8),
}
# Velocity (rad/s) and effort (N m) limits, sized for a 49 kg, 1.5 m humanoid with
# harmonic-drive actuators of the class found on research humanoids of that size.
_TYPE_VELOCITY = {
    "waist_yaw": 4.0,
    "hip_pitch": 8.0,
    "knee_pitch": 10.0,
    "ankle_pitch": 8.0,
    "shoulder_pitch": 8.0,
    "shoulder_yaw": 8.0,
    "elbow_pitch": 10.0,
    "neck_pitch": 6.0,
}
_TYPE_EFFORT = {
    "waist_yaw": 80.0,
    "hip_pitch": 150.0,
    "knee_pitch": 150.0,
    "ankle_pitch": 60.0,
    "shoulder_pitch": 40.0,
    "shoulder_yaw": 25.0,
    "elbow_pitch": 25.0,
    "neck_pitch": 15.0,
}


def _joint_type(name: str) -> str:
    return name[2:] if name[:2] in ("l_", "r_") else name


LOWER = np.array([_TYPE_LIMITS[_joint_type(n)][0] for n in JOINT_NAMES], dtype=np.float32)
UPPER = np.array([_TYPE_LIMITS[_joint_type(n)][1] for n in JOINT_NAMES], dtype=np.float32)
VELOCITY_LIMIT = np.array([_TYPE_VELOCITY[_joint_type(n)] for n in JOINT_NAMES], dtype=np.float32)
EFFORT_LIMIT = np.array([_TYPE_EFFORT[_joint_type(n)] for n in JOINT_NAMES], dtype=np.float32)

# Standing height of the pelvis origin with all joints at zero and the soles on the ground.
STANDING_PELVIS_HEIGHT = 0.79
LEG_LENGTH = 0.68  # hip to knee to ankle (the URDF's 0.34 + 0.34): the scale a capture's travel is brought to
# Points of interest, as (link, offset in that link's frame).
POINTS: dict[str, tuple[str, tuple[float, float, float]]] = {
    "pelvis": ("pelvis", (0.0, 0.0, 0.0)),
    "head": ("head", (0.0, 0.0, 0.13)),
    "l_hand": ("l_forearm", (0.0, 0.0, -0.26)),
    "r_hand": ("r_forearm", (0.0, 0.0, -0.26)),
    "l_foot": ("l_foot", (0.04, 0.0, -0.06)),
    "r_foot": ("r_foot", (0.04, 0.0, -0.06)),
}
FOOT_SIZE = (0.22, 0.10)  # sole length (x) and width (y), metres
FOOT_SOLE_CENTER = (0.04, 0.0, -0.06)  # in the foot link frame
# the sole's corners in the foot link frame, counter-clockwise seen from above
SOLE_CORNERS = np.array(
    [[sx * FOOT_SIZE[0] / 2, sy * FOOT_SIZE[1] / 2, 0.0] for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
) + np.array(FOOT_SOLE_CENTER)


def urdf_path() -> Path:
    """Path of the shipped URDF (a real file inside the installed package)."""
    return Path(str(resources.files("textmotion") / "assets" / "humanoid14.urdf"))


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    parent: str
    child: str
    origin: np.ndarray  # xyz of the child frame in the parent frame (the URDF uses no rpy)
    axis: np.ndarray
    lower: float
    upper: float
    effort: float
    velocity: float


@dataclass(frozen=True)
class UrdfLink:
    name: str
    mass: float
    com: np.ndarray  # inertial origin in the link frame
    inertia: np.ndarray  # (ixx, iyy, izz)
    geometry: tuple[str, tuple[float, ...], np.ndarray]  # (kind, dims, origin) of the visual shape


@dataclass(frozen=True)
class RobotModel:
    """The URDF parsed into what forward kinematics needs. Links are in topological order."""

    links: tuple[UrdfLink, ...]
    joints: tuple[UrdfJoint, ...]  # in URDF order; joints[i].child == links[i + 1].name

    def link_index(self, name: str) -> int:
        return [link.name for link in self.links].index(name)

    @property
    def total_mass(self) -> float:
        return float(sum(link.mass for link in self.links))


def _vec(text: str | None) -> np.ndarray:
    return np.array([float(v) for v in (text or "0 0 0").split()], dtype=np.float64)


def _child(el: ET.Element, path: str) -> ET.Element:
    found = el.find(path)
    if found is None:
        raise ValueError(f"URDF {el.tag} {el.get('name')!r} has no <{path}>")
    return found


def _attr(el: ET.Element, key: str) -> str:
    value = el.get(key)
    if value is None:
        raise ValueError(f"URDF <{el.tag}> lacks its {key!r} attribute")
    return value


@lru_cache(maxsize=4)
def load_robot(path: str | None = None) -> RobotModel:
    """Parse the URDF (the shipped one by default) into a :class:`RobotModel`."""
    root = ET.parse(path or urdf_path()).getroot()
    links: dict[str, UrdfLink] = {}
    for el in root.findall("link"):
        inertial = _child(el, "inertial")
        geom = _child(el, "visual/geometry")[0]
        dims = tuple(float(v) for k in ("size", "radius", "length") if k in geom.attrib for v in geom.attrib[k].split())
        inertia = _child(inertial, "inertia").attrib
        name = _attr(el, "name")
        links[name] = UrdfLink(
            name=name,
            mass=float(_attr(_child(inertial, "mass"), "value")),
            com=_vec(_child(inertial, "origin").get("xyz")),
            inertia=np.array([float(inertia[k]) for k in ("ixx", "iyy", "izz")]),
            geometry=(geom.tag, dims, _vec(_child(el, "visual/origin").get("xyz"))),
        )
    joints = []
    for el in root.findall("joint"):
        limit = _child(el, "limit").attrib
        joints.append(
            UrdfJoint(
                name=_attr(el, "name"),
                parent=_attr(_child(el, "parent"), "link"),
                child=_attr(_child(el, "child"), "link"),
                origin=_vec(_child(el, "origin").get("xyz")),
                axis=_vec(_child(el, "axis").get("xyz")),
                lower=float(limit["lower"]),
                upper=float(limit["upper"]),
                effort=float(limit["effort"]),
                velocity=float(limit["velocity"]),
            )
        )
    children = {j.child for j in joints}
    (base,) = [name for name in links if name not in children]
    return RobotModel(links=(links[base], *tuple(links[j.child] for j in joints)), joints=tuple(joints))


@lru_cache(maxsize=64)
def _rodrigues_terms(axis: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(I, K, K @ K) of Rodrigues' formula for a unit axis: built once per axis, because the
    tracking environments take the forward kinematics of one frame at every control step."""
    x, y, z = axis
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]], dtype=np.float64)
    return np.eye(3), k, k @ k


def _axis_angle(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices [..., 3, 3] about a fixed unit axis (Rodrigues), vectorised over angles."""
    eye, k, kk = _rodrigues_terms((float(axis[0]), float(axis[1]), float(axis[2])))
    s, c = np.sin(angle)[..., None, None], np.cos(angle)[..., None, None]
    return eye + s * k + (1 - c) * kk


def link_transforms(
    positions: np.ndarray,
    root_position: np.ndarray | None = None,
    root_rotation: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """World rotation [T, L, 3, 3] and position [T, L, 3] of every link frame, for joint angles [T, 14].

    The root (pelvis) stands at ``root_position`` (default: standing height above the origin)
    with rotation ``root_rotation`` ([3, 3] or [T, 3, 3], default identity).
    """
    q = np.asarray(positions, dtype=np.float64)
    if q.ndim == 1:
        q = q[None]
    robot = load_robot()
    n = q.shape[0]
    rot = np.empty((n, len(robot.links), 3, 3))
    pos = np.empty((n, len(robot.links), 3))
    rot[:, 0] = np.eye(3) if root_rotation is None else root_rotation
    pos[:, 0] = (0.0, 0.0, STANDING_PELVIS_HEIGHT) if root_position is None else root_position
    index = {link.name: i for i, link in enumerate(robot.links)}
    for _j, joint in enumerate(robot.joints):
        p, c = index[joint.parent], index[joint.child]
        angle = q[:, JOINT_INDEX[joint.name]]
        pos[:, c] = pos[:, p] + rot[:, p] @ joint.origin
        rot[:, c] = rot[:, p] @ _axis_angle(joint.axis, angle)
    return rot, pos


def forward_kinematics(
    positions: np.ndarray,
    root_position: np.ndarray | None = None,
    root_rotation: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """World positions [T, 3] of pelvis, head, hands, feet (sole centres) and the centre of mass."""
    robot = load_robot()
    rot, pos = link_transforms(positions, root_position, root_rotation)
    out = {}
    for point, (link, offset) in POINTS.items():
        i = robot.link_index(link)
        out[point] = pos[:, i] + rot[:, i] @ np.asarray(offset)
    masses = np.array([link.mass for link in robot.links])
    coms = pos + np.einsum("tlij,lj->tli", rot, np.stack([link.com for link in robot.links]))
    out["com"] = (coms * masses[None, :, None]).sum(1) / masses.sum()
    return out


def sole_corners(
    positions: np.ndarray, root_position: np.ndarray | None = None, root_rotation: np.ndarray | None = None
) -> np.ndarray:
    """World positions [T, 2, 4, 3] of the sole corners of (left, right) foot, the pelvis at
    ``root_position`` / ``root_rotation`` (default: standing height, upright)."""
    robot = load_robot()
    rot, pos = link_transforms(positions, root_position, root_rotation)
    feet = [robot.link_index(f) for f in ("l_foot", "r_foot")]
    return np.stack([pos[:, i, None] + np.einsum("tij,cj->tci", rot[:, i], SOLE_CORNERS) for i in feet], axis=1)
