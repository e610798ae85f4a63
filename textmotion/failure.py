"""What a judged motion fails: one typed condition, from the rule checks of its words or from
physics, and the joints it is about.

``semantics`` (the words) and ``sim.validate`` (the standing replay) write them; ``choice`` and the
generation path read them: a track of "walk while waving" is not judged by conditions about
joints another track drives, and draws are ranked by the words' failures first, then physics'.
The text is what a person reads (``Motion.metadata["checks"]["failed"]``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

Source = Literal["words", "physics"]


@dataclass(frozen=True)
class Failure:
    source: Source  # "words": a rule check of what the words ask; "physics": the standing replay
    text: str  # the condition, as a person reads it ("4 repetitions, not 2")
    joints: tuple[str, ...] = ()  # the joints it is about where they are not the kind's own; () = its own

    def within(self, where: str) -> Failure:
        """The same failure placed in a part of the prompt ("segment 2", a track's kind)."""
        return replace(self, text=f"{where}: {self.text}")

    def __str__(self) -> str:
        return self.text


def rank(failed: list[Failure]) -> tuple[int, int]:
    """Draws compared by what they fail: the checks of the words first, then physics."""
    physics = sum(f.source == "physics" for f in failed)
    return len(failed) - physics, physics


def texts(failed: list[Failure]) -> list[str]:
    """The failures as a person reads them, for a motion's metadata."""
    return [f.text for f in failed]
