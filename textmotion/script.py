"""Action scripts (the structured format an LLM or a person writes) rendered into a ``Motion``.

A script is a JSON list of actions, run one after another::

    [{"action": "MoveJoint", "params": {"joint_name": "r_shoulder_pitch", "target_angle": -1.5, "duration": 1.0}},
     {"action": "MoveMultipleJoints",
      "params": {"joint_angles": {"r_elbow_pitch": 1.2, "neck_pitch": 0.3}, "duration": 0.8}}]

Each move follows a minimum-jerk profile from where the joints are; the result is projected onto
the joint limits. Any problem raises :class:`ScriptError` naming the action's position.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .errors import TextMotionError
from .motion import Motion, ProjectionReport, project
from .robot import JOINT_NAMES, NUM_JOINTS
from .synth.timeline import Timeline
from .timing import FPS

ACTIONS = ("MoveJoint", "MoveMultipleJoints")


class ScriptError(TextMotionError):
    pass


def _number(value: Any, where: str, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScriptError(f"{where}: {what} must be a finite number, got {value!r}")
    return float(value)


def _joint(name: Any, where: str) -> str:
    if name not in JOINT_NAMES:
        raise ScriptError(f"{where}: unknown joint {name!r}; joints are {', '.join(JOINT_NAMES)}")
    return name


def parse(actions: Any) -> list[tuple[dict[str, float], float]]:
    """Validate a script: a list of (joint targets, duration) moves."""
    if not isinstance(actions, list) or not actions:
        raise ScriptError("a script must be a non-empty JSON list of actions")
    moves = []
    for i, action in enumerate(actions):
        where = f"action {i} ({action.get('action', '?') if isinstance(action, dict) else '?'})"
        if not isinstance(action, dict) or action.get("action") not in ACTIONS:
            got = action.get("action") if isinstance(action, dict) else action
            raise ScriptError(f"action {i}: unknown action {got!r}; use one of {', '.join(ACTIONS)}")
        params = action.get("params")
        if not isinstance(params, dict):
            raise ScriptError(f"{where}: missing 'params' object")
        if "duration" not in params:
            raise ScriptError(f"{where}: missing 'duration'")
        duration = _number(params["duration"], where, "duration")
        if duration <= 0:
            raise ScriptError(f"{where}: duration must be positive, got {duration:g}")
        if action["action"] == "MoveJoint":
            for key in ("joint_name", "target_angle"):
                if key not in params:
                    raise ScriptError(f"{where}: missing {key!r}")
            targets = {_joint(params["joint_name"], where): _number(params["target_angle"], where, "target_angle")}
        else:
            angles = params.get("joint_angles")
            if not isinstance(angles, dict) or not angles:
                raise ScriptError(f"{where}: 'joint_angles' must be a non-empty object of joint: angle")
            targets = {_joint(k, where): _number(v, where, f"angle of {k}") for k, v in angles.items()}
        moves.append((targets, duration))
    return moves


def render(actions: Any, fps: float = FPS, text: str = "") -> tuple[Motion, ProjectionReport]:
    """Render a parsed or raw script at ``fps`` and project it onto the limits."""
    timeline = Timeline(np.zeros(NUM_JOINTS), within_limits=False)
    for targets, duration in parse(actions):
        timeline.move(duration, **targets)
    motion = Motion(timeline.render(fps, timeline.t + 1.0 / fps), fps, text, {"source": "script"})
    return project(motion)


def load(path: str | Path) -> Any:
    path = Path(path)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ScriptError(f"{path}: cannot read: {e.strerror}") from None
    except UnicodeDecodeError:
        raise ScriptError(f"{path}: not UTF-8 text (an action script is a JSON file)") from None
    except json.JSONDecodeError as e:
        raise ScriptError(f"{path}:{e.lineno}:{e.colno}: bad JSON: {e.msg}") from None
