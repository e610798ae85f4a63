"""Files are written whole, and JSON is strict JSON."""

import json
import math

import pytest

from textmotion import atomic


def test_json_files_hold_no_bare_nan(tmp_path):
    path = tmp_path / "r.json"
    atomic.write_json(path, {"error": math.nan, "figures": [1.0, math.inf, -math.inf], "nested": {"x": (2, math.nan)}})
    text = path.read_text()
    assert "NaN" not in text and "Infinity" not in text
    parsed = json.loads(text, parse_constant=lambda c: pytest.fail(f"non-standard JSON constant {c}"))
    assert parsed == {"error": None, "figures": [1.0, None, None], "nested": {"x": [2, None]}}
    assert not atomic.stale_temporaries(tmp_path)
