import os
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("TEXTMOTION_CACHE", os.path.join(os.path.dirname(__file__), "..", "runs", ".test-cache"))

import pytest
import torch

# one thread: the suite's models are tiny, and CI machines have two cores to share
torch.set_num_threads(1)


TINY = Path(__file__).parent.parent / "train" / "tiny.toml"


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    """A dataset of 48 clips and a model trained on it in seconds by ``train/tiny.toml``."""
    from textmotion.synth import write_dataset
    from textmotion.training import TrainConfig, train

    root = tmp_path_factory.mktemp("tiny")
    data = write_dataset(root / "data", 48, seed=1, workers=1, progress=False)
    cfg = TrainConfig.from_toml(TINY)
    out = train(data, root / "run", cfg, progress=False)
    return data, out, cfg
