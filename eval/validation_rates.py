"""Physics pass rates: every synthetic kind, and the default model's samples of every kind.

    python eval/validation_rates.py --data data/synthetic [--per-kind 5] [--out eval/results/validation.md]

Synthetic clips (after the joint-limit projection) and the default model's samples of held-out
captions get every check (limits, kinematic, dynamic, and the standing replay where the motion's
stance calls for it: not for locomotion). Per kind: the stance the validator decided, the share of
standing-replay frames whose centre of pressure is at the support's edge, and foot skating.
"""

from __future__ import annotations

import argparse
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.dataset import load_dataset
from textmotion.evaluation import generate_like
from textmotion.grounding import foot_skating
from textmotion.kinds import INFEASIBLE
from textmotion.motion import project
from textmotion.sim.validate import validate
from textmotion.synth import KINDS, sample_clip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--model", type=Path)
    p.add_argument("--per-kind", type=int, default=5)
    p.add_argument("--out", type=Path, default=Path("eval/results/validation.md"))
    args = p.parse_args()

    model = TextMotionModel(args.model)
    cases = defaultdict(list)
    for clip in load_dataset(args.data, split="heldout"):
        if len(cases[clip[2]["kind"]]) < args.per_kind:
            cases[clip[2]["kind"]].append(clip)
    checks = ("limits", "kinematic", "dynamic", "standing")
    lines = [
        "| kind | stance (model) | synthetic: all checks | model: all checks (without the balance projection) | model: "
        "limits / kinematic / dynamic / standing | model: centre of pressure at the edge | model: foot skating |",
        "|---|---|---|---|---|---|---|",
    ]
    totals = defaultdict(list)
    changes = []  # (mean, max) rad of the balance projection, on the samples it changed
    report: dict = {"kinds": {}}
    for kind in sorted(KINDS):
        synth = [
            validate(project(sample_clip(np.random.default_rng(10_000 + i), kind=kind).motion)[0]).passed
            for i in range(args.per_kind)
        ]
        per_check, passed, unbalanced, stances, edge, skating = defaultdict(list), [], [], Counter(), [], []
        for i, (real, texts, _tags) in enumerate(cases[kind]):
            m, _ = generate_like(model, texts[0], real, seed=i, allow_unknown=True)
            raw, _ = generate_like(model, texts[0], real, seed=i, allow_unknown=True, balance=False)
            r = validate(m)
            # the same draws without the balance projection: where it changed nothing, the same verdict
            unbalanced.append(r.passed if np.array_equal(raw.positions, m.positions) else validate(raw).passed)
            if (b := m.metadata.get("balance")) and b["frames_changed"] and not b["skipped"]:
                changes.append((b["mean_change_rad"], b["max_change_rad"]))
            passed.append(r.passed)
            stances[r.stance] += 1
            skating.append(foot_skating(m))
            for c in r.checks:
                per_check[c.name].append(c.passed)
                if c.name == "standing":
                    edge.append(c.details["cop_at_edge_share"])
        for key in ("", "feasible_") if kind not in INFEASIBLE else ("",):
            totals[key + "synth"] += synth
            totals[key + "model"] += passed
            totals[key + "unbalanced"] += unbalanced
        shares = " / ".join(f"{100 * np.mean(per_check[n]):.0f}%" if per_check[n] else "-" for n in checks)
        stance = ", ".join(f"{k} {v}" for k, v in stances.most_common())
        lines.append(
            f"| {kind}{' (infeasible)' if kind in INFEASIBLE else ''} | {stance} | {100 * np.mean(synth):.0f}% | "
            f"{100 * np.mean(passed):.0f}% "
            f"({100 * np.mean(unbalanced):.0f}%) | {shares} | "
            + (f"{100 * np.mean(edge):.0f}% |" if edge else "- |")
            + f" {100 * np.mean(skating):.1f}% |"
        )
        report["kinds"][kind] = {
            "synthetic_passed": float(np.mean(synth)),
            "model_passed": float(np.mean(passed)),
            "model_passed_without_balance": float(np.mean(unbalanced)),
            "stances": dict(stances),
            "checks": {n: float(np.mean(v)) for n, v in per_check.items()},
            "cop_at_edge": float(np.mean(edge)) if edge else None,
            "foot_skating": float(np.mean(skating)),
        }
        print(lines[-1], flush=True)
    for name, key in (("all", ""), (f"the {len(KINDS) - len(INFEASIBLE)} feasible kinds", "feasible_")):
        lines.append(
            f"| {name} | | {100 * np.mean(totals[key + 'synth']):.1f}% | {100 * np.mean(totals[key + 'model']):.1f}% "
            f"({100 * np.mean(totals[key + 'unbalanced']):.1f}%) | | | |"
        )
    report["summary"] = {
        f"{key}{name}": float(np.mean(totals[key + column]))
        for key in ("", "feasible_")
        for name, column in (
            ("synthetic_passed", "synth"),
            ("model_passed", "model"),
            ("model_passed_without_balance", "unbalanced"),
        )
    }
    report["summary"]["per_kind"] = args.per_kind
    samples = len(totals["model"])
    mean, peak = (np.mean([c[0] for c in changes]), max(c[1] for c in changes)) if changes else (0.0, 0.0)
    report["summary"]["balance"] = {"changed": len(changes), "samples": samples, "mean_rad": mean, "max_rad": peak}
    lines += [
        "",
        f"Balance projection: changed {len(changes)} of {samples} model samples, by {mean:.3f} rad on "
        f"average over their changed frames (hips and ankles), {peak:.3f} rad at most.",
    ]
    report["infeasible"] = INFEASIBLE
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    atomic.write_json(args.out.with_suffix(".json"), report, indent=1)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
