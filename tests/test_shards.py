"""Sharded datasets: writing, loading, checking, streaming each process's share, training."""

import json
from pathlib import Path

import numpy as np
import pytest

from textmotion.cli import main
from textmotion.dataset import DatasetError, ShardStream, check_dataset, is_sharded, load_dataset
from textmotion.synth import write_dataset
from textmotion.training import TrainConfig, train

TINY = Path(__file__).parent.parent / "train" / "tiny.toml"


@pytest.fixture(scope="module")
def sharded(tmp_path_factory):
    root = tmp_path_factory.mktemp("shards")
    return write_dataset(root / "sharded", 40, seed=3, workers=2, progress=False, shard_size=8)


def test_shards_hold_the_same_clips_as_files(sharded, tmp_path):
    files = write_dataset(tmp_path / "files", 40, seed=3, workers=1, progress=False)
    assert is_sharded(sharded) and not is_sharded(files)
    assert sorted(p.name for p in (sharded / "shards").iterdir()) == [f"{i:08d}.npy" for i in range(0, 40, 8)]
    a, b = load_dataset(sharded), load_dataset(files)
    assert [t for _, t, _ in a] == [t for _, t, _ in b]
    for (ma, _, _), (mb, _, _) in zip(a, b, strict=False):
        np.testing.assert_allclose(ma.positions, mb.positions, atol=1e-6)  # float32 shards
    report = check_dataset(sharded)
    assert report.ok() and report.clips == 40


def test_bad_shard_lines_name_file_and_line(sharded, tmp_path):
    lines = (sharded / "manifest.jsonl").read_text().splitlines()
    bad = json.loads(lines[1]) | {"start": 5, "stop": 5}
    beyond = json.loads(lines[2]) | {"stop": 10_000}
    root = tmp_path / "bad"
    (root / "shards").mkdir(parents=True)
    for shard in (sharded / "shards").iterdir():
        (root / "shards" / shard.name).write_bytes(shard.read_bytes())
    (root / "manifest.jsonl").write_text("\n".join([lines[0], json.dumps(bad), json.dumps(beyond)]) + "\n")
    errors = check_dataset(root).errors
    assert any("manifest.jsonl:2" in e and "'start' < 'stop'" in e for e in errors)
    assert any("manifest.jsonl:3" in e and "the shard has" in e for e in errors)


def test_each_process_streams_its_own_shards_reshuffled_every_epoch(sharded):
    train_clips = len(load_dataset(sharded, split="train"))
    streams = [ShardStream(sharded, rank, 2, seed=0) for rank in range(2)]
    for epoch in range(3):
        mine = [{s[0].file.name for s in stream.epoch_shards(epoch)} for stream in streams]
        assert mine[0].isdisjoint(mine[1]) and len(mine[0]) == len(mine[1]) == 2  # 5 shards: one left out
    orders = [[s[0].file.name for s in streams[0].epoch_shards(e)] for e in range(6)]
    assert len({tuple(o) for o in orders}) > 1, "the shard order must change between epochs"
    seen = [texts[0] for (_, texts, _), _ in zip(streams[0], range(train_clips * 2), strict=False)]
    assert len(set(seen)) > train_clips // 3  # an endless stream over epochs
    with pytest.raises(DatasetError, match="shards for 6 processes"):
        ShardStream(sharded, 0, 6)


def test_training_streams_a_sharded_dataset_and_mixes_datasets(sharded, tmp_path, capsys):
    cfg = TrainConfig.from_toml(TINY)
    cfg.steps, cfg.checkpoint_every = 12, 12
    out = train(sharded, tmp_path / "run", cfg, progress=False)
    config = json.loads((out / "config.json").read_text())
    assert config["step"] == 12 and config["clips"] == len(load_dataset(sharded, split="train"))
    files = write_dataset(tmp_path / "files", 12, seed=4, workers=1, progress=False)
    assert (
        main(
            [
                "train",
                "--data",
                str(sharded),
                "--data",
                str(files),
                "--mix",
                "0.3",
                "0.7",
                "--config",
                str(TINY),
                "--steps",
                "6",
                "--out",
                str(tmp_path / "mixed"),
            ]
        )
        == 0
    )
    assert json.loads((tmp_path / "mixed" / "config.json").read_text())["mix"] == [0.3, 0.7]
    assert (
        main(["train", "--data", str(files), "--mix", "1", "2", "--config", str(TINY), "--out", str(tmp_path / "x")])
        == 2
    )
    assert "one share per --data" in capsys.readouterr().err


def test_cli_writes_shards(tmp_path):
    assert (
        main(["data", "synth", "--out", str(tmp_path / "d"), "--num", "10", "--shard-size", "4", "--workers", "1"]) == 0
    )
    assert len(list((tmp_path / "d" / "shards").glob("*.npy"))) == 3 and check_dataset(tmp_path / "d").ok()
