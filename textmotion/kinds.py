"""What each kind of action is, in one place: its name, the sides and counts its words may name,
its tempos and sizes, the body part it needs and the one it also moves, and whether this body
can do it in physics (and why not).

Every layer reads kinds from here: the synthetic library (``synth``: a program and caption
templates per kind), the understanding (``understanding``: which joints a track drives), the rule
checks (``semantics``: a check per kind, a counter per countable kind) and the physics checks
(``sim.standing``). ``tests/test_kinds.py`` proves the registry complete: every kind here has its
program, templates and check, a counter exactly where it has counts, and nothing else has a kind
the registry lacks. Adding a kind is an entry here, a program in ``synth``, its templates in
``synth/phrasings.py`` and its check in ``semantics``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from .robot import BODY_PARTS, JOINT_NAMES

# The body part a kind needs: "arm" is one arm, the side's (both arms for side "both"); "body" is
# every joint (a dance, standing idle, touching the toes)
Part = Literal["arm", "arms", "legs", "head", "waist", "body"]

REPS = (1, 2, 3, 4, 5)  # the counts a caption may name for a kind that repeats
ARM_SIDES = ("left", "right")
# m/s the shipped model's walks travel, by tempo, and backwards with none named: medians of its
# kept draws (eval/travel_pace.py, eval/results/travel_pace.md)
WALK_PACE: dict[str | None, float] = {None: 0.24, "slow": 0.12, "fast": 0.25, "backward": 0.28}

# why a kind's draws cannot pass the free-floating standing replay (``sim.standing``)
ONE_FOOT = "a one-foot phase: the weight must move sideways over the foot, and there is no hip roll"
ON_TOES = "on the toes the rigid sole's support is a line"


@dataclass(frozen=True)
class KindSpec:
    """One kind of action."""

    name: str
    part: Part  # the body part it cannot do without (``needed_joints``)
    sides: tuple[str | None, ...] = (None,)  # the sides its words may name; (None,): it has none
    counts: tuple[int, ...] = ()  # the counts a caption may name; empty where counting makes no sense
    default_count: tuple[int, int] = (1, 1)  # repetitions (inclusive range) when the words name none
    speeds: tuple[str, ...] = ("slow", "fast")  # the tempo words its captions may carry
    sizes: dict[str, list[str]] = field(default_factory=dict)  # size ("small", "big") -> phrases
    unnamed_side: str | None = None  # the side words that name none mean ("salute": right); None: any
    also: str | None = None  # a ``BODY_PARTS`` part it moves besides what it needs (a walk swings the arms)
    infeasible: str | None = None  # why the standing replay fails every draw of it; None where one can pass
    # it goes somewhere, so the words may say which way ("walk backwards"); a march is on the spot by
    # its program (its grounded pelvis drifts as the high knees come down, which is no travel)
    travels: bool = False
    # m/s its draws travel at, by tempo (None: none named; "backward": backwards, none named), where
    # a distance the words ask ("walk 2 meters") is done as the seconds it takes at that pace; empty:
    # no distance is read of it
    pace: dict[str | None, float] = field(default_factory=dict)
    # the kind it is where the words name one side of a kind done to both ("twist to the right": a turn)
    one_side: str | None = None
    # its side is the leg it stands on, so a leg the words lift is the other ("lift your left knee":
    # a balance on the right leg)
    stands_on_side: bool = False
    seated: Literal["starts", "ends"] | None = None  # its draws start seated (a stand-up) or end so (a sit)
    # its arm goes up first (a wave, a salute): "raise your left hand and wave" is this gesture of
    # the raised arm, not a raise beside a wave of the other
    lifts_arm: bool = False
    # its deepest pose may be kept to the end ("squat and hold it", "bow and stay there"): the draw is
    # cut where its needed joints are furthest from the first pose and that pose held (``modifiers``)
    holds_deepest: bool = False

    def mirrored(self, side: str | None) -> bool:
        """Whether ``side`` is "both" for an action of one arm: the right arm's draw mirrored onto
        the left (``modifiers``), each arm judged by the kind's checks (``choice``)."""
        return side == "both" and "both" not in self.sides

    @property
    def counted(self) -> bool:
        """Whether its words may name how many times (it then has a counter in ``semantics``)."""
        return bool(self.counts)


