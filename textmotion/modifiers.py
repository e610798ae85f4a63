"""A draw made to do what the understanding read beyond its kind: joints held at rest ("without
moving your arms"), travel backwards (a kind the model learned backwards, as a walk or a step of
the synthetic library, is drawn so; any other that travels (a run, a jump) is the forward action
played backwards, ``Reading.played_back``, so the grounded pelvis goes back as the feet push
forward; the rule checks judge the travel the words ask, forward, backward or on the spot), an
action of one arm done by both ("wave with both hands": the right arm's draw mirrored onto the left),
and the deepest pose kept to the end ("squat and hold it": the draw cut there and that pose held).

``inpaint`` turns a reading into the sampler's known entries (held joints known at rest, in the
draw's own time order); ``realise`` turns the sampler's raw output into the motion the words ask.
The rule checks of the same modifiers are ``failures``.
"""

from __future__ import annotations

import numpy as np

from .failure import Failure
from .kinds import needed_joints, spec
from .motion import Motion
from .robot import BODY_PARTS, JOINT_INDEX

HELD_TOLERANCE = 0.05  # rad from rest a held joint may stray
# of the furthest a draw's needed joints go from its first pose: its deepest pose is the furthest
# point of the first stretch beyond this share ("squat and hold it"), of the last for a count
DEEPEST = 0.9
# m/s the grounded pelvis travels, at the least, forward or backward as the words say (0.3 m in 4 s);
# on the spot, at most
TRAVEL_SPEED = 0.3 / 4.0
# m a counted travel (steps) goes at the least per repetition, where that asks less than the speed:
# "take one step back" is one step's length, however long the body then stands (the library's
# single steps go 0.14-0.24 m, held 0.6-1.5 s at their end)
STEP_TRAVEL = 0.12
# a distance the words ask ("walk 2 meters") is gone within this share of it, either way: a walk's
# draws vary in pace by about a fifth (eval/results/travel_pace.md)
DISTANCE_TOLERANCE = 0.3
_WAYS = {"forward": "forward", "backward": "backwards"}  # a way of travel, as a failure says it


def _held(reading) -> list[int]:
    return [JOINT_INDEX[j] for j in reading.holds]


def inpaint(
    reading, frames: int, known: np.ndarray | None, known_mask: np.ndarray | None, lead_known_mask: np.ndarray | None
) -> tuple[np.ndarray | None, np.ndarray | None, np.ndarray | None]:
    """The known entries [frames, 14] the sampler keeps for ``reading``: the caller's, in the
    order the draw runs (reversed for a travel played back), with the held joints known at rest."""
    if reading.played_back:
        known, known_mask, lead_known_mask = (
            None if a is None else a[::-1].copy() for a in (known, known_mask, lead_known_mask)
        )
    held = _held(reading)
    if held:
        known = np.zeros((frames, len(JOINT_INDEX)), np.float32) if known is None else known.copy()
        known_mask = np.zeros(known.shape, bool) if known_mask is None else known_mask.copy()
        known[:, held], known_mask[:, held] = 0.0, True
        if lead_known_mask is not None:
            lead_known_mask = lead_known_mask.copy()
            lead_known_mask[:, held] = True
    return known, known_mask, lead_known_mask


def realise(reading, raw: np.ndarray) -> np.ndarray:
    """Raw draws [N, frames, 14] as the words ask: played backwards, mirrored, held at rest."""
    if reading.played_back:
        raw = raw[:, ::-1]
    if reading.kind is not None and spec(reading.kind).mirrored(reading.side):
        raw = raw.copy()
        for left, right in zip(BODY_PARTS["left_arm"], BODY_PARTS["right_arm"], strict=True):
            # shoulder yaw turns each forearm outward for positive angles on either side: a copy mirrors
            raw[..., JOINT_INDEX[left]] = raw[..., JOINT_INDEX[right]]
    if reading.stays:
        raw = np.stack([held_at_deepest(r, reading) for r in raw])
    held = _held(reading)
    if held:
        raw = raw.copy()
        raw[..., held] = 0.0
    return np.ascontiguousarray(raw)


