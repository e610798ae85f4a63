"""What a motion stands on, decided from the motion itself: standing, seated, on one leg, or
walking, from the feet's contacts with the ground once the motion is grounded (``grounding``).

One place decides it, for the validator (which replays standing and seated motions on a floating
base, with a seat where one is needed) and the balance projection (which keeps the centre of
mass over the feet). The words of a prompt never decide it: "wave while you walk" walks, and an
edit that keeps a walk's legs is a walk whatever its text says.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .grounding import Grounded, ground
from .motion import Motion
from .robot import JOINT_INDEX, forward_kinematics, sole_corners

TOUCH_HEIGHT = 0.01  # m: a sole corner this close to the floor bears weight
SINGLE_SHARE = 0.1  # a foot alone on the ground for this share of the clip: a one-leg phase
GAIT_CHANGES = 2  # changes of the single supporting foot (left alone, then right alone, ...) that make a gait
SEATED_HIP, SEATED_KNEE = 1.0, 1.2  # rad: both hips and knees beyond these: sitting, as in sit_down
SEATED_SHARE = 0.15  # seated this share of the clip, from its start or to its end: the motion needs a seat


@dataclass
class Stance:
    """How a motion stands, frame by frame, and what that makes it."""

    kind: str  # "standing", "seated", "one_leg" or "locomotion"
    why: str  # the evidence, in words
    grounded: Grounded
    contact: np.ndarray  # [T, 2] bool: (left, right) foot bears weight
    com: np.ndarray  # [T, 3] centre of mass, world, m
    support_x: np.ndarray  # [T, 2] back and front edge of the support polygon (x, m)
    support_y: np.ndarray  # [T, 2] right and left edge (y, m)
    on_seat: np.ndarray  # [T] bool: seated from the first frame on, or until the last (sit_down, stand_up)

    @property
    def single(self) -> np.ndarray:
        """[T, 2] bool: this foot alone bears weight."""
        return self.contact & ~self.contact[:, ::-1]


def support(corners: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Contacts [T, 2] and the support polygon's x and y extents ([T, 2] each) from world sole
    corners [T, 2, 4, 3]: the corners within ``TOUCH_HEIGHT`` of the floor. The feet are parallel
    and stay flat or tip in pitch only, so the polygon's extents bound it."""
    touching = corners[..., 2] <= TOUCH_HEIGHT  # [T, 2, 4]
    flat = touching.reshape(len(corners), -1)
    pts = corners.reshape(len(corners), -1, 3)
    inf = np.where(flat, 0.0, np.inf)
    x = np.stack([(pts[..., 0] + inf).min(1), (pts[..., 0] - inf).max(1)], axis=1)
    y = np.stack([(pts[..., 1] + inf).min(1), (pts[..., 1] - inf).max(1)], axis=1)
    return np.asarray(touching.any(-1)), x, y


def _run_from_start(flags: np.ndarray) -> np.ndarray:
    """[T] bool: the leading run of True in ``flags``."""
    return np.logical_and.accumulate(flags) if len(flags) else flags


def _changes(single: np.ndarray) -> int:
    """How often the foot that stands alone changes (left alone, then right alone: one change)."""
    alone = [int(np.argmax(s)) for s in single if s.any()]
    return sum(a != b for a, b in itertools.pairwise(alone))


def stance(motion: Motion, grounded: Grounded | None = None) -> Stance:
    """Decide how ``motion`` stands (see the module docstring), with the evidence."""
    g = grounded or ground(motion)
    q = motion.positions.astype(np.float64)
    corners = sole_corners(q, g.root_position, g.root_rotation)
    contact, sx, sy = support(corners)
    com = forward_kinematics(q, g.root_position, g.root_rotation)["com"]
    hips = q[:, [JOINT_INDEX["l_hip_pitch"], JOINT_INDEX["r_hip_pitch"]]]
    knees = q[:, [JOINT_INDEX["l_knee_pitch"], JOINT_INDEX["r_knee_pitch"]]]
    seated = np.asarray((hips >= SEATED_HIP).all(1) & (knees >= SEATED_KNEE).all(1))
    # a squat passes through a seated pose; a body that starts or ends seated sits on something
    on_seat = _run_from_start(seated) | _run_from_start(seated[::-1])[::-1]
    s = Stance("standing", "", g, contact, com, sx, sy, on_seat)
    single = s.single.mean(0)
    changes = _changes(s.single)
    alone = f"left foot alone {100 * single[0]:.0f}% of frames, right alone {100 * single[1]:.0f}%"
    if (single >= SINGLE_SHARE / 2).all() and changes >= GAIT_CHANGES:
        s.kind, s.why = "locomotion", f"the feet take turns bearing the weight ({alone}, {changes} changes)"
    elif on_seat.mean() >= SEATED_SHARE:
        s.kind, s.why = (
            "seated",
            (f"seated {'at the start' if on_seat[0] else 'at the end'} ({100 * on_seat.mean():.0f}% of frames)"),
        )
    elif single.max() >= SINGLE_SHARE:
        s.kind, s.why = "one_leg", f"one foot bears the weight alone ({alone})"
    else:
        s.why = f"both feet on the ground ({alone})"
    return s
