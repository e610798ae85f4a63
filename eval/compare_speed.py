"""``generate`` in this tree against another checkout of textmotion, alternating in one run.

    git worktree add /tmp/baseline <commit>
    python eval/compare_speed.py --baseline /tmp/baseline [--rounds 3] [--seeds 7]

Each round times, in a fresh process per tree, warm ``generate("wave goodbye", duration=4.0)`` with
every default check for ``--seeds`` seeds (one untimed call first), baseline then this tree; the
medians over all rounds are reported with the per-round medians, so that a machine whose speed
drifts during the run shows it. CPU timings unless a GPU is present.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from textmotion import atomic

PROMPT, SECONDS = "wave goodbye", 4.0
TIMER = """
import json, sys, time
from textmotion.api import TextMotionModel
model = TextMotionModel()
model.generate({prompt!r}, duration={seconds}, seed=0)
times = []
for seed in range({seeds}):
    started = time.perf_counter()
    model.generate({prompt!r}, duration={seconds}, seed=seed)
    times.append(1000 * (time.perf_counter() - started))
print(json.dumps(times))
"""


def timed(tree: Path, seeds: int) -> list[float]:
    """ms per ``generate`` call in a new process importing textmotion from ``tree``."""
    code = TIMER.format(prompt=PROMPT, seconds=SECONDS, seeds=seeds)
    env = os.environ | {"PYTHONPATH": str(tree)}
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tree, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def commit(tree: Path) -> str:
    return subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=tree, capture_output=True, text=True, check=True
    ).stdout.strip()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--baseline", type=Path, required=True, help="another checkout of textmotion")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--seeds", type=int, default=7)
    p.add_argument("--out", type=Path, default=Path("eval/results/compare_speed.md"))
    args = p.parse_args()
    here = Path(__file__).resolve().parents[1]
    trees = {"baseline": args.baseline.resolve(), "this tree": here}
    runs: dict[str, list[list[float]]] = {name: [] for name in trees}
    for r in range(args.rounds):
        for name, tree in trees.items():
            runs[name].append(timed(tree, args.seeds))
            print(f"round {r + 1} {name}: median {statistics.median(runs[name][-1]):.1f} ms", flush=True)
    medians = {name: statistics.median(t for rnd in rounds for t in rnd) for name, rounds in runs.items()}
    lines = [
        f'`generate("{PROMPT}", duration={SECONDS})` with every default check, measured by '
        f"`python eval/compare_speed.py` (CPU, {time.strftime('%Y-%m-%d %H:%M')}): the baseline "
        f"{commit(trees['baseline'])} against this tree {commit(here)}, {args.rounds} rounds alternating, "
        f"seeds 0-{args.seeds - 1} warm in each, ms:",
        "",
        "| | median | per round |",
        "|---|---|---|",
        *(
            f"| {name} | {medians[name]:.1f} | "
            + ", ".join(f"{statistics.median(rnd):.1f}" for rnd in runs[name])
            + " |"
            for name in trees
        ),
        "",
        f"This tree takes {medians['this tree'] / medians['baseline']:.2f} of the baseline's time.",
    ]
    atomic.write_results(args.out, lines, {"medians_ms": medians, "runs_ms": runs})


if __name__ == "__main__":
    main()
