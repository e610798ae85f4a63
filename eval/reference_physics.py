"""How physical the references the tracking policy follows are, per kind.

    python eval/reference_physics.py [--per-kind 4] [--out eval/results/reference_physics.md]

A reference is a motion's joint angles and its grounded pelvis (``textmotion.grounding``), as
``textmotion execute`` tracks it (``sim.track_env.clip``). Where the grounded pelvis moves or pitches
faster than a body can, or the feet slide on the floor, no policy can follow the reference and
keep its feet: the figures say which kinds' references ask that. For ``--per-kind`` clips of each
kind from the synthetic library (seed 0) and as many of the shipped model's samples (held-out
captions, seed 0, the default checks): the 99th percentile of the grounded pelvis's forward
speed (m/s) and of its pitch rate (rad/s), and the share of frames in which a foot within 5 cm
of the floor slides faster than 0.5 m/s (``grounding.foot_skating``). Beside them, the share of
the kind's samples the shipped tracker executes (``eval/results/execute.json``, nominal), where
that file is there.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import GenerationError, TextMotionModel
from textmotion.grounding import foot_skating
from textmotion.kinds import KINDS
from textmotion.motion import Motion
from textmotion.sim.planar import CONTROL_HZ
from textmotion.sim.track_env import clip
from textmotion.synth import KINDS as PROGRAMS
from textmotion.synth import captions, draw_tags, sample_clip

EXECUTE = Path("eval/results/execute.json")


def figures(motions: list[Motion]) -> dict[str, float]:
    """The pelvis's speed and pitch rate (99th percentiles, means over ``motions``) and foot skating."""
    speed, pitch, skating = [], [], []
    for m in motions:
        root = clip(m).root
        speed.append(np.percentile(np.abs(np.diff(root[:, 0])) * CONTROL_HZ, 99))
        pitch.append(np.percentile(np.abs(np.diff(root[:, 2])) * CONTROL_HZ, 99))
        skating.append(foot_skating(m))
    return {"speed": float(np.mean(speed)), "pitch_rate": float(np.mean(pitch)), "skating": float(np.mean(skating))}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--per-kind", type=int, default=4)
    p.add_argument("--out", type=Path, default=Path("eval/results/reference_physics.md"))
    args = p.parse_args()
    model = TextMotionModel()
    rng = np.random.default_rng(0)
    executed: dict[str, list[bool]] = {}
    if EXECUTE.exists():
        for row in json.loads(EXECUTE.read_text())["settings"]["nominal"]:
            executed.setdefault(row["kind"], []).append(row["executed"])
    rows = {}
    for kind in KINDS:
        library = [sample_clip(rng, kind=kind).motion for _ in range(args.per_kind)]
        drawn = []
        for _ in range(args.per_kind):
            text = captions(PROGRAMS[kind], draw_tags(PROGRAMS[kind], rng, "heldout"), rng, 1)[0][0]
            try:
                drawn += model.generate(text, seed=0, allow_unknown=True)
            except GenerationError as e:  # segments whose lengths do not fit: no reference to follow
                print(f"skipped {text!r}: {e}")
        rows[kind] = {"library": figures(library), "model": figures(drawn) if drawn else None}
        if kind in executed:
            rows[kind]["executed"] = float(np.mean(executed[kind]))

    def cells(f: dict[str, float] | None) -> str:
        return " | ".join(["-"] * 3) if f is None else f"{f['speed']:.2f} | {f['pitch_rate']:.2f} | {f['skating']:.2f}"

    lines = [
        f"The references the tracker follows, {args.per_kind} per kind from the synthetic library and as many of "
        "the shipped model's samples (held-out captions), measured by `python eval/reference_physics.py`: the "
        "grounded pelvis's forward speed and pitch rate (99th percentiles) and the share of frames a foot on the "
        "floor slides faster than 0.5 m/s. Executed: the shipped tracker's nominal share "
        f"([execute.md](execute.md)).",
        "",
        "| kind | library: pelvis m/s | pitch rad/s | foot skating | model: pelvis m/s | pitch rad/s | foot skating "
        "| executed |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for kind, r in sorted(rows.items(), key=lambda kv: -kv[1]["library"]["speed"]):
        done = f"{100 * r['executed']:.0f}%" if "executed" in r else "-"
        lines.append(f"| {kind} | {cells(r['library'])} | {cells(r['model'])} | {done} |")
    atomic.write_results(args.out, lines, rows)


if __name__ == "__main__":
    main()
