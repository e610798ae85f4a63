"""How coarse can the standing replay step before its verdicts change, and what does it save?

    python eval/replay_physics.py --data data/synthetic [--per-kind 6] [--seed 5000]

For held-out captions of every kind, the shipped model's first draw (one candidate, balanced, no
physics) is replayed standing (``sim.standing.check_standing``) under PyBullet's default
stepping (``sim.world.REPLAY``: 240 Hz, 50 solver iterations, what the checks use) and under coarser settings; the
table counts, for each, the draws whose verdict differs from the reference's, and the replay's
time per draw (warm world, in this process). Locomotion is not replayed (as in generation).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.evaluation import generate_like, heldout_cases
from textmotion.sim.standing import check_standing
from textmotion.sim.world import REPLAY, Physics
from textmotion.stance import stance

CANDIDATES = [
    REPLAY,
    Physics(hz=240, solver_iterations=50, substeps=2),
    Physics(hz=240, solver_iterations=50, substeps=4),
    Physics(hz=240, solver_iterations=10),
    Physics(hz=120, solver_iterations=20),
    Physics(hz=120, solver_iterations=10),
    Physics(hz=100, solver_iterations=10),
    Physics(hz=100, solver_iterations=5),
    Physics(hz=60, solver_iterations=10),
]


def _name(physics: Physics) -> str:
    return f"{physics.hz} Hz, {physics.solver_iterations} iterations, targets at {physics.control_hz} Hz"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--per-kind", type=int, default=6)
    p.add_argument("--seed", type=int, default=5000)
    p.add_argument("--out", type=Path, default=Path("eval/results/replay_physics.md"))
    args = p.parse_args()

    model = TextMotionModel()
    rows = []
    cases = [c for clips in heldout_cases(args.data, args.per_kind).values() for c in clips]
    for i, (real, texts, _) in enumerate(cases):
        motion, _ = generate_like(
            model, texts[0], real, seed=args.seed + i, candidates=1, physics=False, allow_unknown=True
        )
        st = stance(motion)
        if st.kind == "locomotion":
            continue
        row: dict = {"text": texts[0], "stance": st.kind, "seconds": motion.duration, "passed": {}, "ms": {}}
        for physics in CANDIDATES:
            name = _name(physics)
            started = time.perf_counter()
            row["passed"][name] = check_standing(motion, st, physics).passed
            row["ms"][name] = 1000 * (time.perf_counter() - started)
        rows.append(row)
        print(i, row, flush=True)

    reference = _name(REPLAY)
    lines = [
        "The standing replay's verdicts under coarser physics against PyBullet's default stepping, measured by "
        f"`python eval/replay_physics.py` (CPU, {time.strftime('%Y-%m-%d')}): the shipped model's first draws "
        f"for {len(rows)} held-out captions ({args.per_kind} per kind, locomotion left out), "
        f"{np.mean([r['seconds'] for r in rows]):.1f} s long on average; the reference fails "
        f"{sum(not r['passed'][reference] for r in rows)} of them.",
        "",
        "| physics | ms per draw (median) | verdicts as the reference's | passes the reference fails "
        "| fails the reference passes |",
        "|---|---|---|---|---|",
    ]
    summary = {}
    for physics in CANDIDATES:
        name = _name(physics)
        same = sum(r["passed"][name] == r["passed"][reference] for r in rows)
        lenient = [r["text"] for r in rows if r["passed"][name] and not r["passed"][reference]]
        strict = [r["text"] for r in rows if not r["passed"][name] and r["passed"][reference]]
        ms = float(np.median([r["ms"][name] for r in rows]))
        shipped = " (the checks')" if physics == REPLAY else ""
        lines.append(f"| {name}{shipped} | {ms:.0f} | {same} of {len(rows)} | {len(lenient)} | {len(strict)} |")
        summary[name] = {"median_ms": ms, "same": same, "lenient": lenient, "strict": strict}
    for name, s in summary.items():
        for what in ("lenient", "strict"):
            if s[what]:
                shown = "; ".join(s[what][:5]) + (f" and {len(s[what]) - 5} more" if len(s[what]) > 5 else "")
                lines += ["", f"{name}, {what} where the reference is not ({len(s[what])}): {shown}"]
    atomic.write_results(args.out, lines, {"summary": summary, "rows": rows})


if __name__ == "__main__":
    main()
