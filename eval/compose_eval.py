"""Sequences, counts, tempo and amplitude through the model (a benchmark of the default model).

    python eval/compose_eval.py [--samples 20] [--out eval/results/compose.md]

Each segment of composed prompts is checked against its kind's joint-space meaning; seams are
checked for jumps beyond the velocity limits; "nod three times" must give three nods (at the
duration the model predicts for the words, as `sample --duration auto` and sequences use, and at a
fixed 4 s); "wave
slowly" must wave at a lower frequency than "wave quickly" (at the predicted durations and at a
fixed 5 s); "nod slightly" must nod less than
"nod deeply".
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from textmotion import atomic, semantics
from textmotion.api import TextMotionModel
from textmotion.motion import Motion
from textmotion.robot import VELOCITY_LIMIT

SEQUENCES = [
    ("raise your right arm, then step forward with the left foot, then lower it",
     [("raise", "right"), ("step", "left"), ("lower", "right")]),
    ("wave with your left hand, then nod", [("wave", "left"), ("nod", None)]),
    ("turn to the left, then turn to the right", [("turn", "left"), ("turn", "right")]),
    ("squat, then jump", [("squat", None), ("jump", None)]),
    ("raise both arms; after that clap your hands", [("raise", "both"), ("clap", None)]),
    ("kick with your right foot and then punch with your left hand", [("kick", "right"), ("punch", "left")]),
]


def frequency(m: Motion, joint: str) -> float:
    """Oscillations per second of a joint while it oscillates."""
    x = m.joint(joint).astype(np.float64)
    swings = semantics.zigzag(x, max(0.15, 0.5 * float(np.ptp(x))))
    if len(swings) < 2:
        return 0.0
    span = (swings[-1][1] - swings[0][0]) / m.fps
    return len(swings) / 2 / max(span, 1e-6)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", type=Path)
    p.add_argument("--samples", type=int, default=20)
    p.add_argument("--out", type=Path, default=Path("eval/results/compose.md"))
    args = p.parse_args()
    model = TextMotionModel(args.model)
    n = args.samples
    lines = ["| composed prompt | segments right | seams within velocity limits |", "|---|---|---|"]
    seg_ok = []
    for text, expect in SEQUENCES:
        right, smooth = 0, 0
        for s in range(n):
            m = model.sequence(text, seed=s)
            ok = True
            for seg, (kind, side) in zip(m.metadata["segments"], expect):
                part = Motion(m.positions[seg["start_frame"]:seg["end_frame"]], m.fps, seg["text"])
                ok &= not semantics.check(part, kind, side)
            right += ok
            seg_ok.append(ok)
            smooth += bool((np.abs(np.diff(m.positions, axis=0)) * m.fps <= VELOCITY_LIMIT * 1.001).all())
        lines.append(f"| {text} | {100 * right / n:.0f}% | {100 * smooth / n:.0f}% |")
        print(lines[-1], flush=True)
    lines.append(f"| all | {100 * np.mean(seg_ok):.0f}% | |")
    lines += ["", "| modifier test | result |", "|---|---|"]
    for text, count in (("nod three times", 3), ("nod twice", 2), ("wave with your right hand three times", 3), ("clap three times", 3)):
        kind = text.split()[0]
        side = "right" if "right" in text else None
        for duration in (None, 4.0):
            counts = [semantics.count(m, kind, side) for m in model.generate(text, duration=duration, num_samples=n, seed=1)]
            when = f"predicted {model.predict_duration(text):.1f} s" if duration is None else f"{duration:g} s"
            lines.append(f"| \"{text}\" gives {count} ({when}) | {100 * np.mean([c == count for c in counts]):.0f}% of {n} "
                         f"(counts {sorted(counts)}) |")
            print(lines[-1], flush=True)
    for duration in (None, 5.0):
        slow = model.generate("wave with your right hand slowly", duration=duration, num_samples=n, seed=2)
        fast = model.generate("wave with your right hand quickly", duration=duration, num_samples=n, seed=3)
        fs = [frequency(m, "r_shoulder_yaw") for m in slow]
        ff = [frequency(m, "r_shoulder_yaw") for m in fast]
        when = (f"predicted {slow[0].duration:.1f} vs {fast[0].duration:.1f} s" if duration is None else f"both {duration:g} s")
        lines.append(f"| \"wave slowly\" lower frequency than \"wave quickly\" ({when}) | "
                     f"{100 * np.mean([a < b for a, b in zip(fs, ff)]):.0f}% of {n} pairs (mean {np.mean(fs):.2f} vs {np.mean(ff):.2f} Hz) |")
        print(lines[-1], flush=True)
    small = [np.ptp(m.joint("neck_pitch")) for m in model.generate("nod slightly", duration=3.0, num_samples=n, seed=4)]
    big = [np.ptp(m.joint("neck_pitch")) for m in model.generate("nod deeply", duration=3.0, num_samples=n, seed=5)]
    lines.append(f"| \"nod slightly\" smaller than \"nod deeply\" | {100 * np.mean([a < b for a, b in zip(small, big)]):.0f}% "
                 f"of {n} pairs (neck range {np.mean(small):.2f} vs {np.mean(big):.2f} rad) |")
    print("\n".join(lines[-2:]))
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
