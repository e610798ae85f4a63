import json

import numpy as np
import pytest

from textmotion import semantics, words
from textmotion.motion import project
from textmotion.synth import KINDS, names_side, sample_clip, template_pool, write_dataset
from textmotion.synth.phrasings import HELD_OUT, IMPLIED_SIDE

TABLE_KINDS = {
    "wave",
    "raise",
    "point",
    "reach_up",
    "clap",
    "punch",
    "walk",
    "march",
    "squat",
    "kick",
    "step",
    "balance",
    "nod",
    "look",
    "turn",
    "twist",
    "bow",
    "idle",
    "jump",
    "swing_arms",
    "lower",
}
EVERYDAY_KINDS = {
    "run",
    "sit_down",
    "stand_up",
    "lunge",
    "salute",
    "scratch_head",
    "cross_arms",
    "throw",
    "drink",
    "box",
    "swim",
    "row",
    "stomp",
    "tap_foot",
    "tiptoe",
    "touch_toes",
    "bicep_curl",
    "push",
    "beckon",
    "hug",
    "bounce",
}
REPEATING = {
    "nod",
    "clap",
    "wave",
    "squat",
    "jump",
    "kick",
    "punch",
    "stomp",
    "step",
    "bicep_curl",
    "tap_foot",
    "push",
    "throw",
    "bow",
}


def test_all_43_kinds_exist_with_60_distinct_templates():
    assert TABLE_KINDS | EVERYDAY_KINDS | {"dance"} == set(KINDS) and len(KINDS) == 43
    seen: dict[str, str] = {}
    for kind in KINDS.values():
        assert len(kind.templates) >= 60, kind.name
        for t in kind.templates:
            assert seen.setdefault(t, kind.name) == kind.name, f"{t!r} captions {seen[t]} and {kind.name}"


def test_held_out_templates_of_sided_kinds_name_the_side():
    for kind in KINDS.values():
        if kind.spec.sides == (None,):
            continue
        for i in template_pool(kind, "heldout", kind.spec.sides[0]) + template_pool(
            kind, "heldout", kind.spec.sides[-1]
        ):
            t = kind.templates[i]
            assert names_side(t) or (kind.name, t) in IMPLIED_SIDE or words.side(t, kind.spec.sides), (kind.name, t)


@pytest.mark.parametrize("kind", sorted(REPEATING))
def test_repeating_kinds_take_counts_one_to_five(kind):
    assert KINDS[kind].spec.counts == (1, 2, 3, 4, 5)
    for count in (1, 5):
        clip = sample_clip(np.random.default_rng(count), kind=kind, count=count, speed=None)
        way = clip.tags["direction"]
        assert semantics.count(clip.motion, kind, clip.tags["side"], way) == clip.tags["count"]
        assert semantics.check(clip.motion, kind, clip.tags["side"], clip.tags["count"], way) == []


def test_a_salute_without_a_side_is_a_right_salute():
    for seed in range(20):
        clip = sample_clip(np.random.default_rng(seed), kind="salute", side="left")
        assert all("left" in t for t in clip.texts), clip.texts


def test_a_wiggle_on_a_slow_rise_counts_against_its_neighbours():
    t = np.linspace(0, 6, 300)
    rise = np.clip(t / 3, 0, 1) * 1.5  # 1.5 rad over 3 s, then held
    wiggle = 0.1 * np.sin(2 * np.pi * 2 * t) * (t > 4)  # 0.2 peak to peak, only once the rise is over
    x = rise + wiggle
    assert semantics.oscillations(x, 0.15) <= 1  # against the whole clip's range only the rise counts
    assert semantics.local_swings(x, 0.15, fps=50.0) >= 6  # against their neighbours they are there
    assert semantics.local_swings(rise, 0.15, fps=50.0) <= 1


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_every_clip_means_its_kind_and_stays_in_limits(kind):
    for seed in range(40):
        clip = sample_clip(np.random.default_rng(seed), kind=kind)
        count = clip.tags["count"] if clip.tags["count_named"] else None
        assert semantics.check(clip.motion, kind, clip.tags["side"], count, clip.tags["direction"]) == [], (
            seed,
            clip.tags,
        )
        assert 1.0 <= clip.motion.duration <= 10.0
        _, report = project(clip.motion)
        assert report.frames_changed == 0, (seed, report.summary())


