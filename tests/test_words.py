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
        ("do one hundred jumps", 100),
    ],
)
def test_counts_are_read_in_words_digits_and_noun_forms(text, count):
    assert words.count(text) == count
