"""Every word of a prompt is done as asked or refused by name: spelling, third person, negation
and holds, direction, "both", a second action, exact counts, lengths, and words nothing reads."""

from __future__ import annotations

import numpy as np
import pytest

import textmotion
from textmotion.cli import main
from textmotion.grounding import ground
from textmotion.robot import BODY_PARTS, JOINT_INDEX
from textmotion.understanding.negation import negations
from textmotion.understanding.wording import read


def one(text: str):
    (reading,) = textmotion.interpret(text)
    return reading


@pytest.mark.parametrize(
    ("typed", "read_as"),
    [
        ("wvae goodbye", "wave goodbye"),
        ("kiks", "kick"),  # an action's verb before another word as near: was "kids", refused
        ("raise ur rigth arm", "raise your right arm"),
        ("clap twise", "clap twice"),
        ("nod tree times", "nod three times"),
        ("jump for times", "jump four times"),  # "for" also begins a length ("for 5 seconds")
        ("turn lfet", "turn left"),
        ("clap 3 tims", "clap 3 times"),  # was "3 tips", the count lost
        ("jump up and dwn", "jump up and down"),  # was "don", a piece of "don't"
        ("raise your let arm", "raise your left arm"),  # a real word, but where only a side stands
        ("nod 2 ties", "nod 2 times"),
        ("raise both rms", "raise both arms"),  # a limb after "both" or a possessive
        ("nod your haed", "nod your head"),  # two letters swapped: head, not hand
        ("raise boht arms", "raise both arms"),  # ... before the first and last letters: was "boot", refused
        ("wave 2 me", "wave to me"),  # a number typed for the word it sounds like: was a beckon
    ],
)
def test_misspellings_are_read_as_the_words_meant(typed, read_as):
    wording = read(typed)
    assert wording.text == read_as
    assert wording.corrections  # and each is shown


@pytest.mark.parametrize("text", ["backpedal quickly", "retreat three steps"])
def test_the_words_of_backward_travel_are_known_words(text):
    (reading,) = textmotion.interpret(text)
    assert reading.direction == "backward" and not reading.corrections and not reading.ignored, reading


def test_real_words_are_not_corrected():
    assert read("walk like a zombie", frozenset({"zombie"})).corrections == ()
    # ... except where the words around them say what must stand there: a side, or "times"
    assert read("raise your let arm", frozenset({"let"})).text == "raise your left arm"
    assert read("clap 3 ties", frozenset({"ties"})).text == "clap 3 times"
    assert read("let your arms hang", frozenset({"let"})).text == "let your arms hang"


def test_a_caption_in_the_third_person_reads_as_the_imperative():
    assert read("a person waves his right hand").text == "wave your right hand"
    assert read("someone is jumping").text == "jump"
    r = one("the man kicks with his left leg twice")
    assert (r.kind, r.side, r.count) == ("kick", "left", 2)
    # a terse caption drops the article; an address keeps its verb as it is
    assert read("person walks forward then turns left").text == "walk forward then turn left"
    assert read("man, wave").text == "man, wave"
    assert one("a person hugs themselves").ignored == []


def test_what_is_forbidden_is_taken_out_and_a_part_held():
    assert negations("walk without swinging your arms") == ("walk", negations("walk without swinging your arms")[1])
    rest, forbidden = negations("don't move your arms, just nod")
    assert rest == "nod" and [f.part for f in forbidden] == ["arms"]
    assert negations("do not wave")[0] == ""


def test_a_prompt_that_only_forbids_is_refused_saying_so_and_dont_move_stands_still():
    r = one("do not wave")
    assert r.refused and "not to do" in r.why
    assert one("don't move").kind == "idle"
    with pytest.raises(textmotion.UnknownActionError, match="not to do"):
        textmotion.generate("never jump", seed=0)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_held_joints_stay_at_rest_and_the_rest_is_done(seed):
    (m,) = textmotion.generate("walk without swinging your arms", duration=4.0, seed=seed)
    arms = [JOINT_INDEX[j] for j in BODY_PARTS["arms"]]
    assert np.abs(m.positions[:, arms]).max() <= 0.05
    assert m.metadata["checks"]["failed"] == []
    nod = one("don't move your arms, just nod")
    assert nod.kind == "nod" and set(BODY_PARTS["arms"]) <= set(nod.holds)


def test_a_hold_of_what_the_action_needs_is_refused_naming_it():
    r = one("jump without moving your legs")
    assert r.refused and "'without moving your legs'" in r.why


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_backward_walk_travels_backwards(seed):
    assert one("walk backwards").direction == "backward"
    (m,) = textmotion.generate("walk backwards", duration=4.0, seed=seed)
    assert ground(m).root_position[-1, 0] <= -0.3
    (forward,) = textmotion.generate("walk forward", duration=4.0, seed=seed)
    assert ground(forward).root_position[-1, 0] >= 0.3


@pytest.mark.parametrize("text", ["backpedal", "could you backpedal", "can you back up please"])
def test_backing_away_alone_is_a_backward_walk(text):
    # "backpedal" alone was refused as acrobatics, and "could you ..." kept a rename from matching
    r = one(text)
    assert (r.kind, r.direction) == ("walk", "backward")


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_return_walks_forward_to_the_place(seed):
    # the shipped model draws "walk back" backwards: the return goes to it as a walk to the place
    r = one("walk back to the door")
    assert (r.direction, r.text) == ("forward", "walk to the door")
    (m,) = textmotion.generate("walk back towards the wall", duration=4.0, seed=seed, physics=False)
    assert ground(m).root_position[-1, 0] >= 0.3


def test_a_backward_travel_goes_to_a_model_that_learned_it_as_written():
    from textmotion.understanding import Interpreter

    encoder = textmotion.default_model().encoder
    (learned,) = Interpreter(encoder, backward_kinds=["walk"]).read(["walk backwards"])
    assert (learned.direction, learned.played_back, learned.text) == ("backward", False, "walk backwards")
    (drawn_forward,) = Interpreter(encoder).read(["walk backwards"])
    assert (drawn_forward.direction, drawn_forward.played_back, drawn_forward.text) == ("backward", True, "walk")


@pytest.mark.parametrize(
    ("text", "phrase"),
    [
        ("walk in a circle", "walk in a circle"),
        ("side step to the right", "side step"),
        ("lean to the left", "lean to the left"),
        ("jump and spin in the air", "spin in the air"),
        ("turn around", "turn around"),
        # was two tracks at once, a swim and a march
        ("a person crawls forward on hands and knees", "crawl"),
        ("get down on one knee", "down on one knee"),
    ],
)
def test_travel_and_leaning_this_body_cannot_do_is_refused_naming_the_phrase(text, phrase):
    readings = textmotion.interpret(text)
    assert any(r.refused and f"'{phrase}'" in r.why for r in readings)


@pytest.mark.parametrize("text", ["swim the front crawl", "bounce up and down on your knees", "bend your knees"])
def test_the_floor_rule_leaves_the_swimming_stroke_and_the_knees_bends(text):
    assert not any(r.refused for r in textmotion.interpret(text))


@pytest.mark.parametrize("text", ["march backwards", "stomp in reverse"])
def test_backward_travel_asked_of_an_action_done_on_the_spot_is_refused_naming_it(text):
    r = one(text)
    assert r.refused and f"'{text}'" in r.why and "on the spot" in r.why


def test_forward_travel_asked_of_an_action_done_on_the_spot_is_named_as_not_in_the_motion():
    r = one("march forward")
    assert r.kind == "march" and r.ignored == ["forward"]
    assert one("walk forward").ignored == [] and one("walk forward").direction == "forward"


@pytest.mark.parametrize("text, phrase", [("march three steps", "three steps"), ("stand still twice", "twice")])
def test_a_count_asked_of_a_kind_that_is_not_counted_is_named_as_not_in_the_motion(text, phrase):
    r = one(text)
    assert r.count is None and r.ignored == [phrase]
    assert one("nod twice").ignored == [] and one("nod twice").count == 2


def test_travel_there_and_back_goes_both_ways():
    readings = textmotion.interpret("walk forward and backward")
    assert [(r.kind, r.direction) for r in readings] == [("walk", "forward"), ("walk", "backward")]
    assert [r.direction for r in textmotion.interpret("run back and forth")] == ["forward", "backward"]
    assert one("swing your arms forward and backward").kind == "swing_arms"  # a swing goes nowhere


@pytest.mark.parametrize("text", ["move your chin down and up", "bob your head up and down"])
def test_the_head_moved_down_and_up_is_a_nod(text):
    assert one(text).kind == "nod"


