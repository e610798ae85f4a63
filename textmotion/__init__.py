"""textmotion: turn a sentence into a whole-body motion for a 14-joint humanoid, offline.

``textmotion.generate("wave goodbye")`` returns a list of :class:`Motion`. Heavy parts (torch,
the text encoder) load on first use, so ``import textmotion`` stays fast.
"""

from .errors import TextMotionError, UnknownActionError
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
    "project",
]


def __getattr__(name: str):
    if name == "__version__":  # read from the installed package's metadata, on first use
        from importlib.metadata import PackageNotFoundError, version

        try:
            return version("textmotion")
        except PackageNotFoundError:
            return "unknown"
    if name in ("generate", "interpret", "load_model", "default_model"):
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'textmotion' has no attribute {name!r}")
