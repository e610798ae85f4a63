"""How well the tracking policy executes the shipped model's motions, per kind.

    python eval/execute_eval.py [--policy runs/track/best] [--per-kind 2] [--out eval/results/execute.md]

For every kind, ``--per-kind`` captions of its held-out templates (never trained on) are
generated (seed 0, the default checks), plus three 10-second walks (seeds 0-2) and sequences; each motion is
executed by the policy in the sagittal-plane simulation (``textmotion execute``) to its end and
one second of standing after. A motion is executed when the robot did not fall and the joints
tracked within 0.10 rad RMSE. Settings: nominal dynamics, randomised dynamics (friction, masses,
motor strength, latency, pushes) and observation noise (sigma 0.05); beside them, the same
simulation with no policy at all (zero residuals: the reference's PD targets alone), which shows
what the policy adds; and, for the shipped policy, the motions ``sample --execute`` gives: each
the first of its draws the tracker executes (``generate(..., execute=True)``). Writes a Markdown
table and the JSON beside it.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from textmotion import atomic
from textmotion.api import GenerationError, TextMotionModel
from textmotion.kinds import KINDS
from textmotion.motion import Motion
from textmotion.sim.track_env import TrackMotionEnv, clip
from textmotion.sim.track_ppo import PDTargets, default_tracker, execute_clip, load_tracker
from textmotion.synth import KINDS as PROGRAMS
from textmotion.synth import captions, draw_tags

RMSE_BAR = 0.10
CHOSEN = "nominal, the draw chosen by execution (`sample --execute`)"
# (name, prompt, seconds or None for the predicted length, seed): three different 10-s walks
EXTRA = [("walk (10 s)", "walk forward", 10.0, seed) for seed in range(3)] + [
    ("sequence", "wave, then nod", None, 0),
    ("sequence", "squat, then jump", None, 0),
    ("sequence", "raise your left arm, then step forward", None, 0),
    ("sequence", "walk while waving", 6.0, 0),
]


def motions(per_kind: int, execute: bool = False) -> list[tuple[str, str, Motion]]:
    """(kind, caption, generated motion) for held-out captions of every kind and the extras;
    ``execute``: each chosen among its draws by the shipped tracker's execution, as
    ``sample --execute`` chooses (sequences are judged by their words only)."""
    model = TextMotionModel()
    rng = np.random.default_rng(0)
    out = []
    for name in KINDS:
        for _ in range(per_kind):
            text = captions(PROGRAMS[name], draw_tags(PROGRAMS[name], rng, "heldout"), rng, 1)[0][0]
            try:
                (m,) = model.generate(text, seed=0, allow_unknown=True, execute=execute)
            except GenerationError as e:  # read as segments whose lengths do not fit: not a motion to execute
                print(f"skipped {text!r}: {e}")
                continue
            out.append((name, text, m))
    for name, text, duration, seed in EXTRA:
        (m,) = model.generate(text, duration=duration, seed=seed, execute=execute)
        out.append((name, text, m))
    return out


def run(policy, items: list[tuple[str, str, Motion]], randomize: bool, obs_noise: float) -> list[dict]:
    env = TrackMotionEnv(
        [clip(m, kind) for kind, _, m in items], randomize=randomize, obs_noise=obs_noise, curriculum=False
    )
    try:
        rows = []
        for i, (kind, text, _) in enumerate(items):
            started = time.perf_counter()
            r = execute_clip(policy, env, i, seed=i)
            seconds = time.perf_counter() - started
            rows.append(
                {
                    "kind": kind,
                    "text": text,
                    "fell": r.fell,
                    "fall_time_s": r.fall_time_s,
                    "rmse": r.tracking_rmse_rad,
                    "pelvis_error_m": r.pelvis_error_m,
                    "executed": (not r.fell) and r.tracking_rmse_rad <= RMSE_BAR,
                    "cause": r.cause,
                    "seconds": seconds,  # wall time of the execution
                    "executed_s": r.motion.num_frames / r.motion.fps,  # simulated time it covered
                }
            )
        return rows
    finally:
        env.close()


def plot_one(policy, kind: str, items: list[tuple[str, str, Motion]], out: Path) -> None:
    """A picture of one motion of ``kind``: the reference against what the robot did (the legs'
    joints and the pelvis height), for the README."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from textmotion.robot import JOINT_INDEX

    _, text, motion = next(item for item in items if item[0] == kind)
    env = TrackMotionEnv([clip(motion, kind)], curriculum=False)
    try:
        result = execute_clip(policy, env, 0)
        ref = env.clips[0]
    finally:
        env.close()
    t_ref = np.arange(ref.frames) / 50.0
    t_run = np.arange(result.motion.num_frames) / 50.0
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for name, color in (("r_hip_pitch", "C0"), ("r_knee_pitch", "C1"), ("r_ankle_pitch", "C2")):
        axes[0].plot(t_ref, ref.q[:, JOINT_INDEX[name]], color=color, alpha=0.4, lw=3, label=f"{name} reference")
        axes[0].plot(t_run, result.motion.positions[:, JOINT_INDEX[name]], color=color, lw=1.2, label="executed")
    axes[0].set_ylabel("rad")
    axes[0].legend(fontsize=7, ncol=3)
    pelvis = np.asarray(result.motion.metadata["pelvis"])
    axes[1].plot(t_ref, ref.root[:, 1], color="k", alpha=0.4, lw=3, label="pelvis height change, reference")
    axes[1].plot(t_run, pelvis[:, 1], color="k", lw=1.2, label="executed")
    axes[1].set_ylabel("m")
    axes[1].set_xlabel("s")
    axes[1].legend(fontsize=7)
    fell = f"fell at {result.fall_time_s:.2f} s" if result.fell else "no fall"
    fig.suptitle(
        f'"{text}": reference and execution ({fell}, joint RMSE {result.tracking_rmse_rad:.3f} rad)', fontsize=9
    )
    fig.tight_layout()
    atomic.write_with(out, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
    plt.close(fig)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--policy", type=Path, help="the tracking policy (default: the shipped one)")
    p.add_argument("--per-kind", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("eval/results/execute.md"))
    args = p.parse_args()
    policy = load_tracker(args.policy) if args.policy else default_tracker()
    items = motions(args.per_kind)
    settings = {
        "nominal": run(policy, items, False, 0.0),
        "randomised": run(policy, items, True, 0.0),
        "noise 0.05": run(policy, items, False, 0.05),
        "no policy": run(PDTargets(), items, False, 0.0),
    }
    if args.policy is None:  # what ``sample --execute`` gives: the draw the shipped tracker executes
        settings[CHOSEN] = run(policy, motions(args.per_kind, execute=True), False, 0.0)

    def share(rows: list[dict]) -> str:
        return f"{100 * np.mean([r['executed'] for r in rows]):.0f}%"

    lines = [
        f"Policy: {policy.name}. {len(items)} motions of the shipped model ({args.per_kind} held-out "
        "captions per kind, 10-s walks, "
        f"sequences), executed to their end and 1 s of standing; executed = no fall and joint RMSE <= {RMSE_BAR} rad.",
        "",
        "| setting | executed | fell | mean joint RMSE (rad) | mean pelvis error (m) |",
        "|---|---|---|---|---|",
    ]
    for name, rows in settings.items():
        lines.append(
            f"| {name} | {share(rows)} | {sum(r['fell'] for r in rows)} | {np.mean([r['rmse'] for r in rows]):.3f} | "
            f"{np.mean([r['pelvis_error_m'] for r in rows]):.3f} |"
        )
    nominal = settings["nominal"]
    per_4s = 4.0 * np.median([r["seconds"] / r["executed_s"] for r in nominal])
    lines += [
        "",
        f"Execution time (CPU, one core): {per_4s:.2f} s per 4 s of motion executed (median of {len(nominal)}).",
    ]
    columns = ["executed (nominal)", "randomised", "noise 0.05", "no policy", "chosen by execution"][: len(settings)]
    lines += ["", f"| kind | {' | '.join(columns)} |", "|---" * (len(columns) + 1) + "|"]
    for kind in dict.fromkeys(k for k, _, _ in items):
        cells = [share([r for r in rows if r["kind"] == kind]) for rows in settings.values()]
        lines.append(f"| {kind} | {' | '.join(cells)} |")
    falls = [r for r in settings["nominal"] if not r["executed"]]
    lines += ["", "Not executed (nominal):", ""] + [
        f"- {r['kind']}: `{r['text']}`: "
        + (f"fell at {r['fall_time_s']:.2f} s ({r['cause']})" if r["fell"] else f"joint RMSE {r['rmse']:.3f} rad")
        for r in falls
    ]
    atomic.write_results(args.out, lines, {"policy": policy.name, "settings": settings})
    plot_one(policy, "jump", items, args.out.with_name("execute_jump.png"))


if __name__ == "__main__":
    main()
