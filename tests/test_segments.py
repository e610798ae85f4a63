"""The splitter on a table of prompts as people write them: where a prompt splits into segments
(one action each, in order) and where it does not (address words, politeness, a lone "and")."""

import pytest

TABLE = [
    ("wave goodbye", ["wave goodbye"]),
    ("robot, wave hello", ["robot, wave hello"]),
    ("wave goodbye, please", ["wave goodbye, please"]),
    (
        "take three steps forward, leading with your left foot",
        ["take three steps forward, leading with your left foot"],
    ),
    ("row the boat, using both arms, then nod", ["row the boat, using both arms", "nod"]),
    (
        "give me a little wave with your left hand, three times",
        ["give me a little wave with your left hand, three times"],
    ),
    ("nod, twice, then bow, slowly", ["nod, twice", "bow, slowly"]),
    ("please, nod", ["please, nod"]),
    ("come on, dance with me", ["come on, dance with me"]),  # was a segment of its own, idle at 48%
    ("nod, wave, and clap", ["nod", "wave", "clap"]),  # a list's last "and" is no word of the clap's
    ("wave your left hand, then your right", ["wave your left hand", "wave your right hand"]),
    ("a man waves his left hand then his right hand", ["a man waves his left hand", "waves his right hand"]),
    ("okay robot, nod, then bow for me", ["okay robot, nod", "bow for me"]),
    ("raise both arms, and finally look down", ["raise both arms", "look down"]),
    (
        "raise your right arm, then step forward with the left foot, then lower it",
        ["raise your right arm", "step forward with the left foot", "lower your right arm"],
    ),
    ("wave with your left hand, then nod", ["wave with your left hand", "nod"]),
    ("squat, then jump", ["squat", "jump"]),
    # a return that only finishes the bend, and a turn the other way, are one action (caption templates)
    ("crouch low then come up", ["crouch low then come up"]),
    ("go ahead and crouch low then come up with speed", ["go ahead and crouch low then come up with speed"]),
    ("squat down low then rise", ["squat down low then rise"]),
    ("bend both knees and sink down then stand", ["bend both knees and sink down then stand"]),
    ("turn left then right then left", ["turn left then right then left"]),
    ("sit down then rise", ["sit down", "rise"]),
    ("squat, then stand up", ["squat", "stand up"]),
    ("squat and then jump", ["squat", "jump"]),
    ("first squat, then jump", ["squat", "jump"]),
    ("first, sit down; then stand up", ["sit down", "stand up"]),
    ("sit down. then stand up", ["sit down", "stand up"]),
    ("wave; after that, sit down", ["wave", "sit down"]),
    ("clap your hands, after that bow", ["clap your hands", "bow"]),
    ("bow, afterwards wave", ["bow", "wave"]),
    ("nod, next bow, finally wave", ["nod", "bow", "wave"]),
    ("march in place followed by a jump", ["march in place", "a jump"]),
    ("turn to the left, then turn to the right", ["turn to the left", "turn to the right"]),
    (
        "kick with your right foot and then punch with your left hand",
        ["kick with your right foot", "punch with your left hand"],
    ),
    (
        "raise your left arm, then wave it, then lower it",
        ["raise your left arm", "wave your left arm", "lower your left arm"],
    ),
    ("lift your right leg, then lower it", ["lift your right leg", "lower your right leg"]),
    ("raise both arms, then lower them", ["raise both arms", "lower both arms"]),
    (
        "step forward with your left foot, then kick with it",
        ["step forward with your left foot", "kick with your left foot"],
    ),
    ("could you wave, then nod?", ["could you wave", "nod?"]),
    ("robot, please salute, then cross your arms", ["robot, please salute", "cross your arms"]),
    ("hey robot, dance", ["hey robot, dance"]),
    ("now, jump", ["now, jump"]),
    ("jump, now", ["jump, now"]),
    ("wave, for me", ["wave, for me"]),
    ("thanks, wave goodbye", ["thanks, wave goodbye"]),
    ("wave goodbye, thank you", ["wave goodbye, thank you"]),
    ("go ahead, take a bow", ["go ahead, take a bow"]),
    ("nod, nod, nod", ["nod", "nod", "nod"]),
    ("wave, nod", ["wave", "nod"]),
    ("wave; nod; bow", ["wave", "nod", "bow"]),
    (
        "punch with your right hand, then punch with your left hand, then box",
        ["punch with your right hand", "punch with your left hand", "box"],
    ),
    (
        "sit down, then stand up, then walk forward, then wave goodbye",
        ["sit down", "stand up", "walk forward", "wave goodbye"],
    ),
    ("look up then look down", ["look up", "look down"]),
    ("walk forward and then stop", ["walk forward", "stop"]),
    ("run in place, then stand still", ["run in place", "stand still"]),
    ("take a seat, then get up", ["take a seat", "get up"]),
    ("do three squats, then two jumps", ["do three squats", "two jumps"]),
    ("nod twice, then bow once", ["nod twice", "bow once"]),
    ("wave with your right hand three times, then clap", ["wave with your right hand three times", "clap"]),
    (
        "drink from a cup with your right hand, then scratch your head with your left hand",
        ["drink from a cup with your right hand", "scratch your head with your left hand"],
    ),
    ("throw a ball, then point at it", ["throw a ball", "point at it"]),
    ("row the boat, then push the box away", ["row the boat", "push the box away"]),
    ("stomp your left foot, then tap your right foot", ["stomp your left foot", "tap your right foot"]),
    ("stand on your toes, then touch your toes", ["stand on your toes", "touch your toes"]),
    ("give me a hug, then bounce up and down", ["give me a hug", "bounce up and down"]),
    ("lunge forward with your left leg, then stand still", ["lunge forward with your left leg", "stand still"]),
    ("twist your torso, then dance", ["twist your torso", "dance"]),
    ("reach for the sky, then lower your arms", ["reach for the sky", "lower your arms"]),
    ("balance on your left leg, then squat", ["balance on your left leg", "squat"]),
    ("swing your arms, then march", ["swing your arms", "march"]),
    ("walk while waving", ["walk while waving"]),
    ("march and clap at the same time, then bow", ["march and clap at the same time", "bow"]),
    ("nod as you walk, then sit down", ["nod as you walk", "sit down"]),
    ("jump as high as you can, then squat", ["jump as high as you can", "squat"]),
    ("wave, then make me a sandwich", ["wave", "make me a sandwich"]),
    ("clap; and then bow", ["clap", "bow"]),
    ("bend your knees and squat", ["bend your knees and squat"]),
    ("walk and swing your arms", ["walk and swing your arms at the same time"]),  # legs and arms
    # "after" and "before" say the order, whichever clause is said first (the wave was dropped)
    ("bow after you wave", ["wave", "bow"]),
    ("before jumping, squat", ["squat", "jumping"]),  # was a jump, then the squat
    ("wave before you bow", ["wave", "bow"]),
    ("a person bows after waving", ["waving", "a person bows"]),
    # a list's last two items are its items too, one after the other (not at the same time)
    ("wave, nod and bow", ["wave", "nod", "bow"]),
    ("walk forward, turn and walk back", ["walk forward", "turn and walk back"]),  # refused across the "and"
    # "once more", "do it again": the action before, again, as often as said
    ("wave twice, then once more", ["wave twice", "wave once"]),
    ("jump, then two more times", ["jump", "jump two times"]),
    ("nod, then do it again", ["nod", "nod"]),
]


@pytest.fixture(scope="module")
def model():
    from textmotion.api import default_model

    return default_model()


def test_the_table_has_sixty_prompts():
    assert len(TABLE) >= 60


@pytest.mark.parametrize("prompt, segments", TABLE, ids=[p for p, _ in TABLE])
def test_prompts_split_where_clauses_do(model, prompt, segments):
    assert model.segments(prompt) == segments


@pytest.mark.parametrize("prompt", ["wave goodbye", "nod twice please", "wave hello, then nod", "wave, then wave"])
def test_each_segment_is_classified_once(model, monkeypatch, prompt):
    from textmotion.understanding.classifier import KindClassifier

    rows = []
    probabilities = KindClassifier.probabilities
    monkeypatch.setattr(KindClassifier, "probabilities", lambda self, p: rows.append(len(p)) or probabilities(self, p))
    plan = model.plan(prompt)
    assert sum(rows) <= len(plan.readings)  # the segmentation's reading of a piece is the segment's
    if len(plan.readings) == 2:
        assert plan.readings[0] is not plan.readings[1]  # a segment said twice is two readings
