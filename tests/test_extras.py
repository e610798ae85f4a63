"""A command whose optional extra is not installed says which to install, exit 2, one line."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from textmotion.cli import main
from textmotion.motion import Motion


@pytest.fixture
def clip(tmp_path):
    path = tmp_path / "still.npz"
    Motion(np.zeros((50, 14), dtype=np.float32), 50.0, "stand still").save(path)
    return path


@pytest.mark.parametrize(
    ("module", "argv", "extra"),
    [
        ("pybullet", ["validate", "{clip}"], "sim"),
        ("rerun", ["view", "{clip}"], "viz"),
        ("gymnasium", ["walk", "run", "--seconds", "1"], "walk"),
        ("fastapi", ["serve"], "serve"),
    ],
)
def test_a_missing_extra_is_named(module, argv, extra, clip, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, module, None)  # as on an install without the extra
    assert main([a.format(clip=clip) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"pip install 'textmotion[{extra}]'" in err[0]
