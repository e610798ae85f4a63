"""Judging a drawn motion, the one judge for single actions, sequence segments and tracks: first
by the words (``choice.verdict`` on each segment's frames), then balanced where that does not make
it fail more of them, then in physics: where the body stands, by the standing check, or, where
the motion is to be executed (``generate(..., execute=True)``), by the tracking policy's execution.

``generate`` keeps the first draw that this judge passes, or the one failing the fewest
conditions (``failure.rank``), and writes its verdict into ``metadata["checks"]``.
"""

from __future__ import annotations

from .choice import verdict
from .failure import Failure, texts
from .motion import Motion

JUDGED = "standing check"  # ``metadata["checks"]["physics"]`` of a motion chosen by physics too
EXECUTED = "executed by the tracker"  # ... of one chosen by the tracker's execution
EXECUTION_FAILED = "execution: "  # how a fall of the tracker reads, among a draw's failures


def physics_judge(physics: bool, candidates: int, kinds: list[str | None], execute: bool = False) -> str:
    """Whether the draws of an action of ``kinds`` (its tracks') are judged by the standing check
    (``JUDGED``) or, to be ``execute``d, by the tracker (``EXECUTED``: it has a balance strategy
    where the standing replay has none, so it judges the kinds that replay cannot pass too), or
    why not, as ``metadata["checks"]["physics"]`` says."""
    from .extras import installed
    from .kinds import INFEASIBLE

    if not physics or candidates == 1:
        return "off"
    if execute:
        return EXECUTED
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
    motion: Motion, readings: list, action: int | None, balance: bool, physics: str
) -> tuple[Motion, list[Failure]]:
    """``motion`` judged by its words, then (passing them) balanced where ``balance`` and judged
    in physics as ``physics`` (``physics_judge``) says: the motion kept and what it fails."""
    failed = failures(motion, readings, action)
    if not failed:
        if balance:
            motion, failed = balanced(motion, readings, failed, action)
        if physics == JUDGED and not failed:
            from .sim.standing import standing_failures

            failed = standing_failures(motion)
        elif physics == EXECUTED and not failed:
            failed = execution_failures(motion)
    return motion, failed


def execution_failures(motion: Motion) -> list[Failure]:
    """The tracker's fall executing ``motion`` (``sim.track_ppo.execute``), if it falls; its
    report goes into ``metadata["execution"]``, which ``generate`` returns for the draw it keeps."""
    from .sim.track_ppo import execute

    run = execute(motion)
    motion.metadata["execution"] = run.to_dict()
    return [Failure("physics", f"{EXECUTION_FAILED}fell at {run.fall_time_s:.2f} s")] if run.fell else []
