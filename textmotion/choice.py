"""Judging a sampled motion by what the words asked, to choose among candidates.

A motion is judged by the rule checks of the kind the understanding read (``semantics``: side
and count included; each track of "walk while waving" on the joints it drives). ``generate``
keeps a first draw that passes; otherwise it draws more candidates in one batch and keeps the
first that passes, or the one failing the fewest conditions, whose failures then travel in the
motion's metadata, so a caller can tell a checked motion from a best effort.
"""

from __future__ import annotations

from collections.abc import Sequence

from . import modifiers, semantics
from .failure import Failure
from .kinds import KINDS
from .motion import Motion
from .robot import BODY_PARTS, JOINT_NAMES


def failures(
    motion: Motion,
    kind: str,
    side: str | None = None,
    count: int | None = None,
    joints: Sequence[str] | None = None,
    direction: str | None = None,
) -> list[Failure]:
    """The conditions of ``kind`` that ``motion`` fails, with exactly ``count`` repetitions where
    the words name one. Where the words name no side of a sided kind ("wave hello") either side
    will do; ``joints``: only the conditions about the joints a track drives (a walk's "arms swing
    opposite to the legs" belongs to the wave's arm in "walk while waving"); ``direction``: the
    way a travel is drawn ("backward": a step back sets the foot down behind)."""
    driven = set(joints) if joints is not None else None
    sides = [side] if side is not None or KINDS[kind].sides == (None,) else list(KINDS[kind].sides)
    best: list[Failure] | None = None
    for s in sides:
        failed = [
            f for f in semantics.check(motion, kind, s, count, direction) if driven is None or set(f.joints) <= driven
        ]
        # the checks ask for at least ``count``; "clap twice" is two claps, not four
        if (
            count is not None
            and kind in semantics.COUNTERS
            and (found := semantics.count(motion, kind, s, direction)) > count
        ):
            failed.append(Failure("words", f"{found} repetitions, not {count}"))
        if best is None or len(failed) < len(best):
            best = failed
    return best or []


def counted(reading) -> tuple[str, str | None, int] | None:
    """(kind, side, count) of what ``reading`` fixes the repetitions of: its action, or at the
    same time its first counted track ("walk while waving twice": the wave, 2); None where the
    words name no count or the kind has no counter."""
    if reading.kind is None:
        return None
    asked = [(t.kind, t.side, t.count) for t in reading.tracks if t.count is not None and t.kind is not None]
    kind, side, count = asked[0] if asked else (reading.kind, reading.side, reading.count)
    if (reading.tracks and not asked) or count is None or kind not in semantics.COUNTERS:
        return None
    return kind, side, count


def found(motion: Motion, reading) -> int | None:
    """The repetitions ``motion`` shows of what ``reading`` counts (``counted``), on the side
    nearest its count (None where it counts nothing)."""
    if (what := counted(reading)) is None:
        return None
    kind, side, count = what
    motion = modifiers.as_drawn(motion, reading)
    sides = [side] if side is not None else list(KINDS[kind].sides)
    if KINDS[kind].mirrored(side):
        sides = ["right"]  # one arm's action mirrored onto both: the right arm's count is the left's
    # a side that does none is not the one doing them ("punch" with no side: the idle arm's 0 and
    # the punching arm's 2 are equally near 1, and the 0 would retime nothing)
    way = drawn_way(reading) if kind == reading.kind else None
    return min((semantics.count(motion, kind, s, way) for s in sides), key=lambda n: (n == 0, abs(n - count)))


def drawn_way(reading) -> str | None:
    """The way of travel the draw of ``reading`` goes, as its kind's checks read it: a travel
    played back was drawn forward (``modifiers.as_drawn``)."""
    return None if reading.played_back else reading.direction


def verdict(motion: Motion, reading) -> list[Failure]:
    """The conditions ``motion`` fails of what ``reading`` (an ``understanding.Reading``) asks:
    its kind, side and count, or each of its tracks on its joints (prefixed with the track's kind).
    A reading without a kind (a refusal overridden by ``allow_unknown``) has nothing to judge by."""
    if reading.kind is None:
        return []
    done_as_asked, motion = motion, modifiers.as_drawn(motion, reading)
    if reading.tracks:
        return [f.within(t.kind) for t in reading.tracks for f in failures(motion, t.kind, t.side, t.count, t.joints)]
    if KINDS[reading.kind].mirrored(reading.side):
        # one arm's action on both: each arm does it, the conditions about the other arm aside
        done = [
            f
            for side, other in (("left", "right_arm"), ("right", "left_arm"))
            for f in failures(
                motion, reading.kind, side, reading.count, [j for j in JOINT_NAMES if j not in BODY_PARTS[other]]
            )
        ]
    else:
        done = failures(motion, reading.kind, reading.side, reading.count, direction=drawn_way(reading))
    # a hold overrides what the kind would do with those joints ("walk without swinging your arms")
    done = [f for f in done if not (f.joints and set(f.joints) <= set(reading.holds))]
    return done + modifiers.failures(done_as_asked, reading)
