"""Every command against a corpus of bad inputs, as a user would run them: exit 2, one line on
stderr naming what is wrong, never a traceback, and nothing written."""

import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad")
    (d / "empty.npz").write_bytes(b"")
    (d / "notzip.npz").write_text("hello")
    np.savez(d / "good.npz", positions=np.zeros((50, 14), np.float32), fps=np.float64(50), text=np.array("x"))
    good = (d / "good.npz").read_bytes()
    (d / "trunc.npz").write_bytes(good[: len(good) // 2])
    np.savez(d / "fpsarr.npz", positions=np.zeros((50, 14), np.float32), fps=np.array([50.0, 50.0]))
    np.savez(d / "strpos.npz", positions=np.array([["a"] * 14] * 50), fps=np.float64(50))
    (d / "list.json").write_text("[1, 2, 3]")
    (d / "strpos.json").write_text(json.dumps({"fps": 50, "positions": "abc"}))
    (d / "notutf8.json").write_bytes(b"\xff\xfe\x00")
    (d / "afile").write_text("x")
    (d / "adir").mkdir()
    (d / "bad.toml").write_text("steps = = 3")
    (d / "unknown.toml").write_text("[model]\ndimz = [1]\n")
    (d / "type.toml").write_text('steps = "many"\n')
    (d / "zero.toml").write_text("batch_size = 0\n")
    (d / "neglr.toml").write_text("lr = -1.0\n")
    (d / "badmap.json").write_text("{bad")
    (d / "listmap.json").write_text("[1, 2]")
    (d / "notevaluator.safetensors").write_text("nope")
    (d / "ds").mkdir()
    (d / "ds" / "manifest.jsonl").write_text('{"file": "a.npz", "text": 5, "fps": 50}\n')
    return d


CASES = [
    "validate empty.npz",
    "validate notzip.npz",
    "validate trunc.npz",
    "validate fpsarr.npz",
    "validate strpos.npz",
    "validate list.json",
    "validate strpos.json",
    "validate notutf8.json",
    "plot empty.npz",
    "plot good.npz --out x.xyz",
    "plot good.npz --out afile/x.png",
    "edit notzip.npz wave --out o.npz",
    "edit good.npz wave --end trunc.npz --out o.npz",
    "edit good.npz wave --keep legs --end good.npz --out o.npz",
    "edit good.npz wave --duration 20 --out o.npz",
    "walk run --reference list.json",
    "sample wave --seed 99999999999999999999999",
    "sample wave --fps 100000",
    "sample wave --out afile/x.npz",
    "sample wave --out adir",
    "sample wave --rerun out.txt",
    "sample wave --rerun afile/x.rrd",
    "sample ''",
    "sample wave --duration 12",
    "sample 'wave, then nod' --durations 3",
    "train --data ds --out afile",
    "train --data ds --out adir --resume",
    "train --data ds --out r1 --config bad.toml",
    "train --data ds --out r1 --config unknown.toml",
    "train --data ds --out r1 --config type.toml",
    "train --data ds --out r1 --config zero.toml",
    "train --data ds --out r1 --config neglr.toml",
    "train --data ds --data ds --mix -1 2 --out r1",
    "train --data ds --data ds --mix 0 0 --out r1",
    "train --data ds --out r1 --device cuda",
    "train --data ds --out r1 --device foo",
    "data import-csv good.npz --out d2 --text t --joint-map badmap.json",
    "data import-csv good.npz --out d2 --text t --joint-map listmap.json",
    "script notutf8.json --out o.npz",
    "eval --data ds --evaluator notevaluator.safetensors",
    "walk eval --motor-strength knee",
    "walk eval --motor-strength l_knee_pitch=abc",
    "walk eval --motor-strength foo=0.5",
    "walk eval --motor-strength l_knee_pitch=-1",
    "walk eval --obs-noise -1",
    "walk eval --obs-noise nan",
    "data synth --out afile --num 2",
]


def _run(cwd, case: str) -> tuple[str, subprocess.CompletedProcess]:
    import shlex

    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [sys.executable, "-m", "textmotion", *shlex.split(case)]
    return case, subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env, timeout=300)


@pytest.mark.slow
def test_bad_input_exits_2_with_one_line_and_writes_nothing(corpus):
    import torch

    before = sorted(p.name for p in corpus.iterdir())
    cases = [c for c in CASES if not (torch.cuda.is_available() and "--device cuda" in c)]
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(lambda c: _run(corpus, c), cases))
    failures = []
    for case, r in results:
        lines = [line for line in r.stderr.splitlines() if line.strip()]
        if r.returncode != 2 or len(lines) != 1 or "Traceback" in r.stderr:
            failures.append(f"{case}: exit {r.returncode}, stderr {r.stderr[-300:]!r}")
    assert not failures, "\n".join(failures)
    assert sorted(p.name for p in corpus.iterdir()) == before  # no output, no temporary file


def test_a_dataset_is_not_overwritten_without_overwrite(tmp_path):
    from textmotion.cli import main
    from textmotion.dataset import read_manifest

    out = tmp_path / "ds"
    assert main(["data", "synth", "--out", str(out), "--num", "3", "--workers", "1"]) == 0
    assert main(["data", "synth", "--out", str(out), "--num", "2", "--workers", "1"]) == 2
    assert len(read_manifest(out)) == 3
    assert main(["data", "synth", "--out", str(out), "--num", "2", "--workers", "1", "--append"]) == 0
    entries = read_manifest(out)
    assert len(entries) == 5 and len({e.file for e in entries}) == 5
    assert main(["data", "synth", "--out", str(out), "--num", "2", "--workers", "1", "--overwrite"]) == 0
    assert len(read_manifest(out)) == 2 and len(list((out / "clips").iterdir())) == 2


def test_the_classifier_fit_keeps_a_file_the_user_has(tmp_path, capsys):
    from textmotion.cli import main

    out = tmp_path / "mine.safetensors"
    out.write_bytes(b"the user's classifier")
    assert main(["understanding", "fit", "--out", str(out)]) == 2  # refused before any fitting
    assert "pass --overwrite" in capsys.readouterr().err and out.read_bytes() == b"the user's classifier"


def test_recipes_are_read_strictly(tmp_path):
    from textmotion.training import ConfigError, TrainConfig

    for text, word in [
        ("[model]\ndimz = 3\n", "dimz"),
        ("steps = 'many'\n", "steps"),
        ("lr = -1\n", "lr"),
        ("batch_size = 0\n", "batch_size"),
        ("[model]\nactivation = 'relu'\n", "activation"),
        ("steps = = 1", "TOML"),
    ]:
        (tmp_path / "r.toml").write_text(text)
        with pytest.raises(ConfigError, match=word):
            TrainConfig.from_toml(tmp_path / "r.toml")


def test_a_trained_run_is_not_replaced_without_overwrite(tmp_path, capsys):
    from textmotion.cli import main

    run = tmp_path / "run"
    run.mkdir()
    (run / "model.safetensors").write_bytes(b"the user's model")
    for extra in ([], ["--init", "default", "--heads-only"]):
        assert main(["train", "--data", str(tmp_path), "--out", str(run), *extra]) == 2  # refused before any work
        err = capsys.readouterr().err
        assert "already holds a trained run" in err and "--overwrite replaces it" in err
    assert (run / "model.safetensors").read_bytes() == b"the user's model"
    assert main(["train", "--data", str(tmp_path), "--out", str(tmp_path / "none"), "--resume"]) == 2
    assert "holds no run to resume" in capsys.readouterr().err
