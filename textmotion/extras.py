"""The optional parts of textmotion: a feature that needs a package the core install lacks asks for
it here, and a user who has not installed it gets one line naming the extra to install (exit 2).

    sim: pybullet      viz: rerun-sdk, websockets      walk: gymnasium, stable-baselines3
    mocap: bvhio       serve: fastapi, uvicorn         mujoco: mujoco
"""

from __future__ import annotations

import importlib.util

from .errors import TextMotionError


class MissingExtraError(TextMotionError):
    """A feature's package is not installed; the message names the extra that installs it."""


def installed(module: str) -> bool:
    """Whether ``module`` can be imported, without importing it."""
    return importlib.util.find_spec(module) is not None


def require(extra: str, what: str, *modules: str) -> None:
    """A ``MissingExtraError`` saying that ``what`` needs the extra ``extra`` unless every one of
    ``modules`` is installed (checked without importing them: the caller imports what it uses)."""
    missing = [m for m in modules if not installed(m)]
    if missing:
        raise MissingExtraError(f"{what} needs {', '.join(missing)}: pip install 'textmotion[{extra}]'")
