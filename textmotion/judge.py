"""Judging a drawn motion, the one judge for single actions, sequence segments and tracks: first
by the words (``choice.verdict`` on each segment's frames), then balanced where that does not make
it fail more of them, then, where the body stands, by the standing check in physics.

``generate`` keeps the first draw that this judge passes, or the one failing the fewest
conditions (``failure.rank``), and writes its verdict into ``metadata["checks"]``.
"""

from __future__ import annotations

from .choice import verdict
from .failure import Failure, texts
from .motion import Motion

JUDGED = "standing check"  # ``metadata["checks"]["physics"]`` of a motion chosen by physics too


def physics_judge(physics: bool, candidates: int, kinds: list[str | None]) -> str:
    """Whether the draws of an action of ``kinds`` (its tracks') are judged by the standing check
    (``JUDGED``), or why not, as ``metadata["checks"]["physics"]`` says."""
    from .extras import installed
    from .kinds import INFEASIBLE

    if not physics or candidates == 1:
        return "off"
    for kind in kinds:
        if kind in INFEASIBLE:
            return f"not judged: {INFEASIBLE[kind]}"
    if not installed("pybullet"):
        return "not judged: PyBullet is not installed (pip install 'textmotion[sim]')"
    return JUDGED


def failures(motion: Motion, readings: list, action: int | None = None) -> list[Failure]:
    """What ``motion`` fails of what the readings (``understanding.Reading``, one per segment)
    ask: of its one action (on its first ``action`` frames where the rest holds the last pose:
    "hold your arms up" is not asked of the stillness after three claps), or of each segment on
    that segment's frames."""
    if "segments" not in motion.metadata:
        return verdict(motion if action is None else Motion(motion.positions[:action], motion.fps), readings[0])
    return [
        f.within(f"segment {i + 1}")
        for i, (seg, r) in enumerate(zip(motion.metadata["segments"], readings, strict=True))
        for f in verdict(Motion(motion.positions[seg["start_frame"] : seg["end_frame"]], motion.fps, r.text), r)
    ]


def balanced(
    motion: Motion, readings: list, failed: list[Failure], action: int | None = None
) -> tuple[Motion, list[Failure]]:
    """``balance.balance`` applied where it does not make the motion fail more of what the words
    ask (``failures``); its report goes into ``metadata["balance"]`` either way."""
    from .balance import balance

    after_balance, report = balance(motion)
    if report.frames_changed:
        after = failures(after_balance, readings, action)
        if len(after) <= len(failed):
            after_balance.metadata = {**motion.metadata, "balance": report.to_dict()}
            return after_balance, after
        report.skipped = f"not applied: it would change what the motion means ({'; '.join(texts(after[:2]))})"
    motion.metadata["balance"] = report.to_dict()
    return motion, failed


def judge(
    motion: Motion, readings: list, action: int | None, balance: bool, standing: bool
) -> tuple[Motion, list[Failure]]:
    """``motion`` judged by its words, then (passing them) balanced where ``balance`` and replayed
    standing where ``standing``: the motion kept and what it fails."""
    failed = failures(motion, readings, action)
    if not failed:
        if balance:
            motion, failed = balanced(motion, readings, failed, action)
        if standing and not failed:
            from .sim.standing import standing_failures

            failed = standing_failures(motion)
    return motion, failed
