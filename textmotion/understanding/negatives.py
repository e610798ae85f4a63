"""Prompts textmotion must refuse, by reason, for training and testing the refusal.

Each reason names what this 14-joint body lacks (or that the words name no motion at all), and
``REASONS`` says it to the user. The last ``HELD_OUT`` phrasings of each reason never train the
detector: they measure how well refusal generalises. Gibberish and emoji are drawn at random
(``gibberish``) on top of the written ones.
"""

from __future__ import annotations

import numpy as np

HELD_OUT = 8

REASONS: dict[str, str] = {
    "neck_yaw": "this robot's neck only pitches (nods and looks up or down): it has no neck yaw to shake or turn the head",
    "shoulder_elevation": "this robot has no shoulder elevation: it cannot shrug",
    "shoulder_abduction": "the shoulders only pitch and twist: there is no abduction to raise the arms out to the sides",
    "hands": "this robot has no fingers and no wrists",
    "hip_abduction": "the hips only pitch: there is no hip roll or abduction for splits, side steps or leg raises to the side",
    "spin": "the waist turns at most 45 degrees either way and the feet cannot pivot: no spins or turning around",
    "acrobatics": "flips, handstands, cartwheels, lying down and crawling are beyond this body",
    "not_an_action": "the words name no movement this robot can make",
}

