import os

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("TEXTMOTION_CACHE", os.path.join(os.path.dirname(__file__), "..", "runs", ".test-cache"))

import torch

# one thread: the suite's models are tiny, and CI machines have two cores to share
torch.set_num_threads(1)
