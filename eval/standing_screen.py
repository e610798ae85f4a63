"""Does the standing check's analytic screen give the replay's verdicts, and what does it save?

    python eval/standing_screen.py --data data/synthetic [--per-kind 4] [--seed 5000]

For held-out captions of every kind the standing check judges (not the ``INFEASIBLE`` ones, not
walks), the shipped model's first draw (one candidate, balanced, no physics) is judged twice: by
the screen (``sim.standing.support_margin``: centre of mass and zero-moment point inside the
feet's support by ``SCREEN_MARGIN_M``, on both feet throughout, the legs within
``SCREEN_LEG_RANGE_RAD``) and by the PyBullet replay
(``replay_failures``). The screen decides only passes; what it does not decide goes to the replay,
so the verdicts agree where the screen never passes a draw that the replay fails.
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from pathlib import Path

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.dataset import load_dataset
from textmotion.evaluation import generate_like
from textmotion.kinds import INFEASIBLE
from textmotion.sim.standing import SCREEN_MARGIN_M, replay_failures, support_margin
from textmotion.stance import stance


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--per-kind", type=int, default=4)
    p.add_argument(
        "--seed",
        type=int,
        default=5000,
        help="the first draw's seed (the screen's settings were chosen on 0-55, 1000-1191)",
    )
    p.add_argument("--out", type=Path, default=Path("eval/results/standing_screen.md"))
    args = p.parse_args()

    model = TextMotionModel()
    by_kind: dict[str, list] = defaultdict(list)
    for clip in load_dataset(args.data, split="heldout"):
        kind = clip[2].get("kind")
        if (
            kind
            and kind not in INFEASIBLE
            and kind not in ("walk", "march", "run")
            and len(by_kind[kind]) < args.per_kind
        ):
            by_kind[kind].append(clip)
    rows = []
    for i, (real, texts, _) in enumerate(c for k in sorted(by_kind) for c in by_kind[k]):
        motion, _ = generate_like(
            model, texts[0], real, seed=args.seed + i, candidates=1, physics=False, allow_unknown=True
        )
        started = time.perf_counter()
        st = stance(motion)
        margin = support_margin(motion, st)
        screen_s = time.perf_counter() - started
        if st.kind == "locomotion":
            continue
        started = time.perf_counter()
        replay = not replay_failures(motion, st)
        replay_s = time.perf_counter() - started
        rows.append(
            {
                "text": texts[0],
                "stance": st.kind,
                "margin_m": margin,
                "screen_pass": margin is not None and margin >= SCREEN_MARGIN_M,
                "replay_pass": replay,
                "screen_s": screen_s,
                "replay_s": replay_s,
                "seconds": motion.duration,
            }
        )
        print(rows[-1], flush=True)
    decided = [r for r in rows if r["screen_pass"]]
    wrong = [r for r in decided if not r["replay_pass"]]
    near = sorted((r for r in rows if r["margin_m"] is not None), key=lambda r: r["margin_m"])
    failing = [r for r in rows if not r["replay_pass"]]
    mean = lambda xs: sum(xs) / max(1, len(xs))  # noqa: E731
    summary = {
        "draws": len(rows),
        "screen_passes": len(decided),
        "screen_passes_the_replay_fails": len(wrong),
        "replay_fails": len(failing),
        "mean_screen_s": mean([r["screen_s"] for r in rows]),
        "mean_replay_s": mean([r["replay_s"] for r in rows]),
        "mean_clip_s": mean([r["seconds"] for r in rows]),
        "screen_margin_m": SCREEN_MARGIN_M,
    }
    lines = [
        "The standing check's screen against its PyBullet replay, measured by `python eval/standing_screen.py` "
        f"(CPU, {time.strftime('%Y-%m-%d')}): the shipped model's first draws for {len(rows)} held-out captions "
        f"({args.per_kind} per kind the check judges), {summary['mean_clip_s']:.1f} s long on average.",
        "",
        "| | draws |",
        "|---|---|",
        f"| passed by the screen (margin >= {SCREEN_MARGIN_M} m, legs still), no replay | {len(decided)} |",
        f"| ... of which the replay fails | {len(wrong)} |",
        f"| left to the replay | {len(rows) - len(decided)} |",
        f"| failed by the replay, all draws | {len(failing)} |",
        "",
        f"Time per draw: screen {1000 * summary['mean_screen_s']:.1f} ms (with the stance it needs anyway), "
        f"replay {1000 * summary['mean_replay_s']:.0f} ms.",
        "",
        "Draws the replay fails, with their margins (m; none: not on both feet throughout, or the legs move):",
        "",
        "| caption | stance | margin |",
        "|---|---|---|",
        *(
            f"| {r['text']} | {r['stance']} | {'none' if r['margin_m'] is None else round(r['margin_m'], 3)} |"
            for r in failing
        ),
        "",
        "The smallest margins among the draws the replay passes: "
        + ", ".join(f"{r['margin_m']:.3f}" for r in near if r["replay_pass"])[:200],
    ]
    atomic.write_results(args.out, lines, {"summary": summary, "rows": rows})


if __name__ == "__main__":
    main()