NEGATIVES: dict[str, list[str]] = {
    "neck_yaw": [
        "look to the side with only your head", "turn your head sideways", "glance left with just your eyes and head", "look right by turning your neck", "rotate your head to the right", "shake your head side to side", "twist your head left", "turn just your head, not your body", "move your head from side to side", "look over your shoulder by turning your neck",
        "shake your head", "shake your head no", "say no with your head", "shake your head from side to side",
        "turn your head to the left", "turn your head right", "look over your shoulder with just your head",
        "rotate your head", "shake your head in disbelief", "turn your head side to side", "swivel your head",
        "roll your neck", "do neck rolls", "tilt your head sideways", "tilt your head to the side", "shake no",
        "disagree by shaking your head", "turn only your head to look left", "head shake", "wobble your head",
        "move your head left and right", "twist your neck", "shake your head like a dog", "say nope with your head",
        "rotate your neck in a circle", "circle your head", "look left without turning your body",
        "give a head shake", "tilt your ear to your shoulder", "shake your head to say no", "turn your head around",
        "shake your head slowly", "swing your head left to right",
    ],
    "shoulder_elevation": [
        "shrug once", "lift both shoulders", "raise your shoulders and drop them", "shrug your right shoulder", "make a shrugging gesture", "hike your shoulders up",
        "shrug", "shrug your shoulders", "give a shrug", "shrug like you don't know", "raise your shoulders",
        "lift your shoulders up to your ears", "shrug it off", "do shoulder shrugs", "shrug and say whatever",
        "hunch your shoulders", "roll your shoulders", "do shoulder rolls", "pull your shoulders up", "i don't know, shrug",
        "shrug with both shoulders", "elevate your shoulders", "bring your shoulders up and down", "do a shoulder shrug",
        "shrug in confusion", "give me a shrug", "shrug your left shoulder", "circle your shoulders",
        "shrug as if you don't care", "raise your shoulders toward your ears",
    ],
    "shoulder_abduction": [
        "raise your arms sideways", "lift your arm sideways", "lift your arms out to your sides", "arms out sideways", "do side arm raises", "raise your left arm to the side", "raise your right arm out sideways", "stretch your arms sideways", "lift both arms laterally", "hold your arms straight out at your sides", "make a cross with your body", "put your arms out like wings", "lateral raise with dumbbells", "do a side raise", "arms wide open to the sides", "raise your arms to shoulder height at your sides",
        "do jumping jacks", "do a jumping jack", "raise your arms out to the sides", "stretch your arms out to the sides",
        "make a t pose", "do a t-pose", "hold your arms out sideways", "flap your arms like a bird", "flap your wings",
        "be an airplane", "spread your arms wide", "do lateral raises", "raise your arm out to the side",
        "make a star shape", "do star jumps", "arms out to the side", "fly like an eagle with your arms out",
        "wave your arms above your head in a big arc sideways", "do arm circles out to the sides", "make a y with your arms",
        "do the ymca", "stretch your arms out wide like a cross", "flap your elbows like a chicken",
        "do the chicken dance", "lift your arms sideways to shoulder height", "open your arms wide to the sides",
        "make snow angels", "raise both arms sideways", "spread your wings", "hold your arms out like a scarecrow",
        "do a lateral arm raise", "jumping jacks",
    ],
    "hands": [
        "clench your hand", "wiggle your toes", "rub your palms", "give two thumbs up", "make a heart with your hands", "flex your fingers", "twist your wrist", "wave your fingers goodbye", "point with your thumb", "grip the handle", "crack your knuckles", "hold a pencil", "pinch something", "make a rock sign",
        "wiggle your fingers", "give a thumbs up", "thumbs up", "make a peace sign", "snap your fingers",
        "make a fist", "open and close your hands", "count on your fingers", "point with your index finger only",
        "rotate your wrists", "flick your wrist", "cross your fingers", "give me a high five", "shake my hand",
        "wave your fingers", "play the piano", "type on a keyboard", "write your name", "pick up the pen",
        "grab the cup", "hold my hand", "tie your shoelaces", "button your shirt", "make the ok sign",
        "give the middle finger", "twirl your fingers", "drum your fingers on the table", "play the guitar",
        "use chopsticks", "turn the doorknob", "unscrew the bottle cap", "shuffle the cards", "knit a scarf",
        "text on your phone", "do jazz hands", "make shadow puppets", "show me five fingers", "rub your hands together",
        "clench your fists", "spread your fingers", "circle your wrists", "do finger guns",
    ],
    "hip_abduction": [
        "step to the left", "step to your right", "take a side step", "step sideways to the right", "slide sideways", "shuffle to the left", "move to the side", "step out to the side", "sidestep", "lunge to the side", "side lunges", "spread your feet apart", "widen your stance", "raise your leg sideways", "do a side leg raise", "do a straddle",
        "do the splits", "do a split", "step to the side", "side step to the left", "take a step sideways",
        "shuffle sideways", "do a side lunge", "lift your leg out to the side", "kick to the side", "do a side kick",
        "spread your legs wide", "stand with your feet wide apart", "do a sumo squat", "step to the right",
        "slide to the left", "do the grapevine", "walk sideways like a crab", "do leg raises to the side",
        "do hip circles", "swing your leg out sideways", "cross your legs", "sidestep the puddle", "do the electric slide",
        "rotate your hips in a circle", "do a hula hoop", "move sideways", "strafe left", "step left",
        "do a lateral lunge", "open your legs wide", "side shuffle", "stand with your legs crossed",
    ],
    "spin": [
        "rotate your whole body around", "turn around in place", "spin around in place", "do a turn on the spot", "revolve in a circle", "turn 360", "turn to face backwards", "make a full circle turn", "spin left", "pivot all the way around",
        "spin around", "turn around", "do a full turn", "spin in a circle", "do a pirouette", "turn your back to me",
        "face the other way", "turn around and face the wall", "spin like a top", "rotate 360 degrees",
        "do a 180", "turn all the way around", "twirl", "twirl around", "do a spin", "spin on the spot",
        "turn your back", "about face", "turn to face behind you", "spin three times",
        "do a full rotation", "spin like a ballerina", "whirl around", "turn in a full circle", "rotate in place",
        "spin like a dervish", "turn around twice", "face backwards", "turn around completely",
    ],
    "acrobatics": [
        "get on all fours", "go down on your hands and knees", "crawl like a baby", "lie down on the ground", "do a back arch", "arch your back backwards", "do a wheel pose", "bend over backwards", "do a flip", "do a bridge", "lie flat", "sit on the floor cross legged", "kneel on one knee", "go down on one knee", "do a handspring", "do a roll",
        "do a backflip", "do a front flip", "do a cartwheel", "do a handstand", "stand on your head", "do a somersault",
        "lie down", "lie on the floor", "lie on your back", "crawl", "crawl on the floor", "roll over",
        "do push ups", "do a push up", "do sit ups", "do a plank", "do a burpee", "do burpees", "do a headstand",
        "kneel down", "get on your knees", "kneel", "fall down", "play dead", "do a forward roll", "roll on the ground",
        "do a breakdance spin", "do the worm", "do a round off", "climb the wall", "climb a ladder", "fly",
        "levitate", "swim underwater", "ride a bike", "skate", "ski down the hill", "do a moonwalk",
        "get down on all fours", "crouch on all fours", "lie on your stomach", "do a back bend", "bridge pose",
    ],
    "not_an_action": [
        "what's the capital of france", "i am hungry", "it is raining", "the sky is blue", "happy birthday", "please help me", "stop talking", "turn off the tv", "charge your battery", "update your software", "hello world", "xyz", "nothing", "do it", "yes please", "no thanks", "okay then", "uh", "lol",
        "make me a sandwich", "what is the weather today", "tell me a joke", "hello", "how are you", "what time is it",
        "asdf qwer", "the quick brown fox", "banana", "i like pizza", "who are you", "what is your name",
        "turn on the lights", "play some music", "call my mom", "order a pizza", "clean the room", "do my homework",
        "open the fridge", "calculate two plus two", "sing a song", "tell me a story", "what's up", "thank you",
        "good morning", "goodnight", "the cat sat on the mat", "this is a sentence", "blue", "purple monkey dishwasher",
        "solve world hunger", "write an email", "book a flight", "translate this", "search the web", "lorem ipsum dolor",
        "42", "123456", "yes or no", "maybe", "nothing at all please", "be happy", "think about life", "dream",
        "remember my birthday", "feel sad", "be smart", "learn french", "cook dinner", "drive the car", "wash the dishes",
        "vacuum the floor", "fold the laundry", "make coffee", "feed the cat", "water the plants", "read a book",
        "watch tv", "go to sleep", "wake up", "eat an apple", "smell the flowers", "listen to music", "count to ten",
        "speak louder", "whistle", "laugh", "cry", "smile", "blink", "wink", "frown", "sneeze", "cough", "yawn",
        "breathe deeply", "stick out your tongue", "close your eyes", "open your mouth", "raise your eyebrows",
        "the meeting is at noon", "my name is bob", "where is the station", "how much does it cost", "ok", "hmm",
        "zxcv bnm", "qwertyuiop", "jkl jkl", "blah blah blah", "abc", "test", "foo bar", "???", "...",
    ],
}

