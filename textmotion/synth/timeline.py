"""Key poses on a timeline, rendered by minimum-jerk (quintic) interpolation.

Each joint has its own list of keys (time, angle); between two keys the joint follows the
minimum-jerk profile 10s^3 - 15s^4 + 6s^5 (zero velocity and acceleration at each key), and after
its last key it holds. Programs place keys where a joint is at an extreme, which is exactly where
a human joint's velocity is zero, so oscillations look natural rather than stop-and-go.
"""

from __future__ import annotations

import numpy as np

from ..robot import JOINT_INDEX, JOINT_NAMES, LOWER, NUM_JOINTS, UPPER, VELOCITY_LIMIT
from .posture import balance_pose

# Peak speed of a minimum-jerk move of size d over time T is 1.875 d / T.
_MIN_JERK_PEAK = 1.875
# Moves are kept this far inside the velocity limits, so synthetic data never needs projection.
_VELOCITY_MARGIN = 0.9


class Timeline:
    """Build a motion from key poses. ``rest`` is the pose every joint starts from.

    With ``within_limits`` (the synthetic library), keys are clipped into the position limits and
    moves slowed to the velocity limits; without it (action scripts) keys go exactly where asked
    and the joint-limit projection deals with the result, so it can report what it changed.
    """

    def __init__(self, rest: np.ndarray, within_limits: bool = True):
        self.within_limits = within_limits
        self.rest = np.asarray(rest, dtype=np.float64)
        if within_limits:
            self.rest = np.clip(self.rest, LOWER, UPPER)
        self.keys: list[list[tuple[float, float]]] = [[(0.0, float(v))] for v in self.rest]
        self.t = 0.0  # the cursor used by move() and hold()

    def value(self, joint: str) -> float:
        """The last keyed angle of a joint."""
        return self.keys[JOINT_INDEX[joint]][-1][1]

    def start_at(self, **angles: float) -> None:
        """Replace the starting angles of some joints (a motion that begins away from rest)."""
        for name, angle in angles.items():
            i = JOINT_INDEX[name]
            self.keys[i] = [(0.0, float(np.clip(angle, LOWER[i] + 1e-3, UPPER[i] - 1e-3)))]

    def key(self, t: float, **angles: float) -> None:
        """Place keys at absolute time ``t``. Within limits, a move too fast for a joint's velocity
        limit is slowed down by pushing its key later (the key poses matter more than exact timing)."""
        for name, angle in angles.items():
            i = JOINT_INDEX[name]
            t_prev, a_prev = self.keys[i][-1]
            angle = float(angle)
            if self.within_limits:
                angle = float(np.clip(angle, LOWER[i] + 1e-3, UPPER[i] - 1e-3))
                t = max(t, t_prev + _MIN_JERK_PEAK * abs(angle - a_prev) / (VELOCITY_LIMIT[i] * _VELOCITY_MARGIN))
            self.keys[i].append((max(t, t_prev + 1e-3), angle))
            self.t = max(self.t, self.keys[i][-1][0])

    def move(self, duration: float, at: float | None = None, **angles: float) -> None:
        """Move the named joints from their last keys to ``angles`` over ``duration`` seconds,
        starting at the cursor (or at absolute time ``at``, to overlap moves)."""
        start = self.t if at is None else at
        for name in angles:  # joints that were idle start moving at the cursor, not at their last key
            i = JOINT_INDEX[name]
            if self.keys[i][-1][0] < start:
                self.keys[i].append((start, self.keys[i][-1][1]))
        self.key(start + duration, **angles)
        self.t = max(self.t, start + duration)

    def hold(self, duration: float) -> None:
        self.t += duration

    def render(self, fps: float, duration: float | None = None) -> np.ndarray:
        """Joint angles [T, 14] (float32) at ``fps`` up to ``duration`` (default: the cursor)."""
        duration = self.t if duration is None else duration
        n = max(2, round(duration * fps))
        times = np.arange(n) / fps
        out = np.empty((n, NUM_JOINTS), dtype=np.float64)
        for j in range(NUM_JOINTS):
            kt = np.array([k[0] for k in self.keys[j]])
            kv = np.array([k[1] for k in self.keys[j]])
            seg = np.clip(np.searchsorted(kt, times, side="right") - 1, 0, len(kt) - 1)
            nxt = np.minimum(seg + 1, len(kt) - 1)
            span = np.where(nxt > seg, kt[nxt] - kt[seg], 1.0)
            s = np.clip((times - kt[seg]) / span, 0.0, 1.0)
            s = np.where(nxt > seg, s, 0.0)
            out[:, j] = kv[seg] + (kv[nxt] - kv[seg]) * (10 * s**3 - 15 * s**4 + 6 * s**5)
        return out.astype(np.float32)


def rest_pose(rng: np.random.Generator, jitter: float = 0.04) -> np.ndarray:
    """A relaxed standing pose: zeros plus small random offsets, elbows and knees slightly bent,
    the feet flat on the ground and the body over their middle (``posture.balance_pose``)."""
    pose = rng.uniform(-jitter, jitter, NUM_JOINTS)
    for name in ("l_knee_pitch", "r_knee_pitch", "l_elbow_pitch", "r_elbow_pitch"):
        pose[JOINT_INDEX[name]] = abs(pose[JOINT_INDEX[name]]) + 0.05
    return balance_pose(np.clip(pose, LOWER, UPPER))


__all__ = ["JOINT_NAMES", "Timeline", "rest_pose"]
