"""The base of every error textmotion raises for bad input: the CLI prints its message and exits 2."""


class TextMotionError(ValueError):
    pass
