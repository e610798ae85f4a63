"""How long motions may be and at what rates they are written: the rules every layer shares.

One action (one segment of a prompt) lasts ``MIN_DURATION`` to ``MAX_DURATION`` seconds; a prompt
of several takes at most ``MAX_SEGMENTS`` of them and ``MAX_TOTAL`` seconds in all; motions are
written at ``MIN_FPS`` to ``MAX_FPS`` frames per second, ``FPS`` unless asked otherwise. A prompt
is at most ``MAX_TEXT_CHARS`` characters, wherever it comes in (the API, the CLI, the server).
``hold_last`` lengthens a motion by holding its last pose (a counted action in a longer clip, a
segment given more time).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the CLI reads these limits while it builds its options: no numpy at import
    import numpy as np

MIN_DURATION, MAX_DURATION = 1.0, 10.0  # seconds of one action (one segment)
MAX_SEGMENTS, MAX_TOTAL = 8, 30.0  # a multi-part prompt: at most this many segments and seconds
MAX_TEXT_CHARS = 1000  # 8 segments of the encoder's 32-token window fit in far less
MIN_FPS, MAX_FPS = 1.0, 1000.0  # frame rates a motion is written at
STAY_SECONDS = 2.0  # s a deepest pose kept ("squat and hold it") adds to the action, where no length is said
FPS = 50.0  # the rate of every motion written unless asked otherwise: the synthetic library's, the control loop's


def clip_duration(seconds: float) -> float:
    """``seconds`` brought into the range of one action (``MIN_DURATION`` to ``MAX_DURATION``)."""
    return float(min(max(seconds, MIN_DURATION), MAX_DURATION))


def hold_last(raw: np.ndarray, frames: int) -> np.ndarray:
    """``raw`` ([..., T, J]) lengthened to ``frames`` by holding its last pose."""
    import numpy as np

    tail = np.repeat(raw[..., -1:, :], frames - raw.shape[-2], axis=-2)
    return np.concatenate([raw, tail], axis=-2)
