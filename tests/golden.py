"""The shipped model's motions for a fixed set of prompts and seeds, recorded in
``tests/data/golden_motions.npz``, so that a change meant to preserve behaviour can prove it
(``tests/test_golden.py``).

    python tests/golden.py        # records them again (only when a change is meant to alter them)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

GOLDEN = Path(__file__).parent / "data" / "golden_motions.npz"

# (prompt, duration in seconds or None for the predicted length, seed): one action, a counted
# action, a named side, a travel, a sequence, simultaneous tracks, a whole-body kind
CASES: list[tuple[str, float | None, int]] = [
    ("wave goodbye", 4.0, 0),
    ("nod three times", None, 1),
    ("raise your left arm", 3.0, 2),
    ("walk forward", 4.0, 3),
    ("squat slowly", None, 4),
    ("wave, then nod", None, 5),
    ("walk while waving", 4.0, 6),
    ("clap twice", 4.0, 7),
]


def generate_cases() -> dict[str, np.ndarray]:
    """Each case's positions [frames, 14] under the key ``case_<i>``."""
    from textmotion.api import default_model

    model = default_model()
    return {
        f"case_{i}": model.generate(text, duration, seed=seed)[0].positions.astype(np.float64)
        for i, (text, duration, seed) in enumerate(CASES)
    }


if __name__ == "__main__":
    import torch

    torch.set_num_threads(1)  # as the test suite runs (tests/conftest.py): the same reduction order
    motions = generate_cases()
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(GOLDEN, **motions)
    print(f"wrote {GOLDEN}: {len(motions)} motions")
