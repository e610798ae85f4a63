"""textmotion: turn a sentence into a whole-body motion for a 14-joint humanoid, offline.

``textmotion.generate("wave goodbye")`` returns a list of :class:`Motion`. Everything but the
errors loads on first use (numpy with ``Motion``, torch and the text encoder with ``generate``), so
``import textmotion`` and the CLI's ``--version`` and ``--help`` stay fast.
"""

from typing import TYPE_CHECKING

from .errors import TextMotionError, UnknownActionError

__version__ = "0.1.0"  # the one place it is written: pyproject.toml reads it (tool.setuptools.dynamic)

if TYPE_CHECKING:
    from .motion import Motion, project
    from .robot import JOINT_NAMES

__all__ = [
    "JOINT_NAMES",
    "Motion",
    "TextMotionError",
    "UnknownActionError",
    "default_model",
    "generate",
    "interpret",
    "load_model",
    "plan",
    "project",
]


def __getattr__(name: str):
    if name in ("generate", "interpret", "plan", "load_model", "default_model"):
        from . import api

        return getattr(api, name)
    if name in ("Motion", "project"):
        from . import motion

        return getattr(motion, name)
    if name == "JOINT_NAMES":
        from .robot import JOINT_NAMES

        return JOINT_NAMES
    raise AttributeError(f"module 'textmotion' has no attribute {name!r}")
