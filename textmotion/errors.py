"""The base of every error textmotion raises for bad input: the CLI prints its message and exits 2."""


class TextMotionError(ValueError):
    pass


class UnknownActionError(TextMotionError):
    """A prompt (or one segment of it) names no action the model knows, or needs a body this robot
    lacks. ``nearest`` holds the closest actions it does know; ``reason`` the key of the refusal
    (``understanding.negatives.REASONS``). The CLI exits 3."""

    def __init__(self, message: str, nearest: list[str], reason: str | None = None):
        super().__init__(message)
        self.nearest = nearest
        self.reason = reason
