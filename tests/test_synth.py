import json

import numpy as np
import pytest

from textmotion import semantics
from textmotion.motion import project
from textmotion.synth import KINDS, sample_clip, template_pool, write_dataset
from textmotion.synth.kinds import HELD_OUT

TABLE_KINDS = {"wave", "raise", "point", "reach_up", "clap", "punch", "walk", "march", "squat", "kick", "step",
               "balance", "nod", "look", "turn", "twist", "bow", "idle", "jump", "swing_arms", "lower"}


def test_every_kind_of_the_table_exists_with_15_templates():
    assert TABLE_KINDS <= set(KINDS)
    for kind in KINDS.values():
        assert len(kind.templates) >= 15, kind.name
        assert len(set(kind.templates)) == len(kind.templates), kind.name


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_every_clip_means_its_kind_and_stays_in_limits(kind):
    for seed in range(40):
        clip = sample_clip(np.random.default_rng(seed), kind=kind)
        assert semantics.check(clip.motion, kind, clip.tags["side"]) == [], (seed, clip.tags)
        assert 1.0 <= clip.motion.duration <= 10.0
        _, report = project(clip.motion)
        assert report.frames_changed == 0, (seed, report.summary())


@pytest.mark.parametrize("kind", sorted(semantics.COUNTERS))
def test_counts_named_in_the_caption_are_the_counts_in_the_motion(kind):
    for count in KINDS[kind].counts:
        for seed in range(10):
            clip = sample_clip(np.random.default_rng(seed), kind=kind, count=count, speed=None)
            assert semantics.count(clip.motion, kind, clip.tags["side"]) == clip.tags["count"] == count


def test_the_checks_tell_sides_apart():
    for kind in ("wave", "point", "punch", "kick", "step", "balance", "turn", "look"):
        for side in KINDS[kind].sides:
            clip = sample_clip(np.random.default_rng(1), kind=kind, side=side)
            assert semantics.check(clip.motion, kind, semantics.opposite_side(kind, side)), (kind, side)


def test_the_checks_tell_kinds_apart():
    idle = sample_clip(np.random.default_rng(0), kind="idle").motion
    for kind in sorted(TABLE_KINDS - {"idle", "lower"}):
        side = KINDS[kind].sides[0]
        assert semantics.check(idle, kind, side), kind


def test_modifiers_change_motion_and_text_together():
    slow = [sample_clip(np.random.default_rng(s), kind="wave", speed="slow", count=2).motion.duration for s in range(10)]
    fast = [sample_clip(np.random.default_rng(s), kind="wave", speed="fast", count=2).motion.duration for s in range(10)]
    assert min(slow) > max(fast)
    clip = sample_clip(np.random.default_rng(0), kind="nod", count=3, speed="slow")
    assert all(any(w in t for w in ("three times", "thrice")) for t in clip.texts)
    assert all(any(w in t for w in ("slow",)) for t in clip.texts)
    left = sample_clip(np.random.default_rng(0), kind="wave", side="left", split="heldout")
    assert all("left" in t for t in left.texts)


def test_held_out_templates_never_caption_training_clips():
    for kind in KINDS.values():
        n = len(kind.templates)
        for side in kind.sides:
            assert set(template_pool(kind, "train", side)).isdisjoint(range(n - HELD_OUT, n))
            assert template_pool(kind, "heldout", side), (kind.name, side)


def test_dataset_is_deterministic_and_tagged(tmp_path):
    a = write_dataset(tmp_path / "a", 40, seed=3, workers=1, progress=False)
    b = write_dataset(tmp_path / "b", 40, seed=3, workers=2, progress=False)
    assert (a / "manifest.jsonl").read_text() == (b / "manifest.jsonl").read_text()
    lines = [json.loads(l) for l in (a / "manifest.jsonl").read_text().splitlines()]
    assert len(lines) == 40
    for line in lines:
        assert {"kind", "side", "count", "speed", "size", "split"} <= set(line["tags"])
        assert (a / line["file"]).exists() and line["fps"] == 50.0
    assert not list(a.rglob(".*.npz")), "temporary files left behind"
