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
    for j, (ax, name) in enumerate(zip(axes.T.ravel(), JOINT_NAMES, strict=False)):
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


def _skeleton(q, root, rotation) -> list:
    """Line segments of the robot (link origins joined parent to child) for one pose, the pelvis at
    ``root`` [1, 3] turned by ``rotation`` [1, 3, 3]."""
    from ..robot import forward_kinematics, link_transforms, load_robot

    robot = load_robot()
    _, pos = link_transforms(q, root, rotation)
    index = {link.name: i for i, link in enumerate(robot.links)}
    segments = [(pos[0, index[j.parent]], pos[0, index[j.child]]) for j in robot.joints]
    fk = forward_kinematics(q, root, rotation)
    for end, link in (
        ("l_hand", "l_forearm"),
        ("r_hand", "r_forearm"),
        ("l_foot", "l_foot"),
        ("r_foot", "r_foot"),
        ("head", "head"),
    ):
        segments.append((pos[0, index[link]], fk[end][0]))
    return segments


def plot_filmstrip(motion: Motion, out: str | Path, frames: int = 6) -> Path:
    """The robot drawn at ``frames`` instants, seen from the side (x-z) and the front (y-z), standing
    on the floor where the grounded motion puts it and pitched as it pitches it (``grounding.ground``:
    down in a squat, tipped over the feet in a bow; each view is centred on the pelvis, whose
    forward travel is printed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from ..grounding import ground

    grounded = ground(motion)
    root, rotation = grounded.root_position, grounded.root_rotation
    times = np.linspace(0, motion.num_frames - 1, frames).astype(int)
    fig, axes = plt.subplots(2, frames, figsize=(2.2 * frames, 5.6), sharey=True)
    for k, t in enumerate(times):
        for row, (axis, label) in enumerate(((0, "side (x forward)"), (1, "front (y left)"))):
            ax = axes[row, k]
            for a, b in _skeleton(motion.positions[t : t + 1], root[t : t + 1], rotation[t : t + 1]):
                side = (
                    "tab:blue" if a[1] > 0.01 or b[1] > 0.01 else "tab:red" if a[1] < -0.01 or b[1] < -0.01 else "0.3"
                )
                ax.plot([a[axis], b[axis]], [a[2], b[2]], color=side, lw=3, solid_capstyle="round")
            ax.axhline(0, color="0.6", lw=1)
            centre = root[t, axis]
            ax.set_xlim(centre - 0.7, centre + 0.7)
            ax.set_ylim(-0.05, 1.7)
            ax.set_aspect("equal")
            ax.set_xticks([])
            if k == 0:
                ax.set_ylabel(label)
            if row == 0:
                ax.set_title(f"{motion.times[t]:.1f} s, x {root[t, 0]:+.2f} m", fontsize=9)
    fig.suptitle(f"{motion.text or 'motion'}  (blue: left, red: right)", fontsize=11)
    fig.tight_layout()
    out = Path(out)
    atomic.write_with(out, lambda tmp: fig.savefig(tmp, dpi=90, format=out.suffix.lstrip(".") or "png"))
    plt.close(fig)
    return out
