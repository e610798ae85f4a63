"""How fast the shipped model's walks travel, and how far a distance in words goes.

    python eval/travel_pace.py [--seeds 8] [--out eval/results/travel_pace.md]

* Pace: the grounded pelvis's travel over the clip of the kept draw of "walk forward" (no tempo,
  "slowly", "quickly") and "walk backwards", 6 s each, one draw per seed: the medians are what
  ``kinds.WALK_PACE`` holds, where a distance ("walk 2 meters") becomes the seconds it takes.
* Distance: "walk forward N meters" and "walk N meters backwards" through ``generate`` with its
  default checks, the travel against the distance asked (``modifiers.DISTANCE_TOLERANCE``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.grounding import ground
from textmotion.kinds import WALK_PACE
from textmotion.modifiers import DISTANCE_TOLERANCE

PACES = {None: "walk forward", "slow": "walk forward slowly", "fast": "walk forward quickly", "back": "walk backwards"}
DISTANCES = [0.5, 1.0, 2.0, 3.0, 5.0]


def travel(m) -> float:
    return float(ground(m).root_position[-1, 0])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", type=int, default=8)
    p.add_argument("--out", type=Path, default=Path("eval/results/travel_pace.md"))
    args = p.parse_args()
    model = TextMotionModel()
    paces = {}
    for tempo, text in PACES.items():
        drawn = [model.generate(text, duration=6.0, seed=s)[0] for s in range(args.seeds)]
        speeds = [abs(travel(m)) / m.duration for m in drawn]
        paces[str(tempo)] = {"text": text, "median_mps": float(np.median(speeds)), "speeds_mps": speeds}
        print(text, f"{np.median(speeds):.3f} m/s", flush=True)
    distances = []
    for metres in DISTANCES:
        asked = (("forward", f"walk forward {metres:g} meters"), ("backward", f"walk {metres:g} meters backwards"))
        for way, text in asked:
            gone = []
            for s in range(args.seeds):
                m = model.generate(text, seed=s)[0]
                gone.append(travel(m) * (1 if way == "forward" else -1))
            within = float(np.mean([abs(g - metres) <= DISTANCE_TOLERANCE * metres for g in gone]))
            distances.append({"text": text, "metres": metres, "median_m": float(np.median(gone)), "within": within})
            print(text, f"{np.median(gone):.2f} m", f"{100 * within:.0f}% within", flush=True)
    lines = [
        f"The shipped model's walks, measured by `python eval/travel_pace.py` ({args.seeds} seeds each).",
        "",
        "| prompt (6 s) | median pace (m/s) | `kinds.WALK_PACE` |",
        "|---|---|---|",
    ]
    for tempo, r in paces.items():
        shipped = WALK_PACE.get(None if tempo == "None" else "backward" if tempo == "back" else tempo)
        lines.append(f"| {r['text']} | {r['median_mps']:.2f} | {'' if shipped is None else f'{shipped:g}'} |")
    lines += [
        "",
        f"A distance in words through `generate` (its default checks): the travel against the distance, "
        f"within {100 * DISTANCE_TOLERANCE:.0f}% of it.",
        "",
        "| prompt | median travel (m) | within |",
        "|---|---|---|",
    ]
    lines += [f"| {d['text']} | {d['median_m']:.2f} | {100 * d['within']:.0f}% |" for d in distances]
    overall = float(np.mean([d["within"] for d in distances]))
    lines += ["", f"All distances: {100 * overall:.0f}% within {100 * DISTANCE_TOLERANCE:.0f}%."]
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    atomic.write_text(
        args.out.with_suffix(".json"), json.dumps({"paces": paces, "distances": distances, "within": overall}, indent=2)
    )
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
