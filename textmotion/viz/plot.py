"""Joint curves as a picture: one panel per joint, the limits dashed, the prompt as title."""

from __future__ import annotations

from pathlib import Path

from .. import atomic
from ..motion import Motion
from ..robot import JOINT_NAMES, LOWER, UPPER


def plot_motion(motions: Motion | list[Motion], out: str | Path) -> Path:
    """Write a PNG (or any format matplotlib knows by suffix) of one or more motions' joints."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    motions = [motions] if isinstance(motions, Motion) else motions
    fig, axes = plt.subplots(7, 2, figsize=(11, 13), sharex=True)
    for j, (ax, name) in enumerate(zip(axes.T.ravel(), JOINT_NAMES)):
        for k, m in enumerate(motions):
            ax.plot(m.times, m.positions[:, j], lw=1.4, label=f"sample {k}" if len(motions) > 1 else None)
        ax.axhline(LOWER[j], ls="--", c="0.5", lw=0.8)
        ax.axhline(UPPER[j], ls="--", c="0.5", lw=0.8)
        ax.set_title(name, fontsize=9, loc="left")
        ax.tick_params(labelsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.supylabel("angle (rad)")
    fig.suptitle(motions[0].text or "motion", fontsize=12)
    fig.tight_layout()
    out = Path(out)
    atomic.write_with(out, lambda tmp: fig.savefig(tmp, dpi=90, format=out.suffix.lstrip(".") or "png"))
    plt.close(fig)
    return out