@pytest.mark.parametrize("kind", sorted(semantics.COUNTERS))
def test_counts_named_in_the_caption_are_the_counts_in_the_motion(kind):
    for count in KINDS[kind].spec.counts:
        for seed in range(10):
            clip = sample_clip(np.random.default_rng(seed), kind=kind, count=count, speed=None)
            way = clip.tags["direction"]
            assert semantics.count(clip.motion, kind, clip.tags["side"], way) == clip.tags["count"] == count


@pytest.mark.parametrize("kind", sorted(semantics.COUNTERS))
def test_a_named_count_is_part_of_the_check(kind):
    # the judge picks draws by the check: a count the check does not ask for is a count dropped
    for count in KINDS[kind].spec.counts:
        clip = sample_clip(np.random.default_rng(count), kind=kind, count=count, speed=None)
        side, way = clip.tags["side"], clip.tags["direction"]
        assert semantics.check(clip.motion, kind, side, count, way) == []
        assert semantics.check(clip.motion, kind, side, count + 1, way) != []


def test_the_checks_tell_sides_apart():
    for kind in sorted(
        k for k in KINDS if KINDS[k].spec.sides != (None,) and k not in ("raise", "lower", "bicep_curl")
    ):
        for side in KINDS[kind].spec.sides:
            clip = sample_clip(np.random.default_rng(1), kind=kind, side=side)
            other = semantics.opposite_side(kind, side)
            assert semantics.check(clip.motion, kind, other, direction=clip.tags["direction"]), (kind, side)


def test_the_checks_tell_kinds_apart():
    idle = sample_clip(np.random.default_rng(0), kind="idle").motion
    for kind in sorted(set(KINDS) - {"idle", "lower"}):
        side = KINDS[kind].spec.sides[0]
        assert semantics.check(idle, kind, side), kind
    # the pairs that are easy to confuse are kept apart
    for kind, other in [
        ("salute", "scratch_head"),
        ("scratch_head", "salute"),
        ("drink", "salute"),
        ("salute", "drink"),
        ("beckon", "wave"),
        ("wave", "beckon"),
        ("push", "row"),
        ("row", "push"),
        ("bow", "tiptoe"),
    ]:
        for seed in range(10):
            clip = sample_clip(np.random.default_rng(seed), kind=kind)
            side = clip.tags["side"] if clip.tags["side"] in KINDS[other].spec.sides else KINDS[other].spec.sides[0]
            assert semantics.check(clip.motion, other, side), (kind, other, seed)


def test_modifiers_change_motion_and_text_together():
    slow = [
        sample_clip(np.random.default_rng(s), kind="wave", speed="slow", count=2).motion.duration for s in range(10)
    ]
    fast = [
        sample_clip(np.random.default_rng(s), kind="wave", speed="fast", count=2).motion.duration for s in range(10)
    ]
    assert min(slow) > max(fast)
    clip = sample_clip(np.random.default_rng(0), kind="nod", count=3, speed="slow")
    assert all(words.count(t) == 3 for t in clip.texts), clip.texts
    assert all(any(w in t for w in ("slow",)) for t in clip.texts)
    left = sample_clip(np.random.default_rng(0), kind="wave", side="left", split="heldout")
    assert all("left" in t for t in left.texts)


def test_held_out_templates_never_caption_training_clips():
    for kind in KINDS.values():
        n = len(kind.templates)
        for side in kind.spec.sides:
            assert set(template_pool(kind, "train", side)).isdisjoint(range(n - HELD_OUT, n))
            assert template_pool(kind, "heldout", side), (kind.name, side)


def test_dataset_is_deterministic_and_tagged(tmp_path):
    a = write_dataset(tmp_path / "a", 40, seed=3, workers=1, progress=False)
    b = write_dataset(tmp_path / "b", 40, seed=3, workers=2, progress=False)
    assert (a / "manifest.jsonl").read_text() == (b / "manifest.jsonl").read_text()
    lines = [json.loads(line) for line in (a / "manifest.jsonl").read_text().splitlines()]
    assert len(lines) == 40
    for line in lines:
        assert {"kind", "side", "count", "speed", "size", "split"} <= set(line["tags"])
        assert (a / line["file"]).exists() and line["fps"] == 50.0
    assert not list(a.rglob(".*.npz")), "temporary files left behind"


