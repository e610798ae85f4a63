"""``textmotion eval``: every held-out caption scored by its kind's rule checks beside the real
clip, and the contrastive figures, written as JSON and Markdown."""

import json
from pathlib import Path

from textmotion.cli import main
from textmotion.dataset import load_dataset

EVALUATOR = Path(__file__).parent.parent / "eval" / "results" / "evaluator.safetensors"


def test_eval_scores_each_held_out_caption_and_writes_the_tables(tiny_run, tmp_path, capsys):
    data, run, _ = tiny_run
    out = tmp_path / "eval"
    code = main(
        ["eval", "--model", str(run), "--data", str(data), "--out", str(out), "--per-kind", "1"]
        + ["--evaluator", str(EVALUATOR), "--candidates", "1", "--steps", "2"]
    )
    assert code == 0
    result = json.loads((out / "results.json").read_text())
    heldout_kinds = {t["kind"] for _, _, t in load_dataset(data, split="heldout")}
    assert {r["kind"] for r in result["rows"]} == heldout_kinds == set(result["kinds"])
    s = result["summary"]
    assert s["cases"] == len(result["rows"]) == len(heldout_kinds)
    assert s["semantic_accuracy"] == sum(r["passed"] for r in result["rows"]) / s["cases"]
    assert s["real_semantic_accuracy"] > 0.5  # the synthetic clips pass their own checks
    assert 0 <= s["r_precision"]["top1"] <= s["r_precision"]["top3"] <= 1 and s["fid"] >= 0
    assert "| semantic accuracy |" in (out / "results.md").read_text() and "wrote" in capsys.readouterr().out
