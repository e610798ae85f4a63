"""How fast a BVH capture imports, against real time, at 100 frames per second.

    python eval/bvh_import_speed.py [--seconds 10] [--repeats 5] [--out eval/results/bvh_import.md]

The capture is PyBullet's DeepMimic dance written as a 25-joint CMU-named BVH file (the test
fixture ``tests/bvh_fixtures.py``), its frames interpolated to 100 fps and repeated to
``--seconds``. Timed: ``mocap.retarget_bvh`` (parse, forward kinematics, retargeting, resampling to
50 fps, the limits' projection), median of ``--repeats`` warm runs; and, for the choice of parser,
bvhio reading the same file with its keyframes (``bvhio.readAsBvh``), which this project replaces
by one numpy read of the MOTION block.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pybullet_data

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from bvh_fixtures import CMU_LAYOUT, write_from_deepmimic

from textmotion import atomic
from textmotion.bvh_import import read_bvh
from textmotion.mocap import retarget_bvh

FPS = 100.0


def capture(folder: Path, seconds: float) -> Path:
    """The dance at 100 fps for ``seconds``: frames interpolated, then the cycle repeated."""
    motions = Path(pybullet_data.getDataPath()) / "data" / "motions"
    path = write_from_deepmimic(motions / "humanoid3d_dance_a.txt", folder / "dance.bvh", CMU_LAYOUT)
    text = path.read_text()
    head, motion = text.split("MOTION\n")
    lines = motion.splitlines()
    step = float(lines[1].split()[-1])
    frames = np.array([[float(v) for v in row.split()] for row in lines[2:]])
    t = np.arange(len(frames)) * step
    grid = np.arange(0.0, t[-1], 1.0 / FPS)
    one = np.stack([np.interp(grid, t, frames[:, c]) for c in range(frames.shape[1])], axis=1)
    reps = int(np.ceil(seconds * FPS / len(one)))
    rows = np.concatenate([one] * reps)[: int(seconds * FPS)]
    body = "\n".join(" ".join(f"{v:.6f}" for v in r) for r in rows)
    path.write_text(f"{head}MOTION\nFrames: {len(rows)}\nFrame Time: {1.0 / FPS:.8f}\n{body}\n")
    return path


def timed(fn, repeats: int) -> float:
    fn()  # warm: imports and first-call costs are not what a batch of files pays
    runs = []
    for _ in range(repeats):
        started = time.perf_counter()
        fn()
        runs.append(time.perf_counter() - started)
    return statistics.median(runs)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--out", type=Path, default=Path("eval/results/bvh_import.md"))
    args = p.parse_args()

    import bvhio

    with tempfile.TemporaryDirectory() as tmp:
        path = capture(Path(tmp), args.seconds)
        import_s = timed(lambda: retarget_bvh(path), args.repeats)
        read_s = timed(lambda: read_bvh(path), args.repeats)
        bvhio_s = timed(lambda: bvhio.readAsBvh(str(path)), max(1, args.repeats // 2))
        joints = len(bvhio.readAsBvh(str(path), loadKeyFrames=False).Root.layout())
    result = {
        "seconds": args.seconds,
        "fps": FPS,
        "joints": joints,
        "import_s": import_s,
        "read_s": read_s,
        "real_time_factor": args.seconds / import_s,
        "bvhio_keyframes_s": bvhio_s,
        "bvhio_over_import": bvhio_s / import_s,
    }
    lines = [
        f"BVH import speed, measured by `python eval/bvh_import_speed.py` (CPU, {time.strftime('%Y-%m-%d')}):",
        "",
        f"A {args.seconds:g}-s capture at {FPS:g} fps, {joints} joints (CMU naming), "
        f"median of {args.repeats} warm runs.",
        "",
        "| what | seconds | against real time |",
        "|---|---|---|",
        f"| `retarget_bvh`: parse, FK, retarget, 50 fps, limits | {import_s:.3f} | {result['real_time_factor']:.0f}x |",
        f"| `read_bvh`: parse and Euler angles to rotations | {read_s:.3f} | {args.seconds / read_s:.0f}x |",
        f"| bvhio `readAsBvh` with keyframes (parse only) | {bvhio_s:.3f} | {args.seconds / bvhio_s:.0f}x |",
    ]
    atomic.write_results(args.out, lines, result)


if __name__ == "__main__":
    main()
