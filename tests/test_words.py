"""The modifier words read by rule: counts in words, digits and noun forms."""

import pytest

from textmotion import words


@pytest.mark.parametrize(
    "text, count",
    [
        ("nod twice", 2),
        ("clap 4 times", 4),
        ("do three squats", 3),
        ("give a couple of claps", 2),
        ("five jabs with your left hand", 5),
        ("two more jumps", 2),
        ("could you give me four big claps", 4),
        ("do 3 jumping squats", 3),
        ("throw two quick left jabs", 2),
        ("take one big step forward", 1),
        ("wave a few times", None),
        ("stand on one leg and squat", None),
        ("wave with one hand", None),
        ("raise two arms", None),
        ("jump 20 times", 20),
        ("clap a dozen times", 12),
        ("nod half a dozen times", 6),  # was 12
        ("do 2 sets of 3 squats", 6),  # was 3, 'sets' not understood
        ("three sets of five jumps", 15),
        ("do one hundred jumps", 100),
        ("put your right foot one step in front of the other 5 times", 5),
        ("take one step back four times", 4),
    ],
)
def test_counts_are_read_in_words_digits_and_noun_forms(text, count):
    assert words.count(text) == count


@pytest.mark.parametrize(
    ("text", "phrase", "seconds"),
    [
        ("march in place for 5 seconds", "for 5 seconds", 5.0),
        ("wave for a second", "for a second", 1.0),
        ("nod for ten secs", "for ten secs", 10.0),
        ("clap for 2.5 s", "for 2.5 s", 2.5),
        ("hold it for half a minute", "for half a minute", 30.0),
        ("balance on one leg for a few seconds", "for a few seconds", 3.0),
    ],
)
def test_a_length_said_in_words_is_read_in_seconds(text, phrase, seconds):
    assert words.length(text) == (phrase, seconds)
    assert phrase not in words.without_length(text)


@pytest.mark.parametrize("text", ["jump for joy", "walk forward", "wave 5 times", "step forward for me"])
def test_words_that_say_no_length_read_none(text):
    assert words.length(text) is None and words.without_length(text) == text


@pytest.mark.parametrize(
    ("text", "way"),
    [
        ("back away from the door", "backward"),
        ("back off", "backward"),
        ("backpedal", "backward"),
        ("walk rearward", "backward"),
        ("take a pace back", "backward"),
        ("step your left leg back", "backward"),
        ("step your right foot out behind you", "backward"),
        ("reverse your steps", "backward"),
        ("walk back to the door", "forward"),  # a return, not a walk backwards
        ("walk back towards the wall", "forward"),
        ("swing your leg back and forth", None),
        ("put your foot back down", None),
    ],
)
def test_the_ways_of_saying_backwards_are_read_as_backwards(text, way):
    assert words.direction(text) == way


@pytest.mark.parametrize(
    "text, said",
    [
        ("wave", "wave with your right hand"),
        ("raise your arm", "raise your right arm"),
        ("wave goodbye twice", "wave goodbye with your right hand twice"),
        ("punch quickly 3 times", "punch with your right hand quickly 3 times"),
        ("drink from a cup!", "drink from a cup with your right hand!"),
    ],
)
def test_a_one_arm_action_is_said_of_the_right_arm_where_the_captions_put_a_side(text, said):
    assert words.on_the_side(text, "right") == said
