"""Key poses that stand over the feet: the ankle pitches (and trunk lean) that balance a pose.

A program names what a key pose means (hips, knees, arms, head); ``over_feet`` adds what keeps it
standing: both soles flat on the floor with the pelvis tipped forward as far as it takes to bring
the centre of mass over the middle of the feet, fore and aft. That is the strategy people use: a
bow pushes the hips back behind the ankles, a squat leans the trunk in over the knees. The pelvis
pitch the grounding derives (``grounding.ground``) is exactly this lean: with the sole flat on the
floor, ``ankle = knee - hip + lean``. Where the ankles' range cannot lean far enough (a deep
squat), the hips may fold further, by at most ``fold`` rad, which tips the trunk alone.

The standing rest pose is balanced the same way (a lean of about 0.05 rad: this robot's ankle
sits behind the middle of its sole), so that standing motions have the whole foot's length to
spare both ways. The search is a grid over lean and fold, evaluated in one batch of the forward
kinematics.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..robot import JOINT_INDEX, LOWER, UPPER, forward_kinematics, sole_corners

if TYPE_CHECKING:
    from .timeline import Timeline

LEAN_STEP, FOLD_STEP = 0.02, 0.02  # rad: the search grid
MAX_LEAN = 1.2  # rad: the most the pelvis tips forward (a deep bow)
FOLD_COST = 0.05  # m of centre-of-mass error one radian of extra hip fold is worth: ankles first
_LEG_JOINTS = ("hip_pitch", "knee_pitch", "ankle_pitch")
_LEGS = [[JOINT_INDEX[f"{s}_{j}_pitch"] for j in ("hip", "knee", "ankle")] for s in ("l", "r")]


def flat_ankle(hip, knee, lean):
    """The ankle pitch that puts a sole flat on the floor under a pelvis tipped forward by
    ``lean`` (floats or arrays alike): the sole's pitch is the knee's less the hip's and the ankle's."""
    return knee - hip + lean


def balance_pose(pose: np.ndarray, fold: float = 0.0) -> np.ndarray:
    """``pose`` [14] with the ankles (and hips, by at most ``fold``) changed so that it stands on two
    flat soles with its centre of mass over their middle (see the module docstring)."""
    lean, extra = np.meshgrid(np.arange(0.0, MAX_LEAN + 1e-9, LEAN_STEP), np.arange(0.0, fold + 1e-9, FOLD_STEP))
    lean, extra = lean.ravel(), extra.ravel()
    q = np.repeat(np.asarray(pose, dtype=np.float64)[None], len(lean), axis=0)
    for hip, knee, ankle in _LEGS:
        q[:, hip] += extra
        q[:, ankle] = flat_ankle(q[:, hip], q[:, knee], lean)
    c, s = np.cos(lean), np.sin(lean)
    rot = np.zeros((len(lean), 3, 3))
    rot[:, 0, 0], rot[:, 0, 2], rot[:, 1, 1], rot[:, 2, 0], rot[:, 2, 2] = c, s, 1.0, -s, c
    zero = np.zeros((len(lean), 3))
    middle = sole_corners(q, zero, rot)[..., 0].mean((1, 2))
    error = np.abs(forward_kinematics(q, zero, rot)["com"][:, 0] - middle)
    joints = [j for leg in _LEGS for j in leg]
    within = ((q[:, joints] >= LOWER[joints] + 1e-3) & (q[:, joints] <= UPPER[joints] - 1e-3)).all(1)
    if not within.any():  # no flat-footed lean fits the ankles' range: the sole flat on an upright pelvis
        out = np.array(pose, dtype=np.float64)
        for hip, knee, ankle in _LEGS:
            out[ankle] = np.clip(flat_ankle(out[hip], out[knee], 0.0), LOWER[ankle], UPPER[ankle])
        return out
    return q[np.argmin(np.where(within, error + FOLD_COST * extra, np.inf))]


def over_feet(tl: Timeline, fold: float = 0.0, **angles: float) -> dict[str, float]:
    """``angles`` for ``tl.move`` with the legs' pitches that balance the key pose they make with
    the joints ``tl`` last keyed."""
    pose = np.array([tl.value(name) for name in JOINT_INDEX])
    for name, angle in angles.items():
        pose[JOINT_INDEX[name]] = angle
    balanced = balance_pose(pose, fold)
    legs = {name: float(balanced[JOINT_INDEX[name]]) for name in JOINT_INDEX if name.endswith(_LEG_JOINTS)}
    return {**angles, **legs}