KINDS: dict[str, KindSpec] = {
    k.name: k
    for k in (
        KindSpec(
            "wave",
            "arm",
            sides=ARM_SIDES,
            counts=REPS,
            default_count=(2, 4),
            sizes={"small": ["slightly", "a little"], "big": ["big", "enthusiastically"]},
            lifts_arm=True,
        ),
        KindSpec(
            "raise", "arm", sides=("left", "right", "both"), sizes={"big": ["as high as you can", "all the way up"]}
        ),
        KindSpec("lower", "arm", sides=("left", "right", "both")),
        KindSpec("point", "arm", sides=ARM_SIDES, lifts_arm=True),
        KindSpec("reach_up", "arms", sizes={"big": ["on your toes", "as high as you can"]}),
        KindSpec("clap", "arms", counts=REPS, default_count=(3, 5), sizes={"big": ["loudly", "enthusiastically"]}),
        KindSpec("punch", "arm", sides=ARM_SIDES, counts=REPS, default_count=(1, 2), speeds=("fast",)),
        KindSpec(
            "swing_arms",
            "arms",
            counts=(2, 3, 4),
            default_count=(2, 4),
            sizes={"small": ["slightly", "gently"], "big": ["big", "as far as you can"]},
        ),
        KindSpec(
            "walk",
            "legs",
            default_count=(2, 4),
            sizes={"small": ["with small steps"], "big": ["with long strides"]},
            also="arms",
            travels=True,
            pace=WALK_PACE,
        ),
        KindSpec("march", "legs", default_count=(3, 4), also="arms"),
        KindSpec(
            "squat",
            "legs",
            counts=REPS,
            default_count=(1, 2),
            sizes={"big": ["deep", "as low as you can"]},
            also="arms",
            holds_deepest=True,
        ),
        KindSpec(
            "kick",
            "legs",
            sides=ARM_SIDES,
            counts=REPS,
            speeds=("fast",),
            sizes={"big": ["high", "as high as you can"]},
            infeasible=ONE_FOOT,
        ),
        KindSpec("step", "legs", sides=ARM_SIDES, counts=REPS, infeasible=ONE_FOOT, travels=True),
        KindSpec("balance", "legs", sides=ARM_SIDES, also="arms", infeasible=ONE_FOOT, stands_on_side=True),
        KindSpec("jump", "legs", counts=REPS, also="arms", infeasible=ON_TOES, travels=True),
        KindSpec(
            "nod",
            "head",
            counts=REPS,
            default_count=(2, 3),
            sizes={"small": ["slightly", "a little"], "big": ["deeply", "firmly"]},
        ),
        KindSpec("look", "head", sides=("up", "down"), sizes={"big": ["as far as you can"]}),
        KindSpec("turn", "waist", sides=ARM_SIDES, sizes={"big": ["as far as you can"]}),
        KindSpec(
            "twist",
            "waist",
            counts=(2, 3),
            default_count=(2, 3),
            one_side="turn",
            sizes={"small": ["slightly", "gently"], "big": ["as far as you can"]},
        ),
        KindSpec("bow", "legs", counts=REPS, sizes={"big": ["deeply", "low"]}, also="head", holds_deepest=True),
        KindSpec("idle", "body", speeds=()),
        KindSpec("dance", "body", default_count=(2, 3)),
        KindSpec(
            "run",
            "legs",
            default_count=(6, 9),
            speeds=("fast",),
            sizes={"small": ["lightly"], "big": ["with high knees", "hard"]},
            also="arms",
            travels=True,
        ),
        KindSpec("sit_down", "legs", speeds=("slow",), also="arms", seated="ends"),
        KindSpec("stand_up", "legs", speeds=("slow",), also="arms", seated="starts"),
        KindSpec("lunge", "legs", sides=ARM_SIDES, sizes={"big": ["deep", "as low as you can"]}, infeasible=ONE_FOOT),
        KindSpec(
            "stomp",
            "legs",
            sides=ARM_SIDES,
            counts=REPS,
            default_count=(1, 3),
            speeds=("slow",),
            sizes={"big": ["hard", "loudly"]},
            infeasible=ONE_FOOT,
        ),
        KindSpec(
            "tap_foot",
            "legs",
            sides=ARM_SIDES,
            counts=REPS,
            default_count=(3, 5),
            sizes={"small": ["lightly", "softly"]},
            infeasible=ONE_FOOT,
        ),
        KindSpec("tiptoe", "legs", sizes={"big": ["as high as you can", "up high"]}, infeasible=ON_TOES),
        KindSpec("touch_toes", "body", counts=(1, 2, 3), sizes={"big": ["all the way down"]}, holds_deepest=True),
        KindSpec("bounce", "legs", counts=(3, 4, 5), default_count=(3, 6), sizes={"small": ["gently", "lightly"]}),
        KindSpec("salute", "arm", sides=ARM_SIDES, speeds=("fast",), unnamed_side="right", lifts_arm=True),
        KindSpec("scratch_head", "arm", sides=ARM_SIDES),
        KindSpec("cross_arms", "arms"),
        KindSpec(
            "throw",
            "arm",
            sides=ARM_SIDES,
            counts=REPS,
            default_count=(1, 2),
            speeds=("slow",),
            sizes={"big": ["hard", "as far as you can"]},
        ),
        KindSpec("drink", "arm", sides=ARM_SIDES),
        KindSpec("box", "arms", counts=(2, 3, 4), default_count=(3, 4), speeds=("fast",)),
        KindSpec("swim", "arms", default_count=(2, 4), speeds=("slow",)),
        KindSpec(
            "row",
            "arms",
            counts=(2, 3, 4),
            default_count=(2, 4),
            sizes={"big": ["hard", "with long strokes"]},
            also="legs",
        ),
        KindSpec("bicep_curl", "arm", sides=("left", "right", "both"), counts=REPS, default_count=(2, 4)),
        KindSpec("push", "arms", counts=REPS, default_count=(1, 2), speeds=("slow",)),
        KindSpec("beckon", "arm", sides=ARM_SIDES, counts=(2, 3, 4), default_count=(2, 4), lifts_arm=True),
        KindSpec("hug", "arms"),
    )
}


