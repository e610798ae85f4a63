"""Actions at the same time ("walk while waving"): a segment's tracks and the joints each drives.

``split_tracks`` cuts a segment at "while", "whilst", "as you", "at the same time as" and
"... and ... at the same time", and takes the arms held up or crossed as the legs act ("jump
with your arms raised", "squat with your arms crossed") as a raise of both or a crossing of the
arms at the same time; ``assign_joints`` gives every joint to one track: each track's
kind needs some joints (a wave its arm, a walk its legs, a nod the neck) and may also move
others (a walk swings the arms); needed joints go to their track, and two tracks needing the
same joint is a ``TrackConflict``; the joints no track needs follow the first track that moves
them, the rest the first track.
"""

from __future__ import annotations

import re

from .. import words
from ..errors import TextMotionError
from ..kinds import needed_joints, spec
from ..robot import BODY_PARTS
from .segments import forbids_only
from .wording import gerund_verb, imperative

# "as you" joins actions ("nod as you walk") but not in "as fast as you can"
_WHILE = re.compile(
    r"\s*,?\s*\b(?:while|whilst|as you(?! can\b| could\b| like\b)(?: are)?|at the same time as|meanwhile|"
    r"simultaneously with)\b\s*",
    re.I,
)
_SAME_TIME = re.compile(r"\s*,?\s*\b(?:at the same time|simultaneously|together|all at once)\s*$", re.I)
_AND = re.compile(r"\s+\band\b\s+", re.I)
# arms held up or crossed as the legs act are an action of the arms at the same time ("walk with
# your arms raised" was the walk alone, the arms dropped; "squat with your arms crossed" refused)
_ARM_POSES = (
    (
        re.compile(
            r",? with (?:your |the |both |his |her |their )?(?:arms|hands) (?:raised|up|held up|in the air|"
            r"(?:above|over) (?:your|his|her|their) heads?)\b",
            re.I,
        ),
        "raise both arms",
    ),
    (re.compile(r",? with (?:your |the |his |her |their )?arms (?:crossed|folded)\b", re.I), "cross your arms"),
)
_LEGS_ACT = re.compile(
    rf"\b(?:{words.verbs(words.ON_FOOT)}|(?:squat|crouch|bounc|lunge|kick|balanc|tiptoe)\w*)\b", re.I
)


class TrackConflict(TextMotionError):
    pass


def split_tracks(segment: str) -> list[str]:
    """'walk while waving' -> ['walk', 'wave']; 'march and clap at the same time' -> ['march', 'clap']."""
    parts = [p for p in _WHILE.split(segment) if p.strip()]
    if any(forbids_only(p) for p in parts):  # "don't move your arms while you walk": a hold of the walk
        parts = [segment]
    if len(parts) == 1 and _SAME_TIME.search(segment):
        parts = [p for p in _AND.split(_SAME_TIME.sub("", segment)) if p.strip()]
    for pose, action in _ARM_POSES:
        if len(parts) == 1 and (held := pose.search(segment)) and _LEGS_ACT.search(segment[: held.start()]):
            parts = [segment[: held.start()] + segment[held.end() :], action]
    # a gerund after "while" is read as the verb the caption templates use ("waving" -> wave)
    return [imperative(p.strip(" ,."), gerund_verb) for p in parts]


def assign_joints(tracks: list[tuple[str, str, str | None]]) -> list[list[str]]:
    """Joints per track for (text, kind, side) tracks; raises ``TrackConflict`` where two need the same."""
    from ..robot import JOINT_NAMES

    owner: dict[str, int] = {}
    for i, (text, kind, side) in enumerate(tracks):
        for j in needed_joints(kind, side):
            if j in owner:
                raise TrackConflict(
                    f"{tracks[owner[j]][0]!r} and {text!r} both need {j}: this body can do them one "
                    "after the other ('then'), not at the same time"
                )
            owner[j] = i
    for j in JOINT_NAMES:
        if j not in owner:
            movers = [i for i, (_, kind, _) in enumerate(tracks) if j in BODY_PARTS.get(spec(kind).also or "", [])]
            owner[j] = movers[0] if movers else 0
    return [[j for j in JOINT_NAMES if owner[j] == i] for i in range(len(tracks))]
