"""The README's pictures of the Rerun viewer: a wave, a sequence and a validated squat from the
shipped model, rendered by the viewer itself (``textmotion view --screenshot``'s machinery).

    python eval/screenshots.py [--out docs]

Needs Chromium. Each recording is made paused, and the viewer's time cursor is moved to the
motion's pose furthest from its first (``key_time``: the wave's raised arm, the squat's bottom),
so the 3D view shows the action while the plots show the whole motion.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from textmotion.api import TextMotionModel
from textmotion.sim.validate import validate
from textmotion.viz.rerun import key_time, log_motions
from textmotion.viz.screenshot import screenshot

SHOTS = [  # file name, prompt, validate
    ("rerun_wave.png", "wave with your left hand", False),
    ("rerun_sequence.png", "raise your right arm, then step forward with the left foot, then lower it", False),
    ("rerun_squat.png", "do a deep squat", True),
]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("docs"))
    args = p.parse_args()
    model = TextMotionModel()
    with tempfile.TemporaryDirectory() as folder:
        for name, text, check in SHOTS:
            motion = model.generate(text, seed=0)[0]
            rrd = Path(folder) / f"{name}.rrd"
            log_motions([motion], path=rrd, validation=[validate(motion)] if check else None, play=False)
            at = key_time(motion)
            print(f"wrote {screenshot(rrd, args.out / name, at=at)}: {text!r} at {at:.2f} s", flush=True)


if __name__ == "__main__":
    main()