def test_a_forward_lean_is_a_bow():
    assert one("lean forward").kind == "bow"


@pytest.mark.parametrize(
    "text", ["reach forward", "stretch your arms forward", "hold your arms straight out in front", "reach ahead"]
)
def test_arms_reached_forward_are_held_out_in_front_not_walked(text):
    r = one(text)
    assert (r.kind, r.holds, r.refused) == ("point", [], False)


def test_a_reach_that_is_part_of_another_action_keeps_its_words():
    # the templates of other kinds say "reach forward and pull back" (row), "stretch forward to your toes"
    assert one("reach forward and pull back").kind == "row"
    assert one("extend both arms forward in a push").kind == "push"


@pytest.mark.slow
def test_both_hands_wave_together():
    r = one("wave with both hands")
    assert (r.kind, r.side) == ("wave", "both")
    (m,) = textmotion.generate("wave with both hands", seed=0)
    left = [JOINT_INDEX[j] for j in BODY_PARTS["left_arm"]]
    right = [JOINT_INDEX[j] for j in BODY_PARTS["right_arm"]]
    np.testing.assert_allclose(m.positions[:, left], m.positions[:, right], atol=1e-5)
    assert m.metadata["checks"]["failed"] == []


def test_both_for_an_action_of_one_leg_is_refused():
    r = one("kick with both legs")
    assert r.refused and "'both'" in r.why


def test_a_named_side_is_kept():
    assert one("wave with your left hand").side == "left"
    assert one("raise your left arm but not your right arm").side == "left"


@pytest.mark.parametrize(
    ("text", "kind", "side"),
    [
        ("the person raises their left arm and waves", "wave", "left"),
        ("raise your right hand and point", "point", "right"),
        ("a man raises his left hand and salutes", "salute", "left"),
    ],
)
def test_an_arm_raised_and_a_gesture_is_the_gesture_of_that_arm(text, kind, side):
    # was a raise of the left arm beside a wave of the right
    (reading,) = textmotion.interpret(text)
    assert (reading.kind, reading.side, reading.tracks) == (kind, side, [])


def test_a_gaits_swinging_arms_are_the_gait_and_a_knee_lifted_on_a_side_a_balance():
    # the walk was dropped for an arm swing, and "forward" named as not understood
    for text in ("a person walks forward with their arms swinging", "walk forward swinging your arms naturally"):
        reading = one(text)
        assert (reading.kind, reading.direction, reading.ignored) == ("walk", "forward", []), text
    # a march, its side dropped: the knee the words lift is the one the other leg stands under
    for text in ("she lifts her right knee up to her chest", "bring your right knee up to your waist"):
        assert (one(text).kind, one(text).side) == ("balance", "left"), text
    assert one("lift a leg").kind == "balance"  # was a kick at 63%


@pytest.mark.parametrize(
    ("text", "count", "direction"),
    [
        ("a person walks forward four steps", 4, "forward"),
        ("the person walks backwards three steps", 3, "backward"),
        ("walk 2 steps", 2, None),
    ],
)
def test_a_number_of_steps_walked_is_a_count_of_steps(text, count, direction):
    # the walk left 'four steps' undone, named as not understood
    reading = one(text)
    assert (reading.kind, reading.count, reading.direction, reading.ignored) == ("step", count, direction, [])


def test_arms_or_hands_in_the_plural_are_both_and_lifted_in_front_are_raised():
    assert one("wave your hands").side == "both" and one("wave goodbye with your hand").side is None
    assert (one("hold your arms out in front of you").kind, one("hold your arms out in front of you").side) == (
        "point",
        "both",
    )
    # was refused as the arms raised out to the sides
    assert (one("a person lifts their arms in front of them").kind, one("lift both arms forward").side) == (
        "raise",
        "both",
    )


def test_a_way_said_alone_keeps_the_travel_before_it():
    # "backward" alone was refused as acrobatics
    readings = textmotion.interpret("a person walks forward then backward")
    assert [(r.kind, r.direction) for r in readings] == [("walk", "forward"), ("walk", "backward")]


def test_a_knee_or_a_pace_said_alone_keeps_the_action_before_it():
    # the second knee was a balance on the same leg; "speeds up" a look up
    knees = textmotion.interpret("a person lifts their left knee then their right knee")
    assert [(r.kind, r.side) for r in knees] == [("balance", "right"), ("balance", "left")]
    walks = textmotion.interpret("someone walks forward slowly and then speeds up")
    assert [(r.kind, r.tempo) for r in walks] == [("walk", "slow"), ("walk", "fast")]


def test_going_somewhere_comes_first_and_a_whole_less_sure_than_its_halves_is_two_actions():
    # the walk was dropped: the whole read as a push at 93%, the walk half a guess at 63%
    walked = textmotion.interpret("a person walks up to something and pushes it")
    assert [r.kind for r in walked] == ["walk", "push"]
    # the crouch was dropped: the whole a turn at 70%, its halves a squat (100%) and a look around (95%)
    (both,) = textmotion.interpret("a person crouches down and looks around")
    assert sorted(t.kind for t in both.tracks) == ["squat", "twist"]


def test_a_caption_verb_ending_in_ing_is_a_verb():
    # "bring" and "swing" were taken for gerunds: "brings" was named as not understood
    (reading,) = textmotion.interpret("a person brings their arms back down")
    assert reading.kind == "lower" and reading.ignored == []


def test_a_backward_lean_is_refused_naming_it_and_the_head_tipped_back_looks_up():
    # "lean back" was a bow, forward, at 99%
    for text in ("a person leans back", "arch your back"):
        (r,) = textmotion.interpret(text)
        assert r.refused and r.reason == "backward_lean", text
    assert one("lean forward and back").kind == "bow" and one("bend down and come back up").kind == "touch_toes"
    # "tilt your head back" was refused as a shake of the head
    assert (one("tilt your head back").kind, one("tilt your head back").side) == ("look", "up")
    assert (one("tilt your head forward").kind, one("tilt your head forward").side) == ("look", "down")


@pytest.mark.parametrize(
    ("text", "phrase"),
    [
        ("a person walks up the hill", "up the hill"),
        ("climb the stairs", "climb the stairs"),
        ("someone walks down a flight of stairs", "down a flight of stairs"),
        ("climb a ladder", "climb a ladder"),
    ],
)
def test_ground_that_is_not_flat_is_refused_naming_it(text, phrase):
    # "walk up the hill" was a walk at 55%, the hill dropped; stairs were "no movement this robot can make"
    (r,) = textmotion.interpret(text)
    assert r.refused and r.reason == "not_flat_ground" and repr(phrase) in r.why, (text, r.why)
    assert one("take three steps up to the line").kind == "step"
    with pytest.raises(textmotion.UnknownActionError) as refused:  # the phrase named once
        textmotion.generate("climb the stairs")
    assert str(refused.value).count("climb the stairs") == 1, str(refused.value)


def test_arms_held_up_as_the_body_goes_are_a_raise_at_the_same_time():
    # the arms were dropped: "walk with your arms raised" was the walk alone
    for text in ("walk with your arms raised", "someone jumps up high with both arms raised"):
        (reading,) = textmotion.interpret(text)
        assert ("raise", "both") in [(t.kind, t.side) for t in reading.tracks], text
    assert one("wave with your arms up").tracks == []  # an action of the arms keeps them
    # going sideways, diagonally included, is refused naming it (was a walk, 'diagonally' not understood)
    assert one("a person walks diagonally").reason == "sideways_travel"


@pytest.mark.parametrize(
    ("text", "kind", "side"),
    [
        ("wave me over with your right hand", "beckon", "right"),  # was a wave
        ("incline your head down", "look", "down"),  # was a nod
        ("look up toward the sign", "look", "up"),  # was a point
    ],
)
def test_words_said_other_ways_for_a_beckon_and_a_look(text, kind, side):
    assert (one(text).kind, one(text).side) == (kind, side)


def test_a_run_of_a_few_steps_is_a_run():
    assert one("run a few steps").kind == "run"  # was a walk at 97%
    assert (one("a person runs a few steps forward").kind, one("a person runs a few steps forward").direction) == (
        "run",
        "forward",
    )


def test_a_count_before_a_limb_said_alone_keeps_the_verb_before_it():
    # "twice with your left" was a twist
    readings = textmotion.interpret("kick twice with your right foot then twice with your left")
    assert [(r.kind, r.side, r.count) for r in readings] == [("kick", "right", 2), ("kick", "left", 2)]


