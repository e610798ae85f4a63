"""Physics: motion checks in PyBullet (``validate``), the walking environment and its PPO policy."""

from __future__ import annotations

import os
import sys
from functools import lru_cache

# PyBullet's position motors (an implicit PD, stable even on the arms' tiny roll inertia, where an
# explicit PD at these rates is not), capped at the URDF's effort limits, in the validator and
# the walking environment alike. Gains are PyBullet's dimensionless error-reduction factors.
POSITION_GAIN = 0.3
VELOCITY_GAIN = 1.0
# m: a pelvis this far below where the motion puts it has fallen (below 0.55 m for a body standing
# straight; a squat's own pelvis goes lower than that)
FALL_DROP = 0.24


@lru_cache(maxsize=1)
def pybullet():
    """The ``pybullet`` module, without the "pybullet build time" line its C extension prints to the
    process's standard error on import: a line on every ``validate`` that says nothing to the user."""
    import ctypes

    from ..extras import require

    require("sim", "physics (validate, the standing check of generated motions)", "pybullet")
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
