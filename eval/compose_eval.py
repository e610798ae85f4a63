"""Sequences, simultaneous actions, counts, tempo and amplitude through the model (a benchmark).

    python eval/compose_eval.py [--samples 5] [--count-samples 10] [--out eval/results/compose.md]

* Sequences (2-4 segments): each segment is judged by its kind's rule checks on its own frames.
* Simultaneous actions ("walk while waving"): each track by its kind's checks, where a check's
  conditions on joints another track owns are left out (a walk's "arms swing opposite to the
  legs" while the right arm waves; a clap's "hips move little" while the legs march).
* Seams: every frame-to-frame step of the composed clip before the joint-limit projection within
  the velocity limits.
* Counts: N = 1..5 in words, digits and noun forms for every repeating kind, at the predicted
  duration and at a longer 10 s clip, counted by the semantics' repetition counters.
* Tempo ("wave slowly" slower than "wave quickly") and amplitude ("nod slightly" smaller than
  "nod deeply").
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from textmotion import atomic, choice, semantics
from textmotion.api import TextMotionModel
from textmotion.motion import Motion
from textmotion.robot import VELOCITY_LIMIT

SEQUENCES = [
    (
        "raise your right arm, then step forward with the left foot, then lower it",
        [("raise", "right"), ("step", "left"), ("lower", "right")],
    ),
    ("wave with your left hand, then nod", [("wave", "left"), ("nod", None)]),
    ("turn to the left, then turn to the right", [("turn", "left"), ("turn", "right")]),
    ("squat, then jump", [("squat", None), ("jump", None)]),
    ("raise both arms; after that clap your hands", [("raise", "both"), ("clap", None)]),
    ("kick with your right foot and then punch with your left hand", [("kick", "right"), ("punch", "left")]),
    ("sit down, then stand up", [("sit_down", None), ("stand_up", None)]),
    ("salute with your right hand, then bow", [("salute", "right"), ("bow", None)]),
    ("robot, wave hello, then take a bow", [("wave", None), ("bow", None)]),
    ("first march in place, then run in place", [("march", None), ("run", None)]),
    ("cross your arms, then nod", [("cross_arms", None), ("nod", None)]),
    (
        "drink from a cup with your right hand, then scratch your head with your left hand",
        [("drink", "right"), ("scratch_head", "left")],
    ),
    (
        "throw a ball with your right hand, then point forward with your right hand",
        [("throw", "right"), ("point", "right")],
    ),
    ("do some boxing, then swim", [("box", None), ("swim", None)]),
    ("row the boat, then push the box away", [("row", None), ("push", None)]),
    ("stomp your left foot, then tap your right foot", [("stomp", "left"), ("tap_foot", "right")]),
    ("stand on your toes, then touch your toes", [("tiptoe", None), ("touch_toes", None)]),
    (
        "do bicep curls with your left arm, then beckon with your right hand",
        [("bicep_curl", "left"), ("beckon", "right")],
    ),
    ("give me a hug, then bounce up and down", [("hug", None), ("bounce", None)]),
    ("lunge forward with your left leg, then stand still", [("lunge", "left"), ("idle", None)]),
    ("look up, then look down", [("look", "up"), ("look", "down")]),
    ("walk forward, then wave goodbye with your right hand", [("walk", None), ("wave", "right")]),
    ("twist your torso, then dance", [("twist", None), ("dance", None)]),
    ("reach for the sky, then lower your arms", [("reach_up", None), ("lower", "both")]),
    ("balance on your left leg, then squat", [("balance", "left"), ("squat", None)]),
    ("swing your arms, then march", [("swing_arms", None), ("march", None)]),
    ("nod, then bow, then wave with your left hand", [("nod", None), ("bow", None), ("wave", "left")]),
    ("clap your hands, then jump, then sit down", [("clap", None), ("jump", None), ("sit_down", None)]),
    ("raise your left arm, then wave it, then lower it", [("raise", "left"), ("wave", "left"), ("lower", "left")]),
    (
        "step forward with your right foot, then kick with your left foot, then stomp with your right foot",
        [("step", "right"), ("kick", "left"), ("stomp", "right")],
    ),
    (
        "punch with your right hand, then punch with your left hand, then box",
        [("punch", "right"), ("punch", "left"), ("box", None)],
    ),
    ("turn to the right; next, nod; finally bow", [("turn", "right"), ("nod", None), ("bow", None)]),
    (
        "please salute with your left hand, then cross your arms, then hug",
        [("salute", "left"), ("cross_arms", None), ("hug", None)],
    ),
    ("run in place, then walk forward, then stand still", [("run", None), ("walk", None), ("idle", None)]),
    ("squat, then jump, then squat, then jump", [("squat", None), ("jump", None), ("squat", None), ("jump", None)]),
    (
        "tap your left foot, then tap your right foot, then stomp with your left foot, then stomp with your right foot",
        [("tap_foot", "left"), ("tap_foot", "right"), ("stomp", "left"), ("stomp", "right")],
    ),
    (
        "wave with your right hand, then point with your left hand, then clap, then bow",
        [("wave", "right"), ("point", "left"), ("clap", None), ("bow", None)],
    ),
    (
        "look down, then touch your toes, then stand on your toes, then reach up",
        [("look", "down"), ("touch_toes", None), ("tiptoe", None), ("reach_up", None)],
    ),
    (
        "drink with your left hand, then throw with your right hand, then swim, then row",
        [("drink", "left"), ("throw", "right"), ("swim", None), ("row", None)],
    ),
    (
        "sit down, then stand up, then walk forward, then wave goodbye",
        [("sit_down", None), ("stand_up", None), ("walk", None), ("wave", None)],
    ),
]

SIMULTANEOUS = [
    ("walk while waving with your right hand", [("walk", None), ("wave", "right")]),
    ("march and clap at the same time", [("march", None), ("clap", None)]),
    ("walk forward while nodding", [("walk", None), ("nod", None)]),
    ("march in place while nodding your head", [("march", None), ("nod", None)]),
    ("squat while looking up", [("squat", None), ("look", "up")]),
    ("run in place while nodding", [("run", None), ("nod", None)]),
    ("stand on your left leg while waving with your right hand", [("balance", "left"), ("wave", "right")]),
    ("walk while pointing forward with your left hand", [("walk", None), ("point", "left")]),
    ("march while saluting with your right hand", [("march", None), ("salute", "right")]),
    ("nod as you wave with your left hand", [("nod", None), ("wave", "left")]),
    ("bounce while clapping", [("bounce", None), ("clap", None)]),
    ("tap your right foot while nodding", [("tap_foot", "right"), ("nod", None)]),
    ("stand on your toes while reaching up", [("tiptoe", None), ("reach_up", None)]),
    ("walk while drinking with your right hand", [("walk", None), ("drink", "right")]),
    ("turn to the left while raising your right arm", [("turn", "left"), ("raise", "right")]),
    ("march while punching with your left hand", [("march", None), ("punch", "left")]),
    ("lunge forward with your right leg while raising both arms", [("lunge", "right"), ("raise", "both")]),
    ("squat and push at the same time", [("squat", None), ("push", None)]),
    ("walk while scratching your head with your left hand", [("walk", None), ("scratch_head", "left")]),
    ("bounce while boxing", [("bounce", None), ("box", None)]),
    ("look down while doing bicep curls with both arms", [("look", "down"), ("bicep_curl", "both")]),
    ("twist your torso while nodding", [("twist", None), ("nod", None)]),
]

REPEATING = {
    "nod": None,
    "clap": None,
    "wave": "right",
    "squat": None,
    "jump": None,
    "kick": "right",
    "punch": "right",
    "bow": None,
    "stomp": "left",
    "step": "left",
    "bicep_curl": "right",
    "tap_foot": "right",
    "push": None,
    "throw": "right",
}
NUMBER = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five"}
TIMES = {1: "once", 2: "twice", 3: "three times", 4: "four times", 5: "five times"}
COUNT_PROMPTS = {  # kind -> (with a count adverb, with a noun form); {n} a number word, {t} its "times" form
    "nod": ("nod {t}", "give {n} nods"),
    "clap": ("clap your hands {t}", "give {n} claps"),
    "wave": ("wave with your right hand {t}", "give {n} waves with your right hand"),
    "squat": ("squat {t}", "do {n} squats"),
    "jump": ("jump {t}", "do {n} jumps"),
    "kick": ("kick with your right foot {t}", "do {n} kicks with your right leg"),
    "punch": ("punch with your right hand {t}", "throw {n} punches with your right hand"),
    "bow": ("bow {t}", "take {n} bows"),
    "stomp": ("stomp with your left foot {t}", "do {n} stomps with your left foot"),
    "step": ("step forward with your left foot {t}", "take {n} steps forward, leading with your left foot"),
    "bicep_curl": ("curl your right arm {t}", "do {n} bicep curls with your right arm"),
    "tap_foot": ("tap your right foot {t}", "do {n} foot taps with your right foot"),
    "push": ("push the box {t}", "do {n} pushes"),
    "throw": ("throw the ball with your right hand {t}", "make {n} throws with your right hand"),
}


def frequency(m: Motion, joint: str) -> float:
    """Oscillations per second of a joint while it oscillates."""
    x = m.joint(joint).astype(np.float64)
    swings = semantics.zigzag(x, max(0.15, 0.5 * float(np.ptp(x))))
    if len(swings) < 2:
        return 0.0
    span = (swings[-1][1] - swings[0][0]) / m.fps
    return len(swings) / 2 / max(span, 1e-6)


def _raw_steps_ok(m: Motion) -> bool:
    """The composed clip before the projection (the projection would hide a jump by clamping it)."""
    return m.metadata["projection"]["velocity_clipped"] == 0 and bool(
        (np.abs(np.diff(m.positions, axis=0)) * m.fps <= VELOCITY_LIMIT * 1.001).all()
    )


def _right(m: Motion, kind: str, side: str | None, joints: list[str] | None = None) -> bool:
    """The kind's checks pass (on either side where the words name none: "wave hello"; for a
    track, those about the joints it drives)."""
    return not choice.failures(m, kind, side, joints=joints)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", type=Path)
    p.add_argument("--samples", type=int, default=5, help="samples per sequence and per simultaneous prompt")
    p.add_argument("--count-samples", type=int, default=10, help="samples per count prompt")
    p.add_argument("--out", type=Path, default=Path("eval/results/compose.md"))
    args = p.parse_args()
    model = TextMotionModel(args.model)
    n = args.samples
    report: dict = {"sequences": [], "simultaneous": [], "counts": [], "modifiers": []}
    lines = ["### Sequences", "", "| prompt | segments right | seams within velocity limits |", "|---|---|---|"]
    seg_ok, seams = [], []
    for text, expect in SEQUENCES:
        right, smooth = [], []
        for s in range(n):
            m = model.generate(text, seed=s)[0]
            for seg, (kind, side) in zip(m.metadata["segments"], expect, strict=False):
                part = Motion(m.positions[seg["start_frame"] : seg["end_frame"]], m.fps, seg["text"])
                right.append(_right(part, kind, side))
            smooth.append(_raw_steps_ok(m))
        seg_ok += right
        seams += smooth
        report["sequences"].append(
            {"text": text, "segments_right": float(np.mean(right)), "seams_ok": float(np.mean(smooth))}
        )
        lines.append(f"| {text} | {100 * np.mean(right):.0f}% | {100 * np.mean(smooth):.0f}% |")
        print(lines[-1], flush=True)
    lines.append(
        f"| **all {len(SEQUENCES)} prompts** | **{100 * np.mean(seg_ok):.1f}%** of {len(seg_ok)} segments | "
        f"**{100 * np.mean(seams):.0f}%** of {len(seams)} clips |"
    )
    lines += ["", "### Simultaneous actions", "", "| prompt | tracks right | within velocity limits |", "|---|---|---|"]
    track_ok, smooth_all = [], []
    for text, expect in SIMULTANEOUS:
        right, smooth = [], []
        for m in model.generate(text, duration=None, num_samples=n, seed=0):
            for track, (kind, side) in zip(m.metadata["tracks"], expect, strict=False):
                right.append(_right(m, kind, side, track["joints"]))
            smooth.append(_raw_steps_ok(m))
        track_ok += right
        smooth_all += smooth
        report["simultaneous"].append({"text": text, "tracks_right": float(np.mean(right))})
        lines.append(f"| {text} | {100 * np.mean(right):.0f}% | {100 * np.mean(smooth):.0f}% |")
        print(lines[-1], flush=True)
    lines.append(
        f"| **all {len(SIMULTANEOUS)} prompts** | **{100 * np.mean(track_ok):.1f}%** of {len(track_ok)} tracks | "
        f"{100 * np.mean(smooth_all):.0f}% |"
    )
    lines += [
        "",
        "### Counts",
        "",
        f"{args.count_samples} samples per prompt; exact count by the semantics' counters.",
        "",
        "| kind | 1 | 2 | 3 | 4 | 5 | at 10 s |",
        "|---|---|---|---|---|---|---|",
    ]
    exact, long_exact = [], []
    for kind, side in REPEATING.items():
        row = []
        for count in range(1, 6):
            hits = []
            for form in COUNT_PROMPTS[kind]:
                text = form.format(n=NUMBER[count], t=TIMES[count])
                found = [
                    semantics.count(m, kind, side)
                    for m in model.generate(text, num_samples=args.count_samples, seed=count)
                ]
                hits += [f == count for f in found]
                report["counts"].append({"text": text, "count": count, "found": found})
            exact += hits
            row.append(f"{100 * np.mean(hits):.0f}%")
        text = COUNT_PROMPTS[kind][0].format(t=TIMES[3])
        found = [
            semantics.count(m, kind, side)
            for m in model.generate(text, duration=10.0, num_samples=args.count_samples, seed=9)
        ]
        long_exact += [f == 3 for f in found]
        row.append(f"{100 * np.mean([f == 3 for f in found]):.0f}% (3)")
        lines.append(f"| {kind} | " + " | ".join(row) + " |")
        print(lines[-1], flush=True)
    lines.append(
        f"| **all** | **{100 * np.mean(exact):.1f}%** exact of {len(exact)} samples at the predicted length | | | | "
        f"| {100 * np.mean(long_exact):.0f}% |"
    )
    lines += ["", "### Tempo and amplitude", "", "| modifier test | result |", "|---|---|"]
    m2 = args.count_samples * 2
    for duration in (None, 5.0):
        slow = model.generate("wave with your right hand slowly", duration=duration, num_samples=m2, seed=2)
        fast = model.generate("wave with your right hand quickly", duration=duration, num_samples=m2, seed=3)
        fs = [frequency(m, "r_shoulder_yaw") for m in slow]
        ff = [frequency(m, "r_shoulder_yaw") for m in fast]
        when = (
            f"predicted {slow[0].duration:.1f} vs {fast[0].duration:.1f} s"
            if duration is None
            else f"both {duration:g} s"
        )
        share = float(np.mean([a < b for a, b in zip(fs, ff, strict=False)]))
        report["modifiers"].append({"test": f"wave slowly < quickly ({when})", "share": share})
        lines.append(
            f'| "wave slowly" lower frequency than "wave quickly" ({when}) | {100 * share:.0f}% of {m2} pairs '
            f"(mean {np.mean(fs):.2f} vs {np.mean(ff):.2f} Hz) |"
        )
        print(lines[-1], flush=True)
    small = [
        np.ptp(m.joint("neck_pitch")) for m in model.generate("nod slightly", duration=3.0, num_samples=m2, seed=4)
    ]
    big = [np.ptp(m.joint("neck_pitch")) for m in model.generate("nod deeply", duration=3.0, num_samples=m2, seed=5)]
    share = float(np.mean([a < b for a, b in zip(small, big, strict=False)]))
    report["modifiers"].append({"test": "nod slightly < deeply", "share": share})
    lines.append(
        f'| "nod slightly" smaller than "nod deeply" | {100 * share:.0f}% of {m2} pairs '
        f"(neck range {np.mean(small):.2f} vs {np.mean(big):.2f} rad) |"
    )
    report["summary"] = {
        "sequence_segments_right": float(np.mean(seg_ok)),
        "seams_ok": float(np.mean(seams)),
        "tracks_right": float(np.mean(track_ok)),
        "counts_exact": float(np.mean(exact)),
        "counts_exact_at_10s": float(np.mean(long_exact)),
    }
    print(json.dumps(report["summary"]))
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    atomic.write_json(args.out.with_suffix(".json"), report, indent=1)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