def held_at_deepest(raw: np.ndarray, reading) -> np.ndarray:
    """One draw [frames, 14] cut at its deepest pose, that pose held to its end: where the joints
    its kind needs are furthest from the first pose, in the first stretch of frames beyond
    ``DEEPEST`` of that (the last, for a count of more than one)."""
    joints = [JOINT_INDEX[j] for j in needed_joints(reading.kind, reading.side)]
    away = np.linalg.norm(raw[:, joints] - raw[:1, joints], axis=1)
    deep = away >= DEEPEST * away.max()
    edges = np.flatnonzero(np.diff(np.concatenate([[0], deep.astype(np.int8), [0]])))
    starts, ends = edges[::2], edges[1::2]
    last = (reading.count or 1) > 1
    start, end = (starts[-1], ends[-1]) if last else (starts[0], ends[0])
    at = start + int(np.argmax(away[start:end]))
    out = raw.copy()
    out[at:] = raw[at]
    return out


def as_drawn(motion: Motion, reading) -> Motion:
    """``motion`` in the order the model drew it: a travel played back played forwards again. The
    kind's checks then describe the forward action ("run backwards": a run, played back), where the
    travel is judged on the motion as done (``failures``)."""
    if not reading.played_back:
        return motion
    return Motion(motion.positions[::-1], motion.fps, motion.text, motion.metadata)


def failures(motion: Motion, reading) -> list[Failure]:
    """What ``motion`` fails of the modifiers ``reading`` asks beyond its kind."""
    failed = []
    held = _held(reading)
    if held:
        stray = float(np.abs(motion.positions[:, held]).max())
        if stray > HELD_TOLERANCE:
            failed.append(Failure("words", f"held joints stray {stray:.2f} rad from rest", tuple(reading.holds)))
    steps = travel_steps(reading.kind, reading.count)
    return failed + travel_failures(motion, reading.direction, steps, reading.metres)


def travel_steps(kind: str | None, count: int | None) -> int | None:
    """The repetitions a travel of ``kind`` is asked ``STEP_TRAVEL`` for (``travel_failures``): its
    count, one where none is named; None for a kind that is not counted."""
    return (count or 1) if kind is not None and spec(kind).counted else None


def travel_failures(
    motion: Motion, direction: str | None, steps: int | None = None, metres: float | None = None
) -> list[Failure]:
    """Whether the grounded pelvis of ``motion`` goes the way the words say ("forward",
    "backward", "in_place"; None: any way), at ``TRAVEL_SPEED`` at the least (on the spot: at most),
    or for ``steps`` of a counted travel, ``STEP_TRAVEL`` each where that is less; ``metres``: as
    far as the words ask, within ``DISTANCE_TOLERANCE`` of it."""
    from .grounding import ground

    if direction is None:
        return []
    travel = float(ground(motion).root_position[-1, 0])
    if metres is not None and direction != "in_place":
        gone = travel if direction == "forward" else -travel
        if abs(gone - metres) <= DISTANCE_TOLERANCE * metres:
            return []
        return [Failure("words", f"travels {travel:+.2f} m, not {metres:.2f} m {_WAYS[direction]}")]
    need = TRAVEL_SPEED * motion.duration
    if steps is not None and direction != "in_place":
        need = min(need, STEP_TRAVEL * steps)
    ok = {"forward": travel >= need, "backward": travel <= -need, "in_place": abs(travel) <= need}
    if ok[direction]:
        return []
    asked = f"{need:.2f} m {_WAYS[direction]}" if direction in _WAYS else f"on the spot (within {need:.2f} m)"
    return [Failure("words", f"travels {travel:+.2f} m, not {asked}")]
