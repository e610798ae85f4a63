"""``MotionDiffusion``: the UNet plus everything a checkpoint must carry to be used alone —
per-joint normalisation, the model frame rate, the text encoder it was trained with, the learned
"no text" embedding for classifier-free guidance — and the training loss and sampler loop.

Prediction target: x0 (the clean motion). With x0 the loss is directly on joint angles, so the
padding mask and a velocity term apply where they mean something (as in MDM), and the few-step
deterministic samplers use the prediction as it is. Epsilon prediction is poorly conditioned at
the high-noise end that a 10-step sampler starts from; x0 is not.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import torch
from torch import nn
from torch.nn import functional as F

from ..defaults import DEFAULT_GUIDANCE, DEFAULT_STEPS
from ..errors import TextMotionError
from ..motion import RESAMPLE_SPEED, limit_steps
from ..robot import NUM_JOINTS
from .schedule import SAMPLERS, Schedule
from .traced import TracedUNet
from .unet import Condition, MotionUNet


class CheckpointError(TextMotionError):
    pass


def within_limits(fps: float) -> Callable[[torch.Tensor], torch.Tensor]:
    """The ``constrain`` of ``MotionDiffusion.sample`` that ``generate`` draws with: each step's
    prediction [B, T, J] (radians, at ``fps``) onto the joint limits and ``RESAMPLE_SPEED`` of
    the velocity limits (``motion.limit_steps``), so the output rate's spline keeps them."""

    def constrain(x0: torch.Tensor) -> torch.Tensor:
        return torch.from_numpy(limit_steps(x0.detach().cpu().numpy(), fps, RESAMPLE_SPEED)[0]).to(x0)

    return constrain


@dataclass
class ModelConfig:
    dims: tuple[int, ...] = (32, 64, 128)
    cond_dim: int = 128
    kernel: int = 5
    attention_levels: int = 2
    clock_bands: int = 8
    # the UNet's nonlinearity (unet.ACTIVATIONS, where its cost is): Mish by default, as every
    # checkpoint from before the setting; the default recipe chooses SiLU
    activation: str = "mish"
    fps: float = 25.0  # the model's own frame rate; outputs are resampled to what the user asks
    text_dim: int = 384
    max_tokens: int = 32
    num_train_steps: int = 1000
    velocity_weight: float = 5.0  # joint steps are small next to angles: weigh them up
    encoder: dict = field(default_factory=dict)  # name, sha256, dim of the text encoder
    # The understanding classifier's labels (kinds, then refusal reasons), when the UNet is also
    # conditioned on its probabilities of the kinds; empty: conditioned on the text alone.
    kind_labels: tuple[str, ...] = ()
    kind_count: int = 0  # how many of kind_labels are kinds
    kind_drop: float = 0.15  # share of training rows whose kind is hidden, so the text alone still works
    # repetition counts 1..count_levels the UNet is told apart from the text ("nod three times":
    # 3, read by ``words.count``; 0 = none named); 0 levels: not conditioned on counts.
    # Hidden with the kind (kind_drop) and with the text (cond_drop).
    count_levels: int = 0
    # the duration head also reads what the understanding reads: the count level (one-hot, with
    # count_levels) and the kind probabilities (with kind_labels). The pooled embedding alone
    # hardly tells "kick three times" (5.3 s in the data) from "kick twice" (3.7 s), and reads the
    # kind of a phrasing it has never seen worse than the classifier does.
    duration_understanding: bool = True

    @classmethod
    def from_dict(cls, d: dict) -> ModelConfig:
        known = {k: v for k, v in d.items() if k in cls.__dataclass_fields__}
        for key in ("dims", "kind_labels"):
            if key in known:
                known[key] = tuple(known[key])
        return cls(**known)

    @classmethod
    def from_saved(cls, d: dict) -> ModelConfig:
        """The config a checkpoint or run saved: those from before ``duration_understanding``
        read the text alone, and those from before ``activation`` used Mish."""
        return cls.from_dict({"duration_understanding": False, "activation": "mish"} | d)