def test_a_second_action_is_a_sequence_or_a_track_never_dropped():
    assert [r.kind for r in textmotion.interpret("crouch and jump")] == ["squat", "jump"]
    (tracks,) = textmotion.interpret("clap and jump")
    assert sorted(t.kind for t in tracks.tracks) == ["clap", "jump"]
    assert [r.kind for r in textmotion.interpret("wave while standing still")] == ["wave"]
    assert len(textmotion.interpret("fold your arms and wait")) == 1  # a way of standing is no action
    for text, kinds in (("stand up and wave", {"stand_up", "wave"}), ("turn left and wave", {"turn", "wave"})):
        # "up" and "left" end the first clause: only a pair of such words ("up and down") is one
        (reading,) = textmotion.interpret(text)
        assert {t.kind for t in reading.tracks} == kinds, text
    # a pronoun's limb is the first half's: "lower it" alone read as a lowering at 62%, and the raise was dropped
    for text in ("raise your left arm and lower it", "a person raises their arms and lowers them"):
        assert [r.kind for r in textmotion.interpret(text)] == ["raise", "lower"], text
    # the way back up from a bend is the bend's, in a caption's verbs too (was a stand_up from a seat)
    assert [r.kind for r in textmotion.interpret("a person squats down and stands back up")] == ["squat"]
    # travel forward ends its clause; a lean forward carries on into the bow
    assert [r.kind for r in textmotion.interpret("a person walks forward and sits down")] == ["walk", "sit_down"]
    assert [r.kind for r in textmotion.interpret("lean forward and bow")] == ["bow"]
    for text in ("nod up and down", "move your chin down and up", "wave nice and slow", "breathe in and out"):
        assert len(textmotion.interpret(text)) == 1 and not textmotion.interpret(text)[0].tracks, text


@pytest.mark.parametrize(("text", "count"), [("jump 3x", 3), ("clap x3", 3), ("do a pair of claps", 2)])
def test_counts_written_as_reps_are_read(text, count):
    # "3x" was no count (a single jump), "a pair of" a word not understood
    assert (one(text).count, one(text).ignored) == (count, [])


def test_a_word_not_understood_is_named_once():
    assert one("jump and shout").ignored == ["shout"]  # was named twice


def test_words_that_only_address_or_soften_are_read():
    assert one("robot, could you kindly raise your left arm for me please").ignored == []  # 'kindly' was named
    assert one("hey buddy, wave").kind == "wave"


def test_a_word_not_understood_is_named_without_echoing_a_flood():
    (r,) = textmotion.interpret("x" + "a" * 900)  # one unknown token to the encoder: read, refused
    assert r.refused and len(r.why) < 120 and "(901 characters)" in r.why
    assert len(r.describe()) < 800  # the explain lines name it shortened too


