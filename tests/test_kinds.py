"""The kind registry is complete: every kind has each of its parts, and no layer knows a kind the
registry lacks."""

import pytest

from textmotion import kinds, semantics
from textmotion.robot import BODY_PARTS, JOINT_NAMES
from textmotion.synth import KINDS as PROGRAMS
from textmotion.synth.phrasings import TEMPLATES


def test_every_kind_has_a_program_templates_and_a_check_and_nothing_else_has_a_kind():
    names = set(kinds.KINDS)
    assert len(names) == 43
    assert set(PROGRAMS) == names
    assert set(TEMPLATES) == names
    assert set(semantics.CHECKS) == names


def test_a_kind_has_a_counter_exactly_where_its_words_may_name_a_count():
    assert set(semantics.COUNTERS) == {k.name for k in kinds.KINDS.values() if k.counted}


def test_the_shipped_classifier_reads_exactly_the_registry_kinds():
    from textmotion.understanding.classifier import KindClassifier

    classifier, _ = KindClassifier.load()
    assert set(classifier.kinds) == set(kinds.KINDS)


@pytest.mark.parametrize("name", sorted(kinds.KINDS))
def test_each_kind_states_consistent_facts(name):
    k = kinds.KINDS[name]
    for side in k.sides:
        needed = kinds.needed_joints(name, side)
        assert needed and set(needed) <= set(JOINT_NAMES)
        assert set(needed) <= set(kinds.moved_joints(name, side))
    assert k.default_count[0] <= k.default_count[1]
    assert all(1 <= c <= 5 for c in k.counts)
    assert k.unnamed_side is None or k.unnamed_side in k.sides
    assert "both" not in k.sides or k.part == "arm"  # "both" makes sense only for a one-arm kind
    assert set(k.sizes) <= {"small", "big"} and set(k.speeds) <= {"slow", "fast"}
    assert k.infeasible is None or k.part == "legs"


def test_a_one_arm_kind_needs_the_arm_its_words_name():
    assert kinds.needed_joints("wave", "left") == ["l_shoulder_pitch", "l_shoulder_yaw", "l_elbow_pitch"]
    assert len(kinds.needed_joints("raise", "both")) == 6
    assert set(kinds.needed_joints("walk", None)) == set(BODY_PARTS["legs"])
    assert set(kinds.moved_joints("walk", None)) == set(BODY_PARTS["legs"]) | set(BODY_PARTS["arms"])  # arms swing


def test_an_unknown_kind_is_a_key_error_naming_the_known_ones():
    with pytest.raises(KeyError, match=r"known: .*wave"):
        kinds.spec("moonwalk")