def blur_text(
    pooled: torch.Tensor, pad: torch.Tensor, noise: float, drop: float, generator: torch.Generator | None = None
) -> tuple[torch.Tensor, torch.Tensor]:
    """Training captions come from a few templates per kind, seen thousands of times each; a
    held-out phrasing lands between them. Gaussian noise on the unit-length pooled embedding and
    dropped tokens (the first one is always kept) make the UNet answer a neighbourhood of each
    training caption instead of the exact vector, and not lean on any single word."""
    if noise:
        pooled = F.normalize(
            pooled + noise * torch.randn(pooled.shape, device=pooled.device, generator=generator), dim=-1
        )
    if drop:
        dropped = torch.rand(pad.shape, device=pad.device, generator=generator) < drop
        dropped[:, 0] = False
        pad = pad | dropped
    return pooled, pad


def caption_counts(texts: list[str], levels: int) -> torch.Tensor:
    """[B] count levels of captions: the repetitions their words count (``words``),
    1..``levels``, else 0 (none named, or more than the model knows)."""
    from ..words import count

    found = [count(t) or 0 for t in texts]
    return torch.tensor([n if n <= levels else 0 for n in found], dtype=torch.long)


class MotionDiffusion(nn.Module):
    mean: torch.Tensor  # per-joint normalisation (buffers)
    std: torch.Tensor

    def __init__(self, config: ModelConfig):
        super().__init__()
        self.config = config
        self.unet = MotionUNet(
            NUM_JOINTS,
            config.text_dim,
            config.dims,
            config.cond_dim,
            config.kernel,
            config.attention_levels,
            config.clock_bands,
            config.activation,
        )
        # how long a caption's motion lasts in the data (log seconds): "nod twice" takes 1.7 s there,
        # and asked to fill 4 s the UNet would nod on; sequences and `--duration auto` ask this head.
        # A regression fitted after training (``training.fit_duration_head``) on the clean embedding.
        inputs = config.text_dim
        if config.duration_understanding:
            inputs += (config.count_levels + 1 if config.count_levels else 0) + config.kind_count
        # (frozen in the training loop, so that DDP does not wait for gradients it never gets)
        self.duration_head = nn.Sequential(nn.Linear(inputs, 128), nn.Mish(), nn.Linear(128, 1)).requires_grad_(False)
        # whether the words fix how many times ("nod three times"): then the action keeps its own
        # length and a longer clip holds still after it. A logistic probe fitted after training
        # (``training.fit_counted_head``); until then it answers "no" (zero weights, bias -10).
        # (a forked random stream: drawing its initial weights would shift training's; skip_init
        # would do too, but its meta-device path imports sympy, 0.6 s of every cold start)
        with torch.random.fork_rng(devices=[]):
            self.counted_head = nn.Linear(config.text_dim, 1).requires_grad_(False)
        nn.init.zeros_(self.counted_head.weight)
        nn.init.constant_(self.counted_head.bias, -10.0)
        if config.kind_labels:
            from ..understanding.classifier import HIDDEN

            # a frozen copy of the understanding classifier (``use_classifier`` fills it in): its
            # kind probabilities join the FiLM condition, so a phrasing the text layers have never
            # seen still asks for the kind the classifier reads in it
            self.kind_head = nn.Sequential(
                nn.Linear(config.text_dim, HIDDEN),
                nn.Mish(),
                nn.Dropout(0.0),
                nn.Linear(HIDDEN, len(config.kind_labels)),
            ).requires_grad_(False)
            self.kind_mlp = nn.Sequential(
                nn.Linear(config.kind_count, config.cond_dim), nn.Mish(), nn.Linear(config.cond_dim, config.cond_dim)
            )
        if config.count_levels:
            # zero at first: a count starts as no change to the condition, and learns what it adds
            self.count_embedding = nn.Embedding(config.count_levels + 1, config.cond_dim)
            nn.init.zeros_(self.count_embedding.weight)
        self.schedule = Schedule(config.num_train_steps)
        self.register_buffer("mean", torch.zeros(NUM_JOINTS))
        self.register_buffer("std", torch.ones(NUM_JOINTS))
        # "no text": a learned pooled vector and a single learned token (classifier-free guidance)
        self.null_pooled = nn.Parameter(torch.zeros(config.text_dim))
        self.null_token = nn.Parameter(torch.zeros(1, config.text_dim))
        self._traced: TracedUNet | None = None  # sampling's UNet, where ``trace`` asked for one

    @property
    def frame_multiple(self) -> int:
        return self.unet.downsample

    def normalize(self, x: torch.Tensor) -> torch.Tensor:
        return (x - self.mean) / self.std

    def denormalize(self, x: torch.Tensor) -> torch.Tensor:
        return x * self.std + self.mean

    def _text(self, pooled, tokens, pad, drop):
        """Replace the text of the rows in ``drop`` by the learned null text. (Always through
        torch.where, so the null text takes part in every training graph, as DDP requires.)"""
        if drop is None:
            return pooled, tokens, pad
        pooled = torch.where(drop[:, None], self.null_pooled.expand_as(pooled), pooled)
        null_tokens = torch.zeros_like(tokens)
        null_tokens[:, :1] = self.null_token
        tokens = torch.where(drop[:, None, None], null_tokens, tokens)
        null_pad = torch.ones_like(pad)
        null_pad[:, 0] = False
        pad = torch.where(drop[:, None], null_pad, pad)
        return pooled, tokens, pad

    def use_classifier(self, classifier) -> None:
        """Copy the understanding classifier's weights into the frozen kind head."""
        if tuple(classifier.labels) != self.config.kind_labels:
            raise CheckpointError("the understanding classifier's labels differ from the model's kind labels")
        self.kind_head.load_state_dict({k.removeprefix("net."): v for k, v in classifier.state_dict().items()})

    def kind_probabilities(self, pooled: torch.Tensor) -> torch.Tensor:
        """[B, kind_count]: the classifier's probabilities of the kinds, renormalised over them
        (a softmax over the kinds' logits alone)."""
        return torch.softmax(self.kind_head(pooled)[:, : self.config.kind_count], dim=-1)

    def _kind(self, pooled, hide):
        if not self.config.kind_labels:
            return None
        p = self.kind_probabilities(pooled)
        if hide is not None:
            p = torch.where(hide[:, None], torch.zeros_like(p), p)
        return self.kind_mlp(p)

    def _count(self, count, hide):
        if not self.config.count_levels or count is None:
            return None
        if hide is not None:
            count = torch.where(hide, torch.zeros_like(count), count)
        return self.count_embedding(count)

    def condition(self, length, frames: int, pooled, tokens, pad, drop=None, hide_kind=None, count=None) -> Condition:
        """The UNet's condition of clips of ``frames`` frames whose first ``length`` [B] are
        motion. ``drop``: rows without text (and kind and count); ``hide_kind``: rows with the
        text but no kind or count; ``count`` [B]: count levels."""
        hide = drop if hide_kind is None else (hide_kind if drop is None else drop | hide_kind)
        extra = self._kind(pooled, hide)
        counted = self._count(count, hide)
        if counted is not None:
            extra = counted if extra is None else extra + counted
        pooled, tokens, pad = self._text(pooled, tokens, pad, drop)
        return self.unet.condition(length, frames, pooled, tokens, pad, extra)

    def trace(self) -> None:
        """Sample with the UNet traced by TorchScript (``TracedUNet``: a snapshot of the weights
        as they are at the first pass, which it traces): a pass costs about 40% less."""
        self._traced = TracedUNet(self.unet)

    def denoise(self, x_t: torch.Tensor, t: torch.Tensor, condition: Condition) -> torch.Tensor:
        """Predicted normalised x0 [B, T, J] from normalised noisy motion [B, T, J] (by the traced
        UNet where ``trace`` asked for it and no gradient is wanted)."""
        unet = self.unet if self._traced is None or torch.is_grad_enabled() else self._traced
        return unet(x_t.transpose(1, 2), t, condition).transpose(1, 2)

    def duration_features(self, pooled: torch.Tensor, count: torch.Tensor | None = None) -> torch.Tensor:
        """The duration head's input [B, D]: the pooled embedding [B, text_dim] and, where the head
        reads the understanding (``duration_understanding``), the one-hot count level
        (``caption_counts``, [B]; None: none named) and the kind probabilities."""
        if not self.config.duration_understanding:
            return pooled
        parts = [pooled]
        if self.config.count_levels:
            if count is None:
                count = torch.zeros(len(pooled), dtype=torch.long, device=pooled.device)
            parts.append(F.one_hot(count.to(pooled.device), self.config.count_levels + 1).to(pooled.dtype))
        if self.config.kind_labels:
            parts.append(self.kind_probabilities(pooled))
        return torch.cat(parts, dim=-1)

    @torch.inference_mode()
    def predict_duration(self, pooled: torch.Tensor, count: torch.Tensor | None = None) -> torch.Tensor:
        """Seconds [B] that motions of these captions (their count levels ``count`` [B]) last in
        the training data."""
        return self.duration_head(self.duration_features(pooled, count))[:, 0].exp()

    @torch.inference_mode()
    def counted(self, pooled: torch.Tensor) -> torch.Tensor:
        """Probability [B] that these captions name a number of repetitions."""
        return torch.sigmoid(self.counted_head(pooled)[:, 0])

    def forward(self, *args, **kwargs) -> torch.Tensor:
        """The training loss (DistributedDataParallel hooks into forward)."""
        return self.loss(*args, **kwargs)

    def loss(
        self,
        motion,
        mask,
        pooled,
        tokens,
        pad,
        cond_drop: float = 0.1,
        text_noise: float = 0.0,
        token_drop: float = 0.0,
        generator=None,
        count=None,
    ) -> torch.Tensor:
        """Masked x0 loss (plus a velocity term) on a batch of radians [B, T, J], ``mask`` [B, T].
        ``text_noise`` and ``token_drop`` blur the text the UNet sees (see ``blur_text``). ``count``
        [B]: the captions' count levels (``caption_counts``), for a model conditioned on them."""
        x0 = self.normalize(motion)
        pooled, pad = blur_text(pooled, pad, text_noise, token_drop, generator)
        length = mask.sum(1)
        b = x0.shape[0]
        t = torch.randint(0, self.config.num_train_steps, (b,), device=x0.device, generator=generator)
        noise = torch.randn(x0.shape, device=x0.device, generator=generator)
        x_t = self.schedule.add_noise(x0, noise, t)
        drop = torch.rand(b, device=x0.device, generator=generator) < cond_drop
        hide_kind = None
        if self.config.kind_labels or self.config.count_levels:
            hide_kind = torch.rand(b, device=x0.device, generator=generator) < self.config.kind_drop
        pred = self.denoise(x_t, t, self.condition(length, x0.shape[1], pooled, tokens, pad, drop, hide_kind, count))
        m = mask[..., None].float()
        loss = (F.mse_loss(pred, x0, reduction="none") * m).sum() / (m.sum() * x0.shape[-1])
        if self.config.velocity_weight:
            mv = m[:, 1:] * m[:, :-1]
            dv = F.mse_loss(pred[:, 1:] - pred[:, :-1], x0[:, 1:] - x0[:, :-1], reduction="none")
            loss = loss + self.config.velocity_weight * (dv * mv).sum() / (mv.sum() * x0.shape[-1])
        return loss

    def sampling_condition(
        self, frames: int, padded: int, pooled, tokens, pad, guidance: float, count=None
    ) -> Condition:
        """The condition of every row of a sampler step's pass (``_x0``) on clips of ``frames``
        frames padded to ``padded``, computed once per sample: each row's text (the tracks'
        texts one after another, with ``part_masks``), then, for classifier-free ``guidance``,
        the same rows without text."""
        if pooled.dim() == 3:  # [K, B, D]: the tracks' rows one after another
            pooled, tokens, pad = pooled.flatten(0, 1), tokens.flatten(0, 1), pad.flatten(0, 1)
            count = None if count is None else count.flatten(0, 1)
        length = torch.full((len(pooled),), frames, device=pooled.device)
        if guidance == 1.0:
            return self.condition(length, padded, pooled, tokens, pad, count=count)
        drop = torch.arange(2 * len(pooled), device=pooled.device) >= len(pooled)
        pooled, tokens, pad, length = (torch.cat([a, a]) for a in (pooled, tokens, pad, length))
        return self.condition(
            length, padded, pooled, tokens, pad, drop, count=None if count is None else count.repeat(2)
        )

    def _x0(self, x, t: int, condition: Condition, guidance: float, part_masks=None, chains: int = 1):
        """The denoised prediction at one sampler step (at diffusion time ``t``), on the rows of
        ``condition`` (``sampling_condition``). With ``part_masks`` [K, J] the condition holds K tracks'
        texts and each track predicts its own joints, composed at every step (STMC's
        composition of body parts). With ``chains`` 2, ``x`` [2B, T, J] holds two chains: the
        composed motion, then the lead's own (the first track, which drives the most joints).
        The lead reads its own chain, where what others drive (another track's joints, a
        sequence's held pose) is left free, so a nodding head does not unsettle a run it never
        saw one with; the other tracks read the composed motion, so they move with the lead's
        timing and pose (DiffCollage's conditioning of one part on another). Returns x0 for
        every row of ``x``: the composed, then the lead's whole body."""
        if part_masks is None:
            return self._guided(x, t, condition, guidance)
        k, b = part_masks.shape[0], x.shape[0] // chains
        composed, lead = (x, x) if chains == 1 else x.chunk(2)
        preds = self._guided(torch.cat([lead] + [composed] * (k - 1)), t, condition, guidance).view(k, b, *x.shape[1:])
        out = (preds * part_masks[:, None, None, :].to(preds.dtype)).sum(0)
        return out if chains == 1 else torch.cat([out, preds[0]])

    def _guided(self, x, t: int, condition: Condition, guidance: float):
        """x0 of one text per row, with classifier-free ``guidance``: one batched pass for the
        conditional and unconditional predictions."""
        rows = x if guidance == 1.0 else torch.cat([x, x])
        pred = self.denoise(rows, torch.full((len(rows),), t, device=x.device, dtype=torch.long), condition)
        if guidance == 1.0:
            return pred
        cond, uncond = pred.chunk(2)
        return uncond + guidance * (cond - uncond)

    def padded_frames(self, frames: int) -> int:
        """The frames a sample of ``frames`` is drawn at: padded by at least the UNet's multiple, up
        to a multiple of it. A batch's training clips are padded to its longest, so the model
        learned a clip's end with padding after it; sampled flush with the window, the last two
        frames jumped (a caption of each kind: 0.008 rad a frame against 0.004 with 4 frames past
        the clip; a seated pose's hips fell from 1.18 to 0.98)."""
        return -(-(frames + self.frame_multiple) // self.frame_multiple) * self.frame_multiple

    @torch.inference_mode()
    def sample(
        self,
        pooled,
        tokens,
        pad,
        frames: int,
        steps: int = DEFAULT_STEPS,
        guidance: float = DEFAULT_GUIDANCE,
        sampler: str = "dpmpp",
        generator: torch.Generator | None = None,
        known: torch.Tensor | None = None,
        known_mask: torch.Tensor | None = None,
        lead_known_mask: torch.Tensor | None = None,
        part_masks: torch.Tensor | None = None,
        count: torch.Tensor | None = None,
        constrain: Callable[[torch.Tensor], torch.Tensor] | None = None,
        start: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """Motions [B, frames, J] in radians, drawn at ``padded_frames(frames)`` and the padding
        cut off. ``start``: the noise to start from [B, padded frames, J] (default: drawn from
        ``generator``), as distillation gives the student the teacher's. ``known``/``known_mask`` ([B, frames, J],
        radians and bool) fix parts of the motion (inpainting): after each step the known entries
        are put back at that noise level.
        ``part_masks`` [K, J] (bool, each joint in one track): pooled [K, B, D], tokens [K, B, L, D]
        and pad [K, B, L] hold K tracks' texts, each driving its joints (``_x0``).
        ``lead_known_mask`` (a subset of ``known_mask``): what of the known entries the lead
        track's own chain keeps (a sequence's seam, not the pose its other joints hold), the
        rest of them being known to the composed motion only. ``count``
        ([B], or [K, B] with tracks): count levels (``caption_counts``), for a model conditioned on them.
        ``constrain`` maps each step's denoised prediction [B, frames, J] (radians) onto what the
        caller allows, such as the velocity limits: the later steps then work from it, as PhysDiff
        projects onto physics, so the sample comes out within it rather than being clamped after."""
        # one method: the sampler's loop, with inpainting, tracks and constraints applied inside
        # each step, reads as the diffusers schedulers' ``set_timesteps`` / ``step`` loop does
        if sampler not in SAMPLERS:
            raise ValueError(f"unknown sampler {sampler!r}; use one of {', '.join(SAMPLERS)}")
        n = self.padded_frames(frames)
        device = pooled.device
        if lead_known_mask is not None and (part_masks is None or known_mask is None):
            raise ValueError("lead_known_mask needs part_masks and known_mask: it is what the lead keeps of them")
        # the composed motion and the lead's own (``_x0``), where the lead has something to be free of
        chains = 2 if part_masks is not None and (len(part_masks) > 1 or lead_known_mask is not None) else 1

        def noise() -> torch.Tensor:  # the same for both chains, so they agree on the lead's joints
            shape = (pooled.shape[-2], n, NUM_JOINTS)
            return torch.randn(shape, device=device, generator=generator).repeat(chains, 1, 1)

        if start is not None and start.shape != (pooled.shape[-2], n, NUM_JOINTS):
            raise ValueError(f"start must have shape {[pooled.shape[-2], n, NUM_JOINTS]}, got {list(start.shape)}")
        x = noise() if start is None else start.to(device).repeat(chains, 1, 1)
        b = x.shape[0]
        if known is not None:
            if known_mask is None:
                raise ValueError("known needs known_mask: which of its entries are fixed")
            lead_known_mask = known_mask if lead_known_mask is None else lead_known_mask
            known, known_mask = known.repeat(chains, 1, 1), torch.cat([known_mask, lead_known_mask][:chains])
            known_n = self.normalize(F.pad(known, (0, 0, 0, n - frames), mode="replicate") if n > frames else known)
            kmask = F.pad(known_mask.float(), (0, 0, 0, n - frames)).bool() if n > frames else known_mask
        s = SAMPLERS[sampler](self.schedule)
        s.set_timesteps(steps)
        condition = self.sampling_condition(frames, n, pooled, tokens, pad, guidance, count)
        for i, t in enumerate(s.timesteps):
            x0 = self._x0(x, int(t), condition, guidance, part_masks, chains)
            if known is not None:
                x0 = torch.where(kmask, known_n, x0)
            if constrain is not None:
                x0 = torch.cat([self.normalize(constrain(self.denormalize(x0[:, :frames]))), x0[:, frames:]], 1)
            x = s.step(x0, i, x)
            if known is not None and i + 1 < len(s.timesteps):
                noisy_known = self.schedule.add_noise(known_n, noise(), s.timesteps[i + 1].repeat(b))
                x = torch.where(kmask, noisy_known, x)
        return self.denormalize(x[: b // chains])[:, :frames]

    # -- checkpoints ---------------------------------------------------------------------------

    def save(self, folder: str | Path, extra: dict | None = None) -> Path:
        """Write ``model.safetensors`` and ``config.json`` into ``folder``, each atomically."""
        from safetensors.torch import save_file

        from .. import atomic

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        config = {**asdict(self.config), **(extra or {})}
        state = {k: v.detach().contiguous().cpu() for k, v in self.state_dict().items()}
        # the JSON config travels inside the weights file too, so a lone .safetensors is usable
        atomic.write_with(
            folder / "model.safetensors",
            lambda tmp: save_file(state, str(tmp), metadata={"config": atomic.to_json(config)}),
        )
        atomic.write_json(folder / "config.json", config)
        return folder / "model.safetensors"

    @classmethod
    def load(cls, path: str | Path, device: str = "cpu") -> tuple[MotionDiffusion, dict]:
        """Load from a checkpoint folder or its ``model.safetensors`` (never a pickle)."""
        from safetensors import safe_open
        from safetensors.torch import load_file

        path = Path(path)
        weights = path / "model.safetensors" if path.is_dir() else path
        if not weights.exists():
            raise CheckpointError(f"{weights}: no such checkpoint")
        try:
            with safe_open(str(weights), "pt") as f:
                meta = f.metadata() or {}
            config = json.loads(meta["config"])
            state = load_file(str(weights), device=device)
        except (KeyError, json.JSONDecodeError) as e:
            raise CheckpointError(f"{weights}: not a textmotion checkpoint (no config in its metadata)") from e
        except Exception as e:  # safetensors raises its own error types for a corrupt header
            raise CheckpointError(f"{weights}: cannot read checkpoint: {e}") from e
        model = cls(ModelConfig.from_saved(config))
        missing, unexpected = model.load_state_dict(state, strict=False)
        missing = [k for k in missing if not k.startswith("counted_head.")]  # older checkpoints: never counted
        if missing or unexpected:
            raise CheckpointError(
                f"{weights}: weights do not match the model config (missing {missing[:3]}, unexpected {unexpected[:3]})"
            )
        return model.to(device).eval(), config
