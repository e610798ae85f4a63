"""The floating base a motion implies: where the pelvis must be so that the feet stand on the ground.

A ``Motion`` holds joint angles only. ``ground(motion)`` derives, in the sagittal plane the joints
move in, the pelvis pitch, the height that puts the lowest sole corner on the floor and the
forward position that keeps the supporting foot from sliding: the foot lower in the body frame
supports, and of two feet on the floor the one not swinging against the body. The pelvis pitches
forward as far as it takes to put a supporting foot's heel down: a bow or a toe touch flexes the
hips with the legs straight, and the body tips over the feet rather than the feet lifting their
toes. A sole a little toes-down is pressed flat by the weight on it, the pelvis tipping back, as
the standing replay shows; a foot well on its toes (tiptoe, a push-off) leaves the pelvis
upright. Vectorised over frames with the forward kinematics. Flight is not modelled: some sole
always touches the floor (a jump's push-off rises onto the toes, it does not leave the
ground). ``foot_skating`` is the share of frames in which a foot within 5 cm of the floor slides
faster than 0.5 m/s, the GMD figure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .motion import Motion
from .robot import link_transforms, load_robot, sole_corners

CONTACT_HEIGHT = 0.05  # m: a foot this close to the floor is in contact (for skating)
SKATE_SPEED = 0.5  # m/s: a foot in contact sliding faster than this skates
SUPPORT_BLEND = 0.02  # m: over this height difference support passes from one foot to the other
PLANTED_SPEED = 0.2  # m/s: a foot moving this fast against the body supports half as much
# rad: a sole toes-down by up to the first angle stands flat, the pelvis tipped back; from the
# second, on its toes (tiptoe rises 0.36 rad and more)
PRESSED_FLAT = (0.08, 0.2)


@dataclass
class Grounded:
    """The floating base of a motion, per frame."""

    root_position: np.ndarray  # [T, 3] pelvis origin in the world, m (x forward, z up)
    root_pitch: np.ndarray  # [T] pelvis pitch about y, rad (positive tips the pelvis forward)
    support: np.ndarray  # [T, 2] share of the left and right foot in supporting the body (rows sum to 1)

    @property
    def root_rotation(self) -> np.ndarray:
        """[T, 3, 3] pelvis rotation matrices (pitch about y)."""
        c, s = np.cos(self.root_pitch), np.sin(self.root_pitch)
        r = np.zeros((len(c), 3, 3))
        r[:, 0, 0], r[:, 0, 2], r[:, 1, 1], r[:, 2, 0], r[:, 2, 2] = c, s, 1.0, -s, c
        return r


def ground(motion: Motion) -> Grounded:
    """The pelvis pose per frame that stands ``motion`` on flat ground (see the module docstring)."""
    q = motion.positions.astype(np.float64)
    n = len(q)
    zero = np.zeros((n, 3))
    corners = sole_corners(q, zero)
    low = corners[..., 2].min(-1)  # [T, 2] lowest corner of each sole, body frame
    centre = corners.mean(2)[..., 0]  # [T, 2] sole centres' x, body frame
    speed = np.abs(np.gradient(centre, axis=0)) * motion.fps  # [T, 2] m/s relative to the body
    # a foot supports when it is the lower one (within SUPPORT_BLEND) and is not swinging: of two
    # feet on the floor, the one that moves against the body is the one that would slide
    lowness = np.clip(1.0 - (low - low.min(1, keepdims=True)) / SUPPORT_BLEND, 0.0, 1.0)
    weight = lowness / (1.0 + (speed / PLANTED_SPEED) ** 2) + 1e-9
    support = weight / weight.sum(1, keepdims=True)
    grounded = Grounded(np.zeros((n, 3)), pelvis_pitch(foot_pitch(q), support), support)
    corners = sole_corners(q, zero, grounded.root_rotation)
    height = -corners[..., 2].min(axis=(1, 2))  # the lowest corner on the floor
    centre = corners.mean(2)[..., 0]
    w = (support[1:] + support[:-1]) / 2
    x = np.concatenate([[0.0], -np.cumsum((w * np.diff(centre, axis=0)).sum(1))])
    grounded.root_position = np.stack([x, np.zeros(n), height], axis=1)
    return grounded


def pelvis_pitch(soles: np.ndarray, support: np.ndarray) -> np.ndarray:
    """[T] the pelvis pitch that stands the supporting soles flat, from their pitch against an
    upright pelvis [T, 2] (``foot_pitch``) and their support shares [T, 2]: forward as far as a
    toes-up sole needs; back for a sole a little toes-down, which the body's weight presses flat,
    passing over to standing on the toes (no pitch) between the two angles of ``PRESSED_FLAT``."""
    lo, hi = PRESSED_FLAT
    down = np.maximum(soles, 0.0)
    pressed = down * np.clip((hi - down) / (hi - lo), 0.0, 1.0)
    return (support * (np.maximum(0.0, -soles) - pressed)).sum(1)


def foot_pitch(positions: np.ndarray) -> np.ndarray:
    """[T, 2] pitch of the (left, right) sole against an upright pelvis, rad: positive toes down."""
    robot = load_robot()
    rot, _ = link_transforms(positions)
    feet = rot[:, [robot.link_index("l_foot"), robot.link_index("r_foot")]]
    return np.arctan2(feet[..., 0, 2], feet[..., 2, 2])


def foot_skating(motion: Motion, grounded: Grounded | None = None) -> float:
    """Share of frames in which a foot within ``CONTACT_HEIGHT`` of the floor slides faster than
    ``SKATE_SPEED`` (horizontally)."""
    g = grounded or ground(motion)
    corners = sole_corners(motion.positions.astype(np.float64), g.root_position, g.root_rotation)
    centre = corners.mean(2)  # [T, 2, 3]
    speed = np.linalg.norm(np.diff(centre[..., :2], axis=0), axis=-1) * motion.fps  # [T-1, 2]
    near = corners[..., 2].min(-1)[1:] <= CONTACT_HEIGHT
    return float((near & (speed > SKATE_SPEED)).any(1).mean()) if len(speed) else 0.0
