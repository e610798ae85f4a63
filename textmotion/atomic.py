"""Atomic file writes: every writer in textmotion goes through here, so an interrupted run
never leaves a half-written file behind (write to a temporary file beside it, then rename)."""

from __future__ import annotations

import json
import math
import os
import re
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any


@contextmanager
def atomic_path(path: str | os.PathLike, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; on success it replaces ``path`` in one rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix or path.suffix)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; a finished file gets the usual permissions
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text(path: str | os.PathLike, text: str) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def strict(obj: Any) -> Any:
    """``obj`` with every NaN or infinite float as None: JSON has no such numbers, and a bare
    ``NaN`` in a file is not JSON for any reader but Python's."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: strict(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [strict(v) for v in obj]
    return obj


def to_json(obj: Any, indent: int | None = None) -> str:
    """Strict JSON text (``strict``): what checkpoints, reports and results are written as."""
    return json.dumps(strict(obj), indent=indent, allow_nan=False)


def write_json(path: str | os.PathLike, obj: Any, indent: int | None = 2) -> None:
    write_text(path, to_json(obj, indent) + "\n")


def write_results(path: str | os.PathLike, lines: list[str], data: Any) -> None:
    """A results pair, as the scripts in ``eval/`` write them: the Markdown ``lines`` at ``path``,
    ``data`` as JSON beside it (the same name, ``.json``), and the lines printed."""
    path = Path(path)
    write_text(path, "\n".join(lines) + "\n")
    write_json(path.with_suffix(".json"), data)
    print("\n".join(lines))


def write_with(path: str | os.PathLike, writer: Callable[[Path], object]) -> None:
    """Call ``writer(tmp_path)`` and move the result into place atomically."""
    with atomic_path(path) as tmp:
        writer(tmp)


# mkstemp's names here: "." + the file's name + "." + 8 random characters + its suffix
_TEMPORARY = re.compile(r"^\..+\.[a-z0-9_]{8}(\.[A-Za-z0-9]+)?$")


def stale_temporaries(folder: str | os.PathLike) -> list[Path]:
    """Temporary files that ``atomic_path`` left in ``folder`` when its process was killed
    before it could rename or remove them."""
    folder = Path(folder)
    return sorted(p for p in folder.glob(".*") if p.is_file() and _TEMPORARY.match(p.name)) if folder.is_dir() else []
