"""Which action a prompt names, or why it names none: a small classifier on the pooled text
embedding, trained on the synthetic library's captions and on the refusal phrasings.

Labels are the 43 kinds and the refusal reasons of ``negatives.REASONS``. A prompt is refused
when the refusal reasons together get more probability than ``REFUSE_AT``. ``fit`` trains it
from the templates' training split only and measures it on the held-out templates and the
held-out refusal phrasings; the shipped weights (``assets/understanding.safetensors``) come from
``textmotion understanding fit`` (recipe in ``train/README.md``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from .. import atomic
from ..errors import TextMotionError
from ..text import TextEncoder, check_compatible, check_pinned
from .negatives import REASONS, gibberish, split

REFUSE_AT = 0.5
# sha256 of the shipped classifier (`textmotion understanding fit`'s run, train/README.md): a changed
# or damaged file is refused, as the diffusion model's and the text encoder's are
DEFAULT_SHA256 = "b8a6df6f4b743ec1c8cbcce927514f629084f91a79b74371401858b6a6f1d77a"
HIDDEN = 256


@dataclass
class FitConfig:
    # captions drawn (side, modifiers, frames) from each training template: 32 read held-out
    # phrasings better than 8 did (95.5% of kinds right against 94.9%)
    captions_per_template: int = 32
    negatives_per_phrase: int = 32  # framed variants of each refusal phrasing, as many as for a template
    gibberish: int = 600  # random keyboard mashes and emoji strings among the "not an action" examples
    steps: int = 6000  # AdamW steps
    batch_size: int = 512
    lr: float = 2e-3
    weight_decay: float = 1e-2
    dropout: float = 0.1
    input_noise: float = 0.03  # Gaussian noise on the unit pooled embedding: a margin around each caption
    seed: int = 0


class ClassifierError(TextMotionError):
    pass


def default_path() -> Path:
    return Path(str(resources.files("textmotion") / "assets" / "understanding.safetensors"))


class KindClassifier(nn.Module):
    """pooled [B, D] -> logits [B, len(labels)]: kinds first, then refusal reasons."""

    def __init__(self, labels: list[str], dim: int, dropout: float = 0.0):
        super().__init__()
        self.labels = labels
        self.kinds = [label for label in labels if label not in REASONS]
        self.net = nn.Sequential(nn.Linear(dim, HIDDEN), nn.Mish(), nn.Dropout(dropout), nn.Linear(HIDDEN, len(labels)))

    def forward(self, pooled: torch.Tensor) -> torch.Tensor:
        return self.net(pooled)

    @torch.inference_mode()
    def probabilities(self, pooled: np.ndarray) -> np.ndarray:
        self.eval()
        return F.softmax(self(torch.as_tensor(np.atleast_2d(pooled), dtype=torch.float32)), dim=-1).numpy()

    def save(self, path: str | Path, info: dict) -> None:
        from safetensors.torch import save_file

        meta = {"labels": json.dumps(self.labels), "info": json.dumps(info)}
        atomic.write_with(
            Path(path),
            lambda tmp: save_file({k: v.contiguous() for k, v in self.state_dict().items()}, str(tmp), metadata=meta),
        )

    @classmethod
    def load(cls, path: str | Path | None = None, encoder: TextEncoder | None = None) -> tuple[KindClassifier, dict]:
        from safetensors import safe_open

        if not path:
            path = default_path()
            check_pinned(path, DEFAULT_SHA256, "the shipped understanding model", ClassifierError)
        path = Path(path)
        try:
            with safe_open(str(path), "pt") as f:
                meta = f.metadata()
                state = {k: f.get_tensor(k) for k in f.keys()}  # noqa: SIM118 (safe_open is not iterable)
        except (OSError, RuntimeError, ValueError) as e:
            raise ClassifierError(f"{path}: cannot read the understanding model: {e}") from None
        info = json.loads(meta["info"])
        if encoder is not None:
            check_compatible(info["encoder"], encoder.info)
        model = cls(json.loads(meta["labels"]), state["net.0.weight"].shape[1])
        model.load_state_dict(state)
        return model.eval(), info


def examples(part: str, cfg: FitConfig, rng: np.random.Generator) -> tuple[list[str], list[str]]:
    """(texts, labels) of one part ("train" or "heldout"): captions of the kinds' templates of that
    split, and framed refusal phrasings of that part with gibberish."""
    from ..synth import KINDS, PREFIXES, SUFFIXES, captions, draw_tags

    texts, labels = [], []
    split_name = "train" if part == "train" else "heldout"
    per = cfg.captions_per_template if part == "train" else 2
    for name, k in sorted(KINDS.items()):
        n_templates = len(k.templates)
        for _ in range(per * n_templates):
            tags = draw_tags(k, rng, split_name)
            caps, _ = captions(k, tags, rng, 1)
            texts += caps
            labels += [name] * len(caps)
    per_negative = cfg.negatives_per_phrase if part == "train" else 3
    for reason in REASONS:
        for phrase in split(reason, part):
            for _ in range(per_negative):
                texts.append(f"{rng.choice(PREFIXES)}{phrase}{rng.choice(SUFFIXES)}".strip())
                labels.append(reason)
    n_gibberish = cfg.gibberish if part == "train" else 100
    texts += gibberish(rng, n_gibberish)
    labels += ["not_an_action"] * n_gibberish
    return texts, labels


def fit(encoder: TextEncoder, cfg: FitConfig | None = None, progress: bool = True) -> tuple[KindClassifier, dict]:
    """Train the classifier on the training templates and phrasings; measure it on the held-out ones."""
    from ..kinds import KINDS

    cfg = cfg or FitConfig()
    rng = np.random.default_rng(cfg.seed)
    torch.manual_seed(cfg.seed)
    labels = sorted(KINDS) + list(REASONS)
    parts = {part: examples(part, cfg, rng) for part in ("train", "heldout")}
    data = {
        part: (torch.from_numpy(encoder.pooled(texts, progress)), torch.tensor([labels.index(y) for y in ys]))
        for part, (texts, ys) in parts.items()
    }
    x, y = data["train"]
    model = KindClassifier(labels, x.shape[1], cfg.dropout)
    # classes are weighted to count equally: the refusal reasons have far fewer examples than the kinds
    weight = 1.0 / torch.bincount(y, minlength=len(labels)).clamp(min=1).float()
    weight = weight / weight.mean()
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    model.train()
    for _ in range(cfg.steps):
        idx = torch.randint(len(x), (cfg.batch_size,))
        noisy = F.normalize(x[idx] + cfg.input_noise * torch.randn(cfg.batch_size, x.shape[1]), dim=-1)
        loss = F.cross_entropy(model(noisy), y[idx], weight=weight)
        opt.zero_grad()
        loss.backward()
        opt.step()
    report = {part: measure(model, data[part][0].numpy(), [labels[i] for i in data[part][1]]) for part in data}
    report["config"] = cfg.__dict__
    return model.eval(), report


def measure(model: KindClassifier, pooled: np.ndarray, truth: list[str]) -> dict:
    """Kind accuracy on action prompts, their refusal rate, and the refusal rate of the others."""
    probs = model.probabilities(pooled)
    refused = _refusal_mass(model, probs) > REFUSE_AT
    kind_of = [model.kinds[i] for i in probs[:, : len(model.kinds)].argmax(1)]
    positive = np.array([t not in REASONS for t in truth])
    per_kind: dict[str, list[int]] = {}
    for t, k, r, pos in zip(truth, kind_of, refused, positive, strict=False):
        if pos:
            per_kind.setdefault(t, []).append(int(k == t and not r))
    return {
        "positives": int(positive.sum()),
        "negatives": int((~positive).sum()),
        "kind_accuracy": float(np.mean([k == t for t, k, p in zip(truth, kind_of, positive, strict=False) if p])),
        "positives_refused": float(refused[positive].mean()),
        "negatives_refused": float(refused[~positive].mean()) if (~positive).any() else None,
        "per_kind": {k: float(np.mean(v)) for k, v in sorted(per_kind.items())},
    }


def _refusal_mass(model: KindClassifier, probs: np.ndarray) -> np.ndarray:
    return probs[:, len(model.kinds) :].sum(1)


__all__ = [
    "REFUSE_AT",
    "ClassifierError",
    "FitConfig",
    "KindClassifier",
    "default_path",
    "examples",
    "fit",
    "measure",
]