def test_a_prompt_over_the_limit_is_bad_input_for_explain_and_sample(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the default file name, from the prompt's words, stays a name the disk takes
    for flood in ("x" + "a" * 10_000, "wave " * 2_000):
        assert main(["explain", flood]) == 2
        assert main(["sample", flood]) == 2
        assert "a prompt takes at most 1000" in capsys.readouterr().err
    assert main(["sample", "x" + "a" * 900]) == 3  # under the limit, the slug of one long word is a name the disk takes
    assert "did not understand" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_a_guess_beside_words_not_understood_is_refused_naming_them():
    hoop = one("a person hula hoops")  # was a bicep curl at 43%
    assert hoop.refused and "'hoops'" in hoop.why
    assert one("wave your arms in the air").kind == "wave"  # unsure, but every word understood
    # read from no word understood: "blorp the flurb" was a boxing at 53%
    nonsense = one("blorp the flurb")
    assert nonsense.refused and "'blorp', 'flurb'" in nonsense.why
    assert one("do the breaststroke").kind == "swim"  # a word the encoder knows, though no rule does


def test_words_said_other_ways_read_as_the_captions_say_them():
    assert (one("kik with ur rite leg").side, one("do the rite thing").corrections) == ("right", [])
    assert one("come towards me").direction == "forward"
    assert one("cheer").kind == "clap"  # was refused as an acrobatic feat
    # the head's way from the verb where no "up" or "down" is said; the word where one is
    heads = ("lower your head", "raise your head", "tilt your chin down")
    assert [one(t).side for t in heads] == ["down", "up", "down"]
    assert not one("look around").refused  # was refused as a spin: the waist turns one way and back


def test_each_leg_is_one_after_the_other_and_a_number_of_a_kind_done_once_is_named():
    left, right = textmotion.interpret("do 2 lunges with each leg")
    assert (left.side, right.side) == ("left", "right")
    assert left.ignored == ["2 lunges"]  # a lunge is done once: the number is not in the motion
    assert textmotion.interpret("stand on each foot")[1].text == "stand on your right foot"


def test_never_stop_asks_to_keep_on():
    keep = one("never stop waving")  # was refused as a prompt that only forbids
    assert (keep.kind, keep.negated, keep.ignored) == ("wave", [], [])


def test_sides_named_both_ways():
    assert one("wave with your left and right hands").side == "both"  # was the right alone
    # legs named both ways take turns, in the order said
    assert [r.side for r in textmotion.interpret("tap with the right and left foot")] == ["right", "left"]
    assert one("clap with your right hand").ignored == ["with your right hand"]  # a clap takes both


def test_a_length_without_a_count_asks_for_several():
    assert one("jump for ten seconds").count is None and one("jump").count == 1  # was one jump in 10 s


def test_a_half_that_is_no_action_leaves_the_action_and_is_named_where_it_is_undone():
    assert one("wave and wait").kind == "wave"  # read whole, the wait swallowed the wave
    assert (one("nod and stand still").kind, one("fold your arms and wait").kind) == ("nod", "cross_arms")
    knock = one("walk to the door and knock")  # the knock was dropped without a word
    assert (knock.kind, knock.ignored) == ("walk", ["knock"])
    go = one("go ahead and jump")  # an address: no undone half, and no way to travel
    assert (go.ignored, go.direction) == ([], None)
    assert one("swing your arms to and fro").kind == "swing_arms"  # "to and fro" is a pair


@pytest.mark.parametrize(
    ("text", "kind", "named"),
    [("walk and say something", "walk", "say something"), ("wave and say something", "wave", "say something")],
)
def test_a_half_read_whole_as_the_other_is_named_not_dropped(text, kind, named):
    # the half is too unsure a guess for a second action, and it is on other joints than the whole's
    reading = one(text)
    assert (reading.kind, reading.ignored) == (kind, [named])
    # a greeting said is a wave, done with the walk
    assert sorted(t.kind for t in one("walk and say hello").tracks) == ["walk", "wave"]


@pytest.mark.parametrize(
    ("text", "count"),
    [("squat", 1), ("do a squat", 1), ("do some squats", None), ("do 3 squats slowly", 3), ("jump twice", 2)],
)
def test_counts_are_exact_including_one(text, count):
    assert one(text).count == count


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_singular_punch_is_one_punch(seed):
    # the library's punch without a number is one or two: the model is told the one, and every
    # draw of "punch" had shown two
    assert one("punch").text == "punch once"
    (m,) = textmotion.generate("punch", seed=seed, physics=False)
    assert m.metadata["checks"]["failed"] == []


@pytest.mark.parametrize(
    ("text", "kind", "counts"),
    [
        ("clap 10 times", "clap", [5, 5]),
        ("nod 6 times", "nod", [3, 3]),
        ("clap a dozen times", "clap", [4, 4, 4]),
        ("walk forward 10 steps", "step", [5, 5]),
    ],
)
def test_a_count_beyond_a_segment_is_done_in_consecutive_segments(text, kind, counts):
    # the model learnt at most five repetitions in a clip: ten claps are five, then five more,
    # each said in the captions' words, and nothing of the count is dropped
    readings = textmotion.interpret(text)
    assert [(r.kind, r.count) for r in readings] == [(kind, n) for n in counts]
    assert [r.written for r in readings] == [f"{text} ({i + 1} of {len(counts)})" for i in range(len(counts))]


@pytest.mark.parametrize(
    ("text", "named"),
    [
        ("jump 50 times", "at most 40 fit one prompt"),
        ("clap 12 times, then nod 12 times, then bow 12 times", "at most 5 fit one segment of a longer prompt"),
    ],
)
def test_a_count_beyond_a_prompt_is_refused_naming_it(text, named):
    refused = [r for r in textmotion.interpret(text) if r.refused]
    assert refused and all(named in r.why for r in refused)


def test_a_count_in_parts_is_named_by_its_parts_where_the_durations_do_not_fit():
    from textmotion.api import GenerationError

    with pytest.raises(GenerationError, match=r"1 durations for 2 segments: \['clap 10 times \(1 of 2\)'"):
        textmotion.generate("clap 10 times", durations=[3.0], physics=False)


def test_a_count_in_parts_longer_than_a_prompt_names_its_parts():
    from textmotion.api import GenerationError

    # its four segments of five jumps take 10 s each: the length of the whole is the error
    with pytest.raises(GenerationError, match=r"in all \('jump 20 times \(1 of 4\)' 10.0 s, .*at most 30 s"):
        textmotion.generate("jump 20 times", physics=False)


@pytest.mark.slow
def test_ten_claps_are_ten_claps():
    from textmotion import semantics
    from textmotion.motion import Motion

    (m,) = textmotion.generate("clap ten times", seed=0, physics=False)
    segments = m.metadata["segments"]
    shown = [semantics.count(Motion(m.positions[s["start_frame"] : s["end_frame"]], m.fps), "clap") for s in segments]
    assert (len(segments), sum(shown)) == (2, 10)


@pytest.mark.parametrize(
    ("text", "kind", "count"),
    [("walk while waving twice", "wave", 2), ("nod three times while raising your left arm", "nod", 3)],
)
def test_a_count_inside_actions_at_the_same_time_is_read_for_its_track(text, kind, count):
    (track,) = [t for t in one(text).tracks if t.kind == kind]
    assert track.count == count
    assert f"{count} times" in track.describe()


def test_a_count_inside_a_track_beyond_a_segment_is_refused_naming_it():
    r = one("walk while clapping 20 times")
    assert r.refused and "20 repetitions" in r.why


def test_words_nothing_reads_are_named():
    r = one("blorp the flurb")
    assert r.refused and "did not understand 'blorp'" in r.why
    assert one("walk like a zombie").ignored == ["zombie"]


def test_the_words_of_a_forbidden_phrase_are_accounted_for():
    # "but" and "without" belong to what is forbidden, and are not named as not understood
    assert one("wave your left hand but keep your head still").ignored == []
    assert one("nod without moving your arms").ignored == []
    assert one("don't jump, just nod like a zombie").ignored == ["zombie"]


@pytest.mark.slow
def test_generate_names_the_words_it_ignored(capsys, tmp_path):
    (m,) = textmotion.generate("nod like a zombie", seed=0)
    assert m.metadata["ignored"] == ["zombie"]
    assert main(["sample", "nod like a zombie", "--out", str(tmp_path / "nod.npz"), "--no-physics"]) == 0
    assert "zombie" in capsys.readouterr().err


def test_explain_shows_each_correction_and_refuses_what_sample_refuses(capsys):
    assert main(["explain", "wvae goodbye"]) == 0
    assert "'wvae' -> 'wave'" in capsys.readouterr().out
    assert main(["explain", "wave " * 2000]) == 2
    assert main(["explain", "do a cartwheel"]) == 3


@pytest.mark.slow
def test_a_second_action_that_lasts_a_whole_segment_is_generated():
    # the jump's five repetitions take the whole 10 s a segment may last, its seam with the crouch aside
    (m,) = textmotion.generate("crouch and jump up five times", seed=0)
    assert [s["text"] for s in m.metadata["segments"]] == ["crouch", "jump up five times"]
    assert m.metadata["checks"]["failed"] == []


def test_a_motion_is_labelled_with_the_words_as_written():
    (m,) = textmotion.generate("wave with both hands", seed=0, candidates=1)
    assert m.text == "wave with both hands"  # the model read "wave with your right hand"


def test_a_plan_is_read_once_and_generated_from_without_reading_the_words_again(monkeypatch):
    from textmotion.understanding import Interpreter

    model = textmotion.default_model()
    plan = model.plan("wave goodbye, then nod twice")
    assert [r.kind for r in plan.readings] == ["wave", "nod"]
    reads = []
    original = Interpreter.read
    monkeypatch.setattr(Interpreter, "read", lambda self, texts: reads.append(texts) or original(self, texts))
    from_plan = model.generate(plan, seed=3, physics=False)[0]
    assert reads == []  # nothing read again
    from_text = model.generate("wave goodbye, then nod twice", seed=3, physics=False)[0]
    assert reads  # the text is read
    np.testing.assert_array_equal(from_plan.positions, from_text.positions)
    with pytest.raises(textmotion.UnknownActionError, match="cannot do"):
        model.generate(model.plan("do a backflip"))


def test_a_negation_typed_without_its_apostrophe_is_still_a_negation():
    (reading,) = textmotion.interpret("dont jump, just wave")
    assert reading.kind == "wave"
    assert textmotion.interpret("dont wave")[0].refused
    assert textmotion.interpret("wave but dont move your head")[0].holds == ["neck_pitch"]


def test_a_length_the_words_say_is_read_and_taken_out_of_what_the_model_reads():
    r = one("march in place for 5 seconds")
    assert (r.kind, r.seconds, r.text, r.ignored) == ("march", 5.0, "march in place", [])
    assert one("walk while waving for 6 seconds").seconds == 6.0  # of the whole segment, tracks and all


@pytest.mark.parametrize(
    ("text", "phrase"), [("wave for a minute", "'for a minute'"), ("nod for half a second", "'for half a second'")]
)
def test_a_length_beyond_a_prompt_is_refused_naming_it(text, phrase):
    r = one(text)
    assert r.refused and r.why.startswith(phrase) and "1 to 30 s" in r.why


def test_a_length_beyond_one_segment_goes_on_in_segments_of_equal_length():
    parts = textmotion.interpret("nod for 20 seconds")
    assert [(r.kind, r.seconds) for r in parts] == [("nod", 10.0), ("nod", 10.0)]


def test_generate_lasts_as_long_as_the_words_say_unless_the_call_asks_a_length():
    (m,) = textmotion.generate("wave for 3 seconds", seed=0, physics=False)
    assert m.duration == pytest.approx(3.0, abs=0.02) and not m.metadata["duration_predicted"]
    (s,) = textmotion.generate("nod for 2 seconds, then wave for 3 seconds", seed=0, physics=False)
    assert [seg["duration_s"] for seg in s.metadata["segments"]] == pytest.approx([2.0, 3.0], abs=0.02)
    (o,) = textmotion.generate("wave for 3 seconds", duration=2.0, seed=0, physics=False)
    assert o.duration == pytest.approx(2.0, abs=0.02) and o.metadata["length_overridden"] == "3 s"


def test_sample_says_the_length_came_from_the_words_and_refuses_one_too_long(capsys, tmp_path):
    assert main(["sample", "wave for 3 seconds", "--out", str(tmp_path / "w.npz"), "--no-physics"]) == 0
    assert "3.00 s (as the words ask)" in capsys.readouterr().out
    assert main(["sample", "wave for a minute", "--out", str(tmp_path / "m.npz")]) == 3
    assert "cannot do 'wave for a minute': 'for a minute'" in capsys.readouterr().err  # the words as written


def test_a_captions_later_clause_reads_its_verb_as_the_imperative():
    # the subject is in the first clause only: "turns", "lowers" are the verbs, not unknown words
    second = textmotion.interpret("a man raises both arms and then lowers them")[1]
    assert (second.kind, second.ignored) == ("lower", [])
    back = textmotion.interpret("a person steps forward with the left foot and then steps back")[1]
    assert (back.kind, back.direction) == ("step", "backward")


def test_a_captions_misspelt_verb_is_the_verb():
    # "stnads" is one edit from the verb's stem and two from "stars", which it was spelt into
    r = one("a person stnads up")
    assert (r.kind, r.corrections) == ("stand_up", ["'stnads' -> 'stands'"])


def test_a_verbs_third_person_form_is_no_misspelling():
    r = one("she crouches down")  # was spelt into "touches down", a toe touch
    assert (r.kind, r.corrections) == ("squat", [])
    # nor is that of a verb this body cannot do: "kneels" was spelt into "knees"
    kneel = one("a person kneels down")
    assert kneel.refused and kneel.corrections == [] and "kneeling" in kneel.why
    # nor that of a real word: "limps" was spelt into "lips" and refused as a spin
    limp = one("a person limps forward")
    assert (limp.corrections, limp.kind) == ([], "walk")


def test_up_and_down_asks_for_several():
    assert one("jump up and down").count is None and one("jump").count == 1


def test_one_leg_asked_of_a_kind_done_on_two_is_refused_by_name():
    hop = one("hop on one foot")  # a jump on both feet is not what was asked
    assert hop.refused and "hop on one foot" in hop.why, hop
    assert one("stand on one leg").ignored == [] and one("stand on one leg").kind == "balance"


@pytest.mark.parametrize("text", ["raise your arms and hold them there", "bow and hold the pose"])
def test_the_pose_held_at_the_end_is_no_second_action(text):
    # "hold them there" alone reads as a hug: a sequence of a raise, then a hug
    (r,) = textmotion.interpret(text)
    assert r.kind in ("raise", "bow") and not r.tracks


def test_a_captions_pronoun_takes_the_limb_it_named():
    raised, lowered = textmotion.interpret("a person raises their left arm up and then puts it down")
    assert (raised.kind, raised.side, lowered.kind, lowered.side) == ("raise", "left", "lower", "left")
    assert one("the figure nods its head").text == "nod your head"


def test_standing_on_the_foot_a_one_foot_action_stands_on_is_no_second_action():
    r = one("kick with your right leg while standing on your left foot")
    assert (r.kind, r.side, r.tracks) == ("kick", "right", [])
    assert one("kick with your right leg while standing on your right foot").refused  # the same leg twice


@pytest.mark.parametrize(
    "text, side",
    [
        ("lift your left knee", "right"),  # was a balance on the left leg: the lifted one
        ("a person raises his right leg", "left"),
        ("stand on your left leg and lift your right knee", "left"),  # was right: the last side said
        ("balance on your right foot with the left knee up", "right"),
        ("stand on your right leg", "right"),
    ],
)
def test_a_balance_stands_on_the_leg_the_words_do_not_lift(text, side):
    r = one(text)
    assert (r.kind, r.side) == ("balance", side)
    # the model reads a balance's captions by the leg it stands on
    assert f"{side} leg" in r.text or f"{side} foot" in r.text


def test_a_half_read_at_a_guess_that_the_whole_confirms_is_not_dropped():
    # "stretch" alone is a reach up at 76%, and "stand up and stretch" one surely: the stand was dropped
    (r,) = textmotion.interpret("stand up and stretch")
    assert sorted(t.kind for t in r.tracks) == ["reach_up", "stand_up"]
    # on the same joints a guess may be the one action told in two clauses: it stays one
    (wave,) = textmotion.interpret("hold up your left hand and sway it side to side")
    assert (wave.kind, wave.side, wave.tracks) == ("wave", "left", [])


@pytest.mark.parametrize("seed", [0, 1])
def test_a_counted_step_backwards_is_judged_as_the_step_it_plays_back(seed):
    # the forward step played backwards swings the hip back: '>= 1 steps' failed every draw
    (m,) = textmotion.generate("take one step backwards", seed=seed)
    (read,) = m.metadata["understanding"]
    assert (read["kind"], read["direction"], read["count"]) == ("step", "backward", 1)
    assert m.metadata["checks"]["failed"] == []


def test_standing_up_after_an_action_on_the_feet_is_that_actions_end():
    # a stand-up's draws start seated: after a bow it failed "seated over the first 15%" every draw
    (bow,) = textmotion.interpret("bow for 2 seconds, then stand up straight")
    assert (bow.kind, bow.seconds, bow.written) == ("bow", 2.0, "bow for 2 seconds, then stand up straight")
    assert [r.kind for r in textmotion.interpret("touch your toes, then stand back up")] == ["touch_toes"]
    # after sitting, and while seated, the stand-up is the way up
    assert [r.kind for r in textmotion.interpret("sit down, then stand up")] == ["sit_down", "stand_up"]
    seated = textmotion.interpret("sit down, then wave, then stand up")
    assert [r.kind for r in seated] == ["sit_down", "wave", "stand_up"]


def test_a_plain_text_reads_back_as_the_reading_it_says():
    # the words generation falls back on are a training caption's: the understanding reads them as
    # the reading they were made from, for every kind and side
    from dataclasses import replace

    from textmotion.kinds import KINDS
    from textmotion.understanding.plain import plain_text

    interpreter = textmotion.default_model().interpreter
    for name, k in KINDS.items():
        for side in k.sides:
            count = 2 if 2 in k.counts else None
            reading = replace(one(name.replace("_", " ")), kind=name, side=side, count=count, tempo="slow")
            (back,) = interpreter.read([plain_text(reading)])
            assert (back.kind, back.side, back.count, back.tempo) == (name, side or back.side, count, "slow"), name


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_reading_the_words_do_not_draw_is_drawn_from_the_captions_words(seed):
    from dataclasses import replace

    from textmotion.understanding import Plan

    plan = textmotion.default_model().plan("wave with your left hand twice")
    # words that draw no wave, under a reading of a left wave twice: every draw fails its words
    lost = replace(plan.readings[0], text="the quiet stone sleeps under the old bridge")
    (m,) = textmotion.generate(Plan(plan.text, [lost]), seed=seed, physics=False)
    assert m.metadata["drawn_as"] == "wave with your left hand twice"
    assert m.metadata["checks"]["failed"] == []


@pytest.mark.parametrize(
    ("text", "kind", "way", "count"),
    [
        ("take a few steps back", "walk", "backward", None),
        ("take some steps forward", "walk", "forward", None),
        ("take a couple of steps back", "step", "backward", 2),
    ],
)
def test_steps_with_no_number_are_a_walk(text, kind, way, count):
    # a step is one by the library's default: "a few steps back" was one step back
    r = one(text)
    assert (r.kind, r.direction, r.count) == (kind, way, count)


@pytest.mark.parametrize(
    ("text", "kind", "side"),
    [
        ("a person stands still and then starts jogging", "run", None),  # "jogging" was named as not understood
        ("he begins to wave", "wave", None),
        ("a person holds their arms out in front of them", "point", "both"),  # "of them" was a beckon
    ],
)
def test_a_caption_s_framing_words_are_read_not_named(text, kind, side):
    last = textmotion.interpret(text)[-1]
    assert (last.kind, last.side, last.ignored) == (kind, side, [])


@pytest.mark.parametrize(
    ("text", "metres", "unit"),
    [
        ("walk forward 2 meters", 2.0, "2 meters"),
        ("walk 1.5 m backwards", 1.5, "1.5 m"),
        ("walk ten feet", 3.048, "ten feet"),
        ("walk half a metre", 0.5, "half a metre"),
    ],
)
def test_a_distance_is_read_in_the_units_people_say(text, metres, unit):
    from textmotion import words

    assert words.distance(text) == (unit, pytest.approx(metres))
    assert words.distance("jump with two feet") is None  # the body's feet


def test_a_walk_s_distance_is_the_seconds_it_takes_at_its_pace_and_a_run_s_is_named():
    from textmotion.kinds import WALK_PACE

    walk = one("walk forward 2 meters")
    assert (walk.kind, walk.direction, walk.metres, walk.ignored) == ("walk", "forward", 2.0, [])
    assert walk.text == "walk forward"  # the captions say no distance
    assert walk.seconds == pytest.approx(2.0 / WALK_PACE[None])
    assert one("walk 1 metre backwards slowly").seconds == pytest.approx(1.0 / WALK_PACE["slow"])
    assert one("run 5 meters").ignored == ["5 meters"]  # the model's runs keep to the spot: not done, and said
    far = one("walk 20 meters")
    assert far.refused and "'20 meters'" in far.why
    parts = textmotion.interpret("walk forward 3 meters")  # 12 s of walking: two segments of 1.5 m
    assert [(r.kind, r.metres) for r in parts] == [("walk", 1.5), ("walk", 1.5)]


def test_a_distance_is_judged_by_how_far_the_pelvis_goes():
    from textmotion.grounding import ground
    from textmotion.modifiers import DISTANCE_TOLERANCE, travel_failures
    from textmotion.synth import sample_clip

    walk = sample_clip(np.random.default_rng(0), kind="walk", direction=None).motion
    gone = float(ground(walk).root_position[-1, 0])
    assert gone > 0.3
    assert travel_failures(walk, "forward", metres=gone) == []
    assert travel_failures(walk, "forward", metres=gone / (1 - DISTANCE_TOLERANCE) * 1.05)  # too short
    assert travel_failures(walk, "forward", metres=gone / (1 + DISTANCE_TOLERANCE) * 0.95)  # too far
    assert travel_failures(walk, "backward", metres=gone)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_walk_two_meters_goes_two_meters(seed):
    from textmotion.grounding import ground
    from textmotion.modifiers import DISTANCE_TOLERANCE

    (m,) = textmotion.generate("walk forward 2 meters", seed=seed)
    assert m.metadata["checks"]["failed"] == []
    assert abs(float(ground(m).root_position[-1, 0]) - 2.0) <= DISTANCE_TOLERANCE * 2.0


@pytest.mark.parametrize(
    ("text", "direction"),
    [
        ("make your way backwards across the room", "backward"),  # was refused as a turn
        ("go over to the table", None),  # was a row
        ("approach me", None),  # was refused as no movement
    ],
)
def test_going_somewhere_is_a_walk(text, direction):
    r = one(text)
    assert (r.kind, r.direction) == ("walk", direction)
    assert [r.kind for r in textmotion.interpret("go to the window and wave")] == ["walk", "wave"]
    assert one("go into a squat").kind == "squat"


@pytest.mark.parametrize(
    ("text", "kind", "side"),
    [
        ("twist your upper body to the right", "turn", "right"),  # the "right" was dropped: a twist has no side
        ("turn left then right", "twist", None),  # the left was dropped: a turn to the right
        ("twist left and right", "twist", None),
        ("turn to the left", "turn", "left"),
    ],
)
def test_one_side_of_an_action_done_both_ways_is_its_one_sided_kind(text, kind, side):
    r = one(text)
    assert (r.kind, r.side, r.ignored) == (kind, side, [])


def test_a_side_named_of_an_action_with_none_is_named_not_dropped():
    assert one("bow to the left").ignored == ["to the left"]
    assert one("clap with your right hand").ignored == ["with your right hand"]
    assert one("march left right left").ignored == []  # a cadence names both


@pytest.mark.parametrize(
    ("text", "side"),
    [
        ("raise your right arm then your left", "left"),  # "raise your left" was read as a turn
        ("raise your left arm, then the other one", "right"),  # "the other" had no side
        ("stomp your left foot, then the other", "right"),
    ],
)
def test_a_limb_said_again_by_its_side_alone_is_that_limb(text, side):
    first, then = textmotion.interpret(text)
    assert (then.kind, then.side) == (first.kind, side)


def test_the_manner_of_a_forbidden_phrase_is_not_the_action_s():
    assert one("jump three times but not too high").size is None  # was "big", from "high"
    assert one("walk without hurrying").tempo is None  # was "fast", from "hurry"


@pytest.mark.parametrize(
    ("text", "kind", "model_reads"),
    [
        ("someone performs a squat and holds it", "squat", "perform a squat once"),
        ("a person crouches down low and stays there", "squat", "crouch down low once"),
        ("bow and hold it for three seconds", "bow", "bow"),
        ("touch your toes and hold", "touch_toes", "touch your toes"),
    ],
)
def test_the_deepest_pose_asked_to_be_kept_is_read_as_kept(text, kind, model_reads):
    # "and holds it" went to the model, which learnt no holds: the squat came back up
    r = one(text)
    assert (r.kind, r.stays, r.text, r.ignored) == (kind, True, model_reads, [])
    # a pose that stays by itself keeps it; a repeated action has none to keep, and says so
    assert not one("raise your arm and hold it up").stays
    assert one("wave and hold it").ignored == ["and hold it"]


@pytest.mark.parametrize("seed", [0, 1])
def test_a_kept_pose_is_held_at_the_bottom_to_the_end(seed):
    (m,) = textmotion.generate("squat and hold it", seed=seed)
    last = m.positions[-int(m.fps) :]  # the last second
    knees = last[:, [JOINT_INDEX["l_knee_pitch"], JOINT_INDEX["r_knee_pitch"]]]
    assert np.ptp(last, axis=0).max() < 1e-6 and knees.min() >= 1.0, knees[-1]
    assert m.metadata["checks"]["failed"] == []
    (squat,) = textmotion.generate("squat", seed=seed)  # comes back up
    assert squat.positions[-1, JOINT_INDEX["l_knee_pitch"]] < 0.5


@pytest.mark.parametrize(
    ("text", "kind", "tempo", "model_reads"),
    [
        ("a person slowly bends down", "touch_toes", "slow", "bend down slowly"),
        ("a person slowly walks forward", "walk", "slow", "walk forward slowly"),
        ("the person is slowly walking backwards", "walk", "slow", "walk backwards slowly"),
        ("someone quickly claps", "clap", "fast", "clap quickly"),
    ],
)
def test_the_manner_said_before_a_captions_verb_is_kept(text, kind, tempo, model_reads):
    # "slowly" and "quickly" were taken as part of the subject and dropped
    r = one(text)
    assert (r.kind, r.tempo, r.text) == (kind, tempo, model_reads)
    first, second = textmotion.interpret("a man quickly jumps twice and then waves")
    assert (first.kind, first.count, first.tempo, second.kind, second.tempo) == ("jump", 2, "fast", "wave", None)


def test_a_pace_said_alone_as_an_adverb_keeps_the_action_before_it():
    # "then quickly" was a run
    for text, tempos in (
        ("a person claps slowly and then quickly", ["slow", "fast"]),
        ("nod, then slowly", [None, "slow"]),
    ):
        readings = textmotion.interpret(text)
        assert [(r.kind, r.tempo) for r in readings] == [(readings[0].kind, t) for t in tempos], text
        assert readings[0].kind in ("clap", "nod")


def test_a_place_behind_a_persons_head_is_your_head_and_a_look_over_the_shoulder_a_turn_of_the_head():
    # "behind her head" went to the model as "behind you head"; the look over the shoulder was a shrug
    assert one("she puts her hands behind her head").text == "put your hands behind your head"
    assert one("a person holds their arms out in front of them").kind == "point"
    r = one("a person looks over their shoulder")
    assert r.refused and r.reason == "head_turned" and "neck yaw" in r.why


@pytest.mark.parametrize(
    ("text", "kind"),
    [("say goodbye", "wave"), ("a person says hello", "wave"), ("say yes", "nod"), ("give me a high five", "raise")],
)
def test_a_greeting_or_an_answer_said_is_the_gesture_it_is(text, kind):
    # "say goodbye" was refused as no movement, a high five as "no fingers"
    assert one(text).kind == kind
    r = one("say no")
    assert r.refused and "neck yaw" in r.why


def test_an_arm_the_words_forbid_leaves_the_other_to_do_a_one_arm_action():
    # "but not with your right hand" was named as not done, and the wave could be the right hand's
    r = one("wave but not with your right hand")
    assert (r.side, r.holds, r.text) == ("left", BODY_PARTS["right_arm"], "wave with your left hand")
    assert one("point, but not with your left hand").side == "right"
    assert one("clap without using your left hand").refused  # both arms needed


@pytest.mark.parametrize("seed", [0, 1])
def test_the_free_arm_does_it_and_the_forbidden_one_stays_at_rest(seed):
    (m,) = textmotion.generate("wave but not with your right hand", seed=seed)
    right = [JOINT_INDEX[j] for j in BODY_PARTS["right_arm"]]
    assert np.abs(m.positions[:, right]).max() <= 0.05 and m.metadata["checks"]["failed"] == []


def test_a_way_and_a_number_of_steps_said_alone_keep_the_travel_before_it():
    # "backward two steps" was a walk at 51%, 'two steps' not understood
    readings = textmotion.interpret("walk forward four steps and then backward two steps")
    assert [(r.kind, r.count, r.direction) for r in readings] == [("step", 4, "forward"), ("step", 2, "backward")]


def test_the_landing_of_a_jump_is_the_jump_and_turning_to_walk_back_is_refused_across_the_and():
    # 'lands' was named as not understood; "turns to the right and walks back" was a waist turn
    # while walking backwards
    for text in ("the person jumps in the air and lands", "a person hops and comes back down"):
        r = one(text)
        assert (r.kind, r.ignored, r.written) == ("jump", [], text)
    first, back = textmotion.interpret("a person walks forward, turns to the right and walks back")
    assert first.kind == "walk" and back.refused and back.reason == "turning_travel"


@pytest.mark.parametrize(
    ("text", "kinds"),
    [("while walking, wave", ["walk", "wave"]), ("as you march, clap your hands", ["clap", "march"])],
)
def test_what_goes_on_meanwhile_said_first_is_done_at_the_same_time(text, kinds):
    # "while walking, wave" was a walk, then a wave; "as you march" went to the model as "a you march"
    (r,) = textmotion.interpret(text)
    assert sorted(t.kind for t in r.tracks) == kinds


def test_a_word_that_strengthens_a_size_or_tempo_is_read_with_it():
    # 'really' was named as not understood beside the size it strengthens
    for text, size, tempo in (("jump really high", "big", None), ("wave super fast", None, "fast")):
        r = one(text)
        assert (r.size, r.tempo, r.ignored) == (size, tempo, []), text


@pytest.mark.parametrize(
    ("text", "kind", "forbidden"),
    [
        ("instead of waving, nod", "nod", "instead of waving"),  # the wave was done, then the nod
        ("nod instead of waving", "nod", "instead of waving"),  # 'instead' was not understood
        ("run rather than walk", "run", "rather than walk"),
        ("wave, but not too fast", "wave", "but not too fast"),  # "fast" was a run of its own
    ],
)
def test_what_is_done_instead_of_another_is_done_and_the_other_not(text, kind, forbidden):
    (r,) = textmotion.interpret(text)
    assert (r.kind, r.tempo, r.ignored) == (kind, None, []) and any(forbidden in g for g in r.negated), r.negated


def test_a_limb_said_after_now_takes_the_verb_before_it():
    first, second = textmotion.interpret("wave with your right hand, now the left")
    assert [(first.kind, first.side), (second.kind, second.side)] == [("wave", "right"), ("wave", "left")]


def test_a_pronoun_after_a_verb_that_takes_a_thing_is_the_thing_not_the_hand():
    # "catches it" was "catch your right hand": a punch at 95%
    throw, catch = textmotion.interpret("the person throws a ball with their right hand and then catches it")
    assert throw.kind == "throw" and catch.refused and catch.text == "catch it"
    assert textmotion.interpret("raise your left arm and lower it")[1].side == "left"  # an arm verb takes the arm


def test_the_heads_other_way_said_alone_is_a_look_and_a_kick_backwards_says_it_is_not_done():
    # "and then down" was a squat at 78%; "backwards" of a kick was dropped without a word
    up, down = textmotion.interpret("a person looks up and then down")
    assert [(r.kind, r.side) for r in (up, down)] == [("look", "up"), ("look", "down")]
    assert one("a person kicks backwards").ignored == ["backwards"]
    assert one("tilt your head backwards").ignored == []  # the head back looks up


def test_both_arms_asked_of_a_kind_that_moves_no_arm_are_named_as_not_done():
    # "with both hands" was dropped without a word
    assert one("nod with both hands").ignored == ["with both hands"]
    assert one("bow with both arms").ignored == ["with both arms"]
    assert one("clap with both hands").ignored == [] and one("walk with both legs").ignored == []


def test_the_other_limb_said_with_a_count_after_and_takes_the_verb_before_it():
    # the left hand's "once" was a punch; "your right foot twice" a step; the right arm was dropped
    right, left = textmotion.interpret("wave your right hand twice and your left hand once")
    assert [(r.kind, r.side, r.count) for r in (right, left)] == [("wave", "right", 2), ("wave", "left", 1)]
    kicks = textmotion.interpret("kick with your left foot and then your right foot twice")
    assert [(r.kind, r.side, r.count) for r in kicks] == [("kick", "left", 1), ("kick", "right", 2)]
    assert (one("raise your right arm and your left arm").kind, one("raise your right arm and your left arm").side) == (
        "raise",
        "both",
    )
    slow, fast = textmotion.interpret("nod three times slowly then quickly twice")  # "quickly twice" was a box
    assert [(r.kind, r.count, r.tempo) for r in (slow, fast)] == [("nod", 3, "slow"), ("nod", 2, "fast")]


def test_a_length_said_with_in_or_within_is_the_actions_length():
    # "in 5 seconds" was dropped without a word; "in a minute" says when, and is named
    assert (one("clap 3 times in 5 seconds").count, one("clap 3 times in 5 seconds").seconds) == (3, 5.0)
    assert one("nod within 2 seconds").seconds == 2.0 and one("wave in a minute").seconds is None
    assert one("walk for 3 steps").count == 3


def test_a_manner_said_after_and_is_no_second_action_and_keep_it_keeps_the_arms():
    # "gently and slowly": "slowly" was a walk of its own; "keep it raised" a reach up beside the raise
    (r,) = textmotion.interpret("let's see you dance like at a wedding gently and slowly!")
    assert r.kind == "dance" and r.tempo == "slow"
    (raised,) = textmotion.interpret("bring both arms overhead and keep it raised all the way up")
    assert raised.kind == "raise"
    assert textmotion.interpret("jump and do a cartwheel")[1].refused


def test_a_head_turned_to_a_side_is_refused_for_the_neck_not_read_as_going_there():
    # "head to the left" was "walk to the left", refused for sideways travel
    r = one("turn your head to the left")
    assert r.refused and r.reason == "neck_yaw", r
    assert one("head to the door").kind == "walk"


@pytest.mark.parametrize(
    ("text", "phrase"),
    [
        ("sit cross legged", "cross legged"),  # was a sit down, the legs' words dropped
        ("sit down with your legs crossed", "legs crossed"),
        ("walk on your heels", "on your heels"),  # was a tiptoe
    ],
)
def test_crossed_legs_and_the_heels_are_refused_naming_the_phrase(text, phrase):
    r = one(text)
    assert r.refused and phrase in r.why, r


def test_a_length_said_without_for_is_the_actions_length_and_a_rhythm_is_none():
    assert one("pause 2 seconds").seconds == 2.0  # was the default length
    assert textmotion.interpret("wait three seconds then wave")[0].seconds == 3.0
    assert one("nod every two seconds").seconds is None and one("do a second wave").seconds is None


def test_words_of_size_and_several_are_read():
    assert one("wave your arms wildly").size == "big" and one("wave your arms wildly").ignored == []
    assert one("jump lots of times").ignored == []


@pytest.mark.parametrize(
    ("text", "kind", "direction"),
    [
        ("go back", "walk", "backward"),  # was refused as turning around
        ("curtsy", "bow", None),  # was corrected to "curls", a bicep curl
        ("sit up straight", "stand_up", None),  # the posture, not the exercise on the floor
        ("move one arm forward as the other goes back", "swing_arms", None),  # an arm's going back
    ],
)
def test_words_read_as_the_action_they_ask_for(text, kind, direction):
    r = one(text)
    assert (r.kind, r.direction) == (kind, direction) and not r.corrections, r


def test_the_exercises_done_lying_down_are_refused_for_the_floor():
    r = one("do a sit up")  # was a sit down, at 99%
    assert r.refused and r.reason == "on_the_floor" and "sit up" in r.why, r


def test_halves_that_each_read_as_an_action_are_done_where_the_whole_reads_as_none():
    # "lift your arms up and stretch" was refused for abduction, which neither half asks for
    assert [r.kind for r in textmotion.interpret("lift your arms up and stretch")] == ["raise", "reach_up"]


def test_stopping_an_action_forbids_it_and_never_stopping_keeps_it():
    (r,) = textmotion.interpret("stop jumping and sit down")
    assert r.kind == "sit_down" and any("stop jumping" in n for n in r.negated), r
    assert one("never stop waving").kind == "wave"


@pytest.mark.parametrize(
    ("text", "part"),
    [("squat, but keep your back straight", "waist"), ("punch but keep your feet planted", "legs")],
)
def test_a_body_part_kept_straight_or_planted_is_held(text, part):
    (r,) = textmotion.interpret(text)  # the back was a twist of its own, 'planted' refused
    assert set(BODY_PARTS[part]) <= set(r.holds), r


def test_arms_crossed_as_the_legs_act_are_crossed_at_the_same_time():
    (r,) = textmotion.interpret("squat with your arms crossed")  # was refused for the hips
    assert [t.kind for t in r.tracks] == ["squat", "cross_arms"], r


def test_a_hop_on_one_foot_is_refused_by_name_and_standing_on_one_foot_is_not():
    r = one("someone hops on their left foot")  # was a step with the left foot
    assert r.refused and "hop on your left foot" in r.why, r
    assert one("hop on one foot and hold").kind == "balance"


def test_what_was_done_with_one_limb_is_done_with_the_other_said_alone():
    readings = textmotion.interpret("a person performs a kick with the left leg then the right leg")
    assert [(r.kind, r.side) for r in readings] == [("kick", "left"), ("kick", "right")]  # was a balance


def test_the_heads_other_way_said_with_a_count_is_a_look():
    assert [r.kind for r in textmotion.interpret("look up then down twice")] == ["look", "look"]  # was a squat


def test_one_way_then_the_other_of_one_kind_is_done_in_turn():
    readings = textmotion.interpret("take two steps forward and one step back")  # was two steps back
    assert [(r.kind, r.count, r.direction) for r in readings] == [("step", 2, "forward"), ("step", 1, "backward")]


def test_a_distance_names_no_kind_and_two_verbs_of_one_limb_share_it():
    r = one("walk back 2 meters")  # was a toe touch, the distance not understood
    assert (r.kind, r.direction, r.metres) == ("walk", "backward", 2.0), r
    both = textmotion.interpret("raise and lower your right arm")  # "raise" alone was a rise onto the toes
    assert [(r.kind, r.side) for r in both] == [("raise", "right"), ("lower", "right")]


def test_half_speed_and_a_brisk_pace_are_tempi():
    assert one("wave at half speed").tempo == "slow" and one("walk at a brisk pace").tempo == "fast"


@pytest.mark.parametrize(
    ("text", "kind", "count"),
    [
        ("jump jump jump", "jump", 3),  # a verb said again and again: was one jump
        ("perform three consecutive jumps", "jump", 3),  # a word between the number and its noun
        ("hello", "wave", None),  # a greeting said alone: was refused as no movement
        ("the robot should wave its left hand", "wave", None),
        ("execute a bow", "bow", 1),
    ],
)
def test_a_request_said_as_people_type_it_is_read(text, kind, count):
    r = one(text)
    assert (r.kind, r.count, r.ignored) == (kind, count, []), r


def test_a_speed_is_named_as_not_done_and_no_distance():
    r = one("walk forward at 0.5 m/s")  # was a walk of 0.5 m
    assert r.metres is None and r.ignored == ["at 0.5 m/s"], r


@pytest.mark.parametrize(
    ("typed", "meant"),
    [
        ("hop in plaace", "hop in place"),  # not "palace": a swap is read as a common word
        ("do a sinle curl", "do a single curl"),  # not "sidle", a word only a refusal reads
        ("nod up and odwn", "nod up and down"),  # was "own"
    ],
)
def test_a_swap_is_read_as_a_common_word(typed, meant):
    assert read(typed).text == meant


@pytest.mark.parametrize(
    ("text", "kinds"),
    [
        ("start with a wave and end with a bow", ["wave", "bow"]),  # was at the same time
        ("first clap, second wave, third bow", ["clap", "wave", "bow"]),  # 'third' was not understood
        ("wave, and when you're done, bow", ["wave", "bow"]),
    ],
)
def test_the_words_that_order_a_sequence_are_read(text, kinds):
    readings = textmotion.interpret(text)
    assert [r.kind for r in readings] == kinds and not any(r.ignored for r in readings), readings


def test_an_end_left_open_is_named_and_the_action_done():
    r = one("wave until I say stop")  # was standing still, the wave dropped
    assert r.kind == "wave" and r.ignored == ["until I say stop"], r


def test_an_arm_out_to_the_side_is_refused_for_abduction_and_a_cheer_with_arms_up_raises_them():
    r = one("a person holds their left arm out to the side")  # was a point
    assert r.refused and r.reason == "arm_to_the_side" and "arm out to the side" in r.why, r
    assert one("a person cheers with both arms up").kind == "raise"  # was a hug
    assert one("a person mimics drinking water").ignored == []


def test_hips_circled_are_refused_by_name():
    r = one("hula hoop")  # was a throw at 51%
    assert r.refused and "hula hoop" in r.why, r


@pytest.mark.parametrize(
    ("text", "sides"),
    [
        ("stomp each foot twice", ["left", "right"]),  # was one stomp, no side
        ("raise one arm then the other", ["right", "left"]),  # the other was a reach up
    ],
)
def test_each_limb_and_one_then_the_other_are_done_in_turn(text, sides):
    assert [r.side for r in textmotion.interpret(text)] == sides


@pytest.mark.parametrize("text", ["no squats", "zero jumps"])
def test_no_of_a_counted_action_forbids_it(text):
    r = one(text)  # "no squats" was a squat
    assert r.refused and r.negated, r


def test_over_and_over_is_repetition_not_a_wave_over():
    assert one("wave over and over").kind == "wave"  # was a beckon


@pytest.mark.parametrize(
    ("text", "kind", "side"),
    [
        ("arms out in front", "point", "both"),  # was refused for abduction
        ("arms by your sides", "lower", "both"),  # ... and so was this
        ("bring your chin to your chest", "look", "down"),  # was a look up
        ("bend your head forward", "look", "down"),  # was refused for the neck's yaw
    ],
)
def test_the_arms_and_the_head_said_by_where_they_go_are_read(text, kind, side):
    r = one(text)
    assert (r.kind, r.side) == (kind, side), r


@pytest.mark.parametrize(
    ("text", "kind", "side"),
    [
        ("raise the left", "raise", "left"),  # was a turn to the left
        ("lower the right one", "lower", "right"),
        ("wave with your other hand", "wave", "left"),  # the arm not done by default ("other" was dropped)
    ],
)
def test_a_side_said_alone_after_an_arms_verb_is_that_arm(text, kind, side):
    r = one(text)
    assert (r.kind, r.side) == (kind, side), r


def test_the_end_of_a_sentence_and_an_ampersand_part_actions():
    # "wave!!! nod??? bow..." was the nod alone, at 65%; "wave & nod" too
    assert [r.kind for r in textmotion.interpret("wave!!! nod??? bow...")] == ["wave", "nod", "bow"]
    assert [t.kind for t in one("wave & nod").tracks] == ["wave", "nod"]


def test_no_repetitions_and_a_fraction_of_one_are_not_done():
    zero = one("jump 0 times")  # was a jump, the count dropped
    assert zero.refused and zero.negated, zero
    half = one("jump 1.5 times")  # was five jumps
    assert half.count != 5 and half.ignored == ["1.5 times"], half


@pytest.mark.parametrize("text", ["don't move your arms while you walk", "walk while not moving your arms"])
def test_a_hold_said_with_while_holds_the_joints_of_the_action_said_with_it(text):
    r = one(text)  # the first was refused as only forbidding, the second dropped the hold
    assert r.kind == "walk" and set(BODY_PARTS["arms"]) <= set(r.holds), r


def test_the_knees_straightened_after_a_bend_end_it_and_sitting_on_the_floor_is_refused():
    (bend,) = textmotion.interpret("a person bends their knees and then straightens them")  # 'them' was a twist
    assert bend.kind == "squat", bend
    floor = one("a person sits on the floor")  # was refused as flips and handstands
    assert floor.refused and "1.2 rad" in floor.why, floor


@pytest.mark.parametrize(
    ("text", "kinds"),
    [
        ("could you please, if you don't mind, wave at me", ["wave"]),  # the politeness was refused
        ("hey there robot, how about you do a little dance for me?", ["dance"]),  # the greeting was a wave
        ("hello robot, nod twice", ["nod"]),
    ],
)
def test_politeness_and_a_greeting_before_a_request_are_of_the_request(text, kinds):
    assert [r.kind for r in textmotion.interpret(text)] == kinds


def test_a_couple_without_of_is_two():
    assert one("maybe nod a couple times").count == 2  # the count was dropped


def test_an_angle_is_named_and_a_joint_named_as_the_robot_names_it_is_left_to_a_script():
    r = one("raise the right arm by 30 degrees")  # the angle was dropped
    assert (r.kind, r.side, r.ignored) == ("raise", "right", ["by 30 degrees"]), r
    joint = one("move r_shoulder_pitch to -1.5")  # was a throw
    assert joint.refused and "textmotion script" in joint.why, joint


@pytest.mark.parametrize(
    "text", ["a person squats down and stands up three times", "squat down, then stand up 3 times"]
)
def test_standing_up_as_often_as_a_bend_is_the_bends_count(text):
    (r,) = textmotion.interpret(text)  # was one squat, the count dropped
    assert (r.kind, r.count) == ("squat", 3), r


def test_a_way_said_alone_with_a_count_keeps_the_travel_before_it():
    readings = textmotion.interpret("jump forward twice then backward twice")  # 'backward twice' was a twist
    assert [(r.kind, r.count, r.direction) for r in readings] == [("jump", 2, "forward"), ("jump", 2, "backward")]


@pytest.mark.parametrize(
    ("text", "kind"), [("a person is cheering for their team", "clap"), ("a person peers into the distance", "look")]
)
def test_a_cheer_for_a_team_is_applause_and_peering_a_look(text, kind):
    assert one(text).kind == kind  # refused as no movement; a beckon


def test_a_role_said_before_the_request_is_of_the_request():
    assert [r.kind for r in textmotion.interpret("you are a soldier, salute")] == ["salute"]  # was refused


def test_a_pronoun_takes_a_misspelt_limb_as_it_was_meant():
    # "lower it" was a lunge: the misspelt limb before it was found nowhere
    readings = textmotion.interpret("raise ur rigth arm and then lower it")
    assert [(r.kind, r.side) for r in readings] == [("raise", "right"), ("lower", "right")]