@pytest.mark.parametrize(
    "text, side",
    [
        ("bend your left leg in front into a lunge right now", "left"),
        ("show me how you step toward me leading with your left foot right away", "left"),
        ("all right, wave with your left hand", "left"),
        ("right, now wave with your right hand", "right"),
        ("raise your right arm right here", "right"),
        ("turn to the right", "right"),
    ],
)
def test_right_now_and_all_right_name_no_side(text, side):
    assert words.side(text, ("left", "right")) == side


@pytest.mark.parametrize(
    "text, side",
    [
        ("lower your arms to your sides", "both"),
        ("hands up", "both"),
        ("curl your arms", "both"),
        ("raise your left arm", "left"),
        ("lower the raised arm", None),
    ],
)
def test_plural_arms_name_both_sides(text, side):
    assert words.side(text, ("left", "right", "both")) == side


def test_captions_that_say_arms_caption_clips_of_both_arms_only():
    kind = KINDS["lower"]
    plural = kind.templates.index("bring your arms down")
    assert plural in template_pool(kind, "train", "both")
    assert plural not in template_pool(kind, "train", "left") + template_pool(kind, "train", "right")


def test_five_bows_fit_one_clip():
    for seed in range(5):
        clip = sample_clip(np.random.default_rng(seed), kind="bow", count=5)
        assert clip.tags["count"] == 5 and semantics.count(clip.motion, "bow") == 5


@pytest.mark.parametrize("kind", sorted(k for k in KINDS if KINDS[k].backward_templates))
def test_a_backward_clip_travels_backwards_and_is_captioned_so(kind):
    from textmotion.grounding import ground
    from textmotion.modifiers import travel_failures
    from textmotion.synth import templates

    short = 0
    for seed in range(60):
        clip = sample_clip(np.random.default_rng(seed), kind=kind, direction="backward")
        tags = clip.tags
        count = tags["count"] if tags["count_named"] else None
        assert semantics.check(clip.motion, kind, tags["side"], count, "backward") == [], (seed, tags)
        assert ground(clip.motion).root_position[-1, 0] < -0.1, (seed, tags)  # the pelvis goes back
        short += bool(travel_failures(clip.motion, "backward", tags["count"] if KINDS[kind].spec.counted else None))
        assert all(templates(KINDS[kind], "backward")[i] in KINDS[kind].backward_templates for i in tags["templates"])
        assert not any("forward" in t for t in clip.texts), clip.texts
    assert short <= 1, short


def test_a_backward_step_is_told_from_a_forward_one():
    back = sample_clip(np.random.default_rng(0), kind="step", side="left", direction="backward").motion
    ahead = sample_clip(np.random.default_rng(0), kind="step", side="left").motion
    assert semantics.check(back, "step", "left", direction="backward") == []
    assert semantics.check(back, "step", "left")  # a forward step's hip never swings ahead
    assert semantics.check(ahead, "step", "left", direction="backward")


def test_only_kinds_with_a_backward_program_draw_backwards():
    drawn = {sample_clip(np.random.default_rng(s), kind="walk").tags["direction"] for s in range(40)}
    assert drawn == {None, "backward"}
    with pytest.raises(ValueError, match="travels 'backward'"):
        sample_clip(np.random.default_rng(0), kind="run", direction="backward")


def test_held_out_backward_captions_come_from_held_out_templates():
    from textmotion.synth.phrasings import BACKWARD_HELD_OUT

    walk = KINDS["walk"]
    n = len(walk.backward_templates)
    assert set(template_pool(walk, "heldout", None, "backward")) == set(range(n - BACKWARD_HELD_OUT, n))
    assert set(template_pool(walk, "train", None, "backward")) == set(range(n - BACKWARD_HELD_OUT))


def test_a_counted_travel_asks_a_step_length_for_each_step():
    from textmotion.modifiers import travel_failures

    clips = [sample_clip(np.random.default_rng(s), kind="step", count=1, direction="backward") for s in range(10)]
    assert all(travel_failures(c.motion, "backward", 1) == [] for c in clips)
    # held still after one step, the body's mean speed is below a walk's
    assert any(travel_failures(c.motion, "backward") for c in clips)
    assert all(travel_failures(c.motion, "forward", 1) for c in clips)
