"""Physics: motion checks in PyBullet (``validate``), the walking environment and its PPO policy."""

from __future__ import annotations

import os
import sys
from functools import lru_cache


@lru_cache(maxsize=1)
def pybullet():
    """The ``pybullet`` module, without the "pybullet build time" line its C extension prints to the
    process's standard error on import: a line on every ``validate`` that says nothing to the user."""
    import ctypes

    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 2)
            import pybullet as pb

            ctypes.CDLL(None).fflush(None)  # C's stdio may still hold the line
    finally:
        os.dup2(saved, 2)
        os.close(saved)
    return pb