def spec(name: str) -> KindSpec:
    """The kind called ``name``; a ``KeyError`` naming the known kinds for any other."""
    if name not in KINDS:
        raise KeyError(f"unknown kind {name!r}; known: {', '.join(sorted(KINDS))}")
    return KINDS[name]


def needed_joints(kind: str, side: str | None) -> list[str]:
    """The joints an action of ``kind`` (on ``side``) cannot do without."""
    part = spec(kind).part
    if part == "arm":
        return BODY_PARTS["arms" if side == "both" else "left_arm" if side == "left" else "right_arm"]
    if part == "body":
        return BODY_PARTS["arms"] + BODY_PARTS["legs"] + BODY_PARTS["head"] + BODY_PARTS["waist"]
    return BODY_PARTS[part]


def moved_joints(kind: str, side: str | None) -> list[str]:
    """The joints an action of ``kind`` moves: those it needs and those it also moves (a walk
    swings the arms, a row leans the hips), in ``JOINT_NAMES`` order."""
    also = spec(kind).also
    moved = set(needed_joints(kind, side)) | set(BODY_PARTS[also] if also else [])
    return [j for j in JOINT_NAMES if j in moved]


INFEASIBLE: dict[str, str] = {k.name: k.infeasible for k in KINDS.values() if k.infeasible}
"""The kinds this body cannot do in the standing replay, each with the reason."""

BOTH_WAYS: dict[str, str] = {k.one_side: k.name for k in KINDS.values() if k.one_side}
"""The kind done both ways of each one-sided kind (``KindSpec.one_side``): "turn" -> "twist"."""