_KEYBOARD = "qwertyuiopasdfghjklzxcvbnm"
_EMOJI = ["\U0001f600", "\U0001f44b", "\U0001f483", "\U0001f64f", "\U0001f525", "\u2764\ufe0f", "\U0001f680", "\U0001f44d",
          "\U0001f916", "\U0001f602", "\U0001f37a", "\U0001f3c3", "\U0001f938", "\u2728", "\U0001f389"]


def gibberish(rng: np.random.Generator, n: int) -> list[str]:
    """Keyboard mashes, random letter strings and emoji strings: no words at all."""
    out = []
    for _ in range(n):
        kind = rng.integers(3)
        if kind == 0:
            words = ["".join(rng.choice(list(_KEYBOARD), size=rng.integers(2, 9))) for _ in range(rng.integers(1, 4))]
            out.append(" ".join(words))
        elif kind == 1:
            start = int(rng.integers(0, len(_KEYBOARD) - 4))
            out.append(_KEYBOARD[start:start + int(rng.integers(3, 8))] * int(rng.integers(1, 3)))
        else:
            out.append(" ".join(str(e) for e in rng.choice(_EMOJI, size=rng.integers(1, 4))))
    return out


def split(reason: str, part: str) -> list[str]:
    """The training (``part="train"``) or held-out phrasings of one reason."""
    phrases = NEGATIVES[reason]
    return phrases[:-HELD_OUT] if part == "train" else phrases[-HELD_OUT:]
