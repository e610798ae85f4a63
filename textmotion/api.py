"""The Python API: ``generate(text)`` on the shipped default model, ``load_model(path)`` for others.

text -> plan (``understanding``: segments, tracks, kinds, sides, counts, holds) -> encoder ->
diffusion sampler at the model's frame rate -> low-pass, resampling to the requested fps and
joint-limit projection -> judge (``judge``: the words, balance, the standing check; failing
draws replaced by candidates) -> ``Motion`` with its metadata."""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import judge
from .choice import counted, found, verdict
from .defaults import (
    DEFAULT_CANDIDATES,
    DEFAULT_GUIDANCE,
    DEFAULT_SAMPLER,
    DEFAULT_STEPS,
    LOW_PASS_HZ,
    TRACK_GUIDANCE,
)
from .errors import TextMotionError
from .failure import Failure, rank, texts
from .motion import RESAMPLE_SPEED, Motion, limit_steps, low_pass, project
from .timing import (
    FPS,
    MAX_DURATION,
    MAX_FPS,
    MAX_SEGMENTS,
    MAX_TEXT_CHARS,
    MAX_TOTAL,
    MIN_DURATION,
    MIN_FPS,
    STAY_SECONDS,
    clip_duration,
    hold_last,
)
from .understanding.plain import plain_text

if TYPE_CHECKING:
    from .understanding import Plan, Reading

RETIMES = 2  # redraws at another length where a counted action shows the wrong number of repetitions
SEQUENCE_DRAWS = 4  # whole sequences drawn to be executed, until the tracker executes one
SEQUENCE_PHYSICS = "not judged: a sequence's segments are judged by their words"  # unless executed
# A clip this many times the predicted length of a counted action is longer than the action
# itself: 95% of the training clips whose words name a count last at most 1.17x the shipped
# model's prediction (1.22x of the held-out ones). Within it the requested length is kept (it
# may be the action's true length).
COUNT_SLACK = 1.2


class GenerationError(TextMotionError):
    """Bad arguments to generate(); the message says which and why."""


def _check_candidates(candidates: int) -> None:
    if not 1 <= candidates <= 64:
        raise GenerationError(f"candidates must be in 1..64, got {candidates}")


# The models shipped in textmotion/assets, by the name ``--model`` and ``load_model`` take: their
# folder and the sha256 of their weights (a changed or damaged file is refused)
SHIPPED = {
    # train/default.toml's run: DPM-Solver++, 8 steps
    "default": ("default_model", "5d1ae4a0da2993c4ebb03f0040efcb1129aba9ceba901aa1ff9dbf2bd121a433"),
    # textmotion distill (--student-steps 2 --steps 8000 on 6000 clips) of the default, the teacher
    # named in its config: DDIM, 2 steps
    "fast": ("fast_model", "716d960b91f15fc21fff438e5cb7730b673a9a97ef6ed3c5f8b20aee0320c058"),
}


def shipped_model_path(name: str = "default") -> Path:
    """The weights of the shipped model ``name`` (a key of ``SHIPPED``)."""
    return Path(str(resources.files("textmotion") / "assets" / SHIPPED[name][0] / "model.safetensors"))


def default_model_path() -> Path:
    return shipped_model_path("default")


def resolve_model(path: str | Path | None) -> tuple[Path, str | None]:
    """A checkpoint's weights path and, for a shipped model, its name: ``path`` None is the
    default, a name of ``SHIPPED`` that is not a path on disk is that model."""
    if path is None or (str(path) in SHIPPED and not Path(path).exists()):
        name = "default" if path is None else str(path)
        return shipped_model_path(name), name
    return Path(path), None


def _batched(a: np.ndarray | None, dtype, b: int, device):
    """``a`` [frames, 14] as a tensor repeated for a batch of ``b`` (None stays None)."""
    import torch

    return None if a is None else torch.as_tensor(np.asarray(a, dtype=dtype), device=device)[None].expand(b, -1, -1)


def _smoothed(raw: np.ndarray, fps: float, known: np.ndarray | None, known_mask: np.ndarray | None) -> np.ndarray:
    """Raw draws [N, frames, 14] low-passed at ``LOW_PASS_HZ``, the ``known`` entries (a
    sequence's seam, a held joint) kept exactly, and the per-step limits imposed again."""
    smoothed = low_pass(raw, fps, LOW_PASS_HZ)
    if known is not None and known_mask is not None:
        smoothed = np.where(known_mask, known, smoothed)
    # the filter's side lobes may overshoot a limit the sampler kept by a few percent: kept again
    return limit_steps(smoothed, fps, RESAMPLE_SPEED)[0].astype(np.float32)


def _shown(active: int, clip: int, fps: float, model_fps: float) -> int | None:
    """The action's frames (``active`` of ``clip`` at ``model_fps``) in the output at ``fps``, where
    a held pose follows them (else None): what the words are judged on."""
    return round(active * fps / model_fps) if clip > active else None


@dataclass(frozen=True)
class _Options:
    """How ``generate`` draws and judges: its arguments, as it was given them."""

    num_samples: int
    seed: int | None  # the first sample's; None: fresh randomness
    guidance: float | None  # None: the model's sampling default
    steps: int | None
    fps: float  # of the motions returned
    sampler: str | None
    candidates: int  # draws per motion to choose from
    balance: bool
    physics: bool  # judge one action's draws in physics
    execute: bool  # ... by the tracker's execution, not the standing check


class TextMotionModel:
    """A loaded diffusion checkpoint together with the text encoder it was trained with."""

    def __init__(
        self,
        path: str | Path | None = None,
        text_encoder: str | Path | None = None,
        device: str = "cpu",
        jit: bool = True,
    ):
        """``jit``: sample with the UNet traced by TorchScript (``MotionDiffusion.trace``), traced
        at the first sample (about 0.4 s on 2 CPU cores), after which a draw costs about 40% less;
        False for a process that samples once."""
        from .diffusion.model import MotionDiffusion
        from .text import TextEncoder, check_compatible

        self.path, shipped = resolve_model(path)
        if shipped is not None:
            from .text import check_pinned

            check_pinned(self.path, SHIPPED[shipped][1], f"the shipped {shipped} model's weights file", GenerationError)
        self.model, self.config = MotionDiffusion.load(self.path, device=device)
        if jit:
            self.model.trace()
        self.encoder = TextEncoder(text_encoder)
        check_compatible(self.config.get("encoder", {}), self.encoder.info)
        self.device = device
        self._interpreter = None

    @property
    def interpreter(self):
        """The understanding of prompts (kinds, modifiers, refusals), loaded on first use."""
        if self._interpreter is None:
            from .understanding import Interpreter

            self._interpreter = Interpreter(self.encoder, backward_kinds=self.config.get("backward_kinds", ()))
        return self._interpreter

    def segments(self, text: str) -> list[str]:
        """The prompt's segments, one action each ("robot, wave hello" is one; "wave, then nod" two)."""
        return self._segmented(text)[0]

    def _segmented(self, text: str) -> tuple[list[str], dict[str, Reading]]:
        """``segments``, and the readings of the pieces the segmentation had to classify on the
        way (most prompts' only segment), so that they are not classified again."""
        from .understanding.segments import segments as split

        read: dict[str, Reading] = {}

        def is_action(parts: list[str]) -> list[bool]:
            readings = self.interpreter.read(parts)
            read.update(zip(parts, readings, strict=True))
            return [r.reason != "not_an_action" for r in readings]

        segments, resolved = self.interpreter.second_actions(split(self._nonempty(text), is_action))
        read.update(resolved)
        if len(segments) > MAX_SEGMENTS:
            raise GenerationError(f"{len(segments)} segments; a prompt takes at most {MAX_SEGMENTS}")
        self._check_tokens(segments)
        return segments, read

    def _check_tokens(self, texts: list[str]) -> None:
        """A ``GenerationError`` for a text longer than the model reads (``max_tokens``)."""
        window = self.model.config.max_tokens
        for text in texts:
            if (n := self.encoder.count_tokens(text)) > window:
                raise GenerationError(
                    f"{text[:40]!r}...: {n} tokens, but the model reads at most {window} "
                    "per action: shorten it or split it into actions with 'then'"
                )

    def interpret(self, text: str):
        """What the prompt asks for, per segment (``understanding.Reading``: kind, side, count,
        tempo, size, or the refusal and why)."""
        segments, read = self._segmented(text)
        from .understanding import back_up, in_parts

        fresh = iter(self.interpreter.read([s for s in segments if s not in read]))
        # a copy each: a segment said twice ("wave, then wave") is two readings
        return in_parts(back_up([copy.deepcopy(read[s]) if s in read else next(fresh) for s in segments]))

    def plan(self, text: str) -> Plan:
        """The prompt read once (``understanding.Plan``): what ``explain`` prints, and what
        ``generate`` takes instead of the text so that it does not read the words again."""
        from .understanding import Plan

        return Plan(text, self.interpret(text))

    def _text_batch(self, texts: list[str]):
        import torch

        from .text import pad_tokens

        self._check_tokens(texts)
        window = self.model.config.max_tokens
        embs = self.encoder.encode(texts)
        tokens, pad = pad_tokens([e.tokens for e in embs], window)
        pooled = np.stack([e.pooled for e in embs])
        return tuple(torch.from_numpy(a).to(self.device) for a in (pooled, tokens, pad))

    @staticmethod
    def _nonempty(text: str) -> str:
        text = (text or "").strip()
        if not text:
            raise GenerationError('text is empty: say what the robot should do, e.g. "wave goodbye"')
        if len(text) > MAX_TEXT_CHARS:
            raise GenerationError(f"text is {len(text)} characters; a prompt takes at most {MAX_TEXT_CHARS}")
        return text

    @property
    def sampling(self) -> dict[str, Any]:
        """The sampler and steps this checkpoint draws with unless asked otherwise: its own where
        its config names them (a distilled student's), else ``DEFAULT_SAMPLER`` at ``DEFAULT_STEPS``."""
        return {"sampler": DEFAULT_SAMPLER, "steps": DEFAULT_STEPS} | self.config.get("sampling", {})

    def _check(
        self, text: str, duration: float, steps: int | None, guidance: float | None, sampler: str | None
    ) -> tuple[str, int, float, str]:
        text = self._nonempty(text)
        if not MIN_DURATION <= duration <= MAX_DURATION:
            raise GenerationError(f"duration must be between {MIN_DURATION:g} and {MAX_DURATION:g} s, got {duration:g}")
        steps = self.sampling["steps"] if steps is None else steps
        sampler = self.sampling["sampler"] if sampler is None else sampler
        if not 1 <= steps <= self.model.config.num_train_steps:
            raise GenerationError(f"steps must be in 1..{self.model.config.num_train_steps}, got {steps}")
        guidance = DEFAULT_GUIDANCE if guidance is None else guidance
        if not 0 <= guidance <= 20:
            raise GenerationError(f"guidance must be in 0..20, got {guidance:g}")
        return text, steps, guidance, sampler

    def _generator(self, seed: int | None):
        import torch

        generator = torch.Generator(self.device)
        generator.manual_seed(int(seed) if seed is not None else int(np.random.default_rng().integers(2**63)))
        return generator

    def _sample(
        self,
        reading,
        frames: int,
        num_samples: int,
        generator,
        guidance: float,
        steps: int,
        sampler: str,
        known: np.ndarray | None = None,
        known_mask: np.ndarray | None = None,
        lead_known_mask: np.ndarray | None = None,
        apart: bool = False,
    ) -> np.ndarray:
        """Raw samples [N, frames, 14] at the model's frame rate (not projected) for the text of
        ``reading`` (an ``understanding.Reading``; with tracks, each track's text drives its joints;
        ``lead_known_mask``: see ``MotionDiffusion.sample``). ``apart``: each track is drawn as an
        action of the whole body and gives its joints to the sample, as SINC composes body parts."""
        import torch

        from .diffusion.model import within_limits
        from .modifiers import inpaint, realise

        b = num_samples
        known, known_mask, lead_known_mask = inpaint(reading, frames, known, known_mask, lead_known_mask)
        k, km, lkm = (
            _batched(a, dtype, b, self.device)
            for a, dtype in ((known, np.float32), (known_mask, bool), (lead_known_mask, bool))
        )
        from .robot import JOINT_NAMES

        tracks, (pooled, tokens, pad), masks, count = self._tracks(reading)
        texts = [t.text for t in tracks]
        fps = self.model.config.fps
        if apart and lkm is not None:
            raise ValueError("tracks drawn apart keep no lead's known frames: lead_known_mask needs them together")
        # together: one draw whose every step each track's text drives on its joints; apart: a
        # draw per track (its text alone), each giving the sample its joints; a counted one lasts
        # as long as its count, then holds ("stomp and clap": one stomp, not three while clapping)
        together = [slice(None)] if not apart else [slice(i, i + 1) for i in range(len(tracks))]
        shared = {"steps": steps, "guidance": guidance, "sampler": sampler, "generator": generator}
        shared |= {"lead_known_mask": lkm, "part_masks": None if apart else masks, "constrain": within_limits(fps)}
        raw = torch.zeros(b, frames, len(JOINT_NAMES), device=self.device)
        for i, t in enumerate(together):
            counted = apart and tracks[i].count is not None
            n = min(frames, max(2, round(self._predicted_seconds(texts[t], pooled[t]) * fps))) if counted else frames
            pooled_b, tokens_b, pad_b = [a[t, None].expand(-1, b, *a.shape[1:]) for a in (pooled, tokens, pad)]
            drawn = self.model.sample(
                pooled_b,
                tokens_b,
                pad_b,
                n,
                known=None if k is None else k[:, :n],
                known_mask=None if km is None else km[:, :n],
                count=None if count is None else count[t, None].expand(-1, b),
                **shared,
            )
            drawn = torch.cat([drawn, drawn[:, -1:].expand(-1, frames - n, -1)], dim=1)
            raw = drawn if not apart else torch.where(masks[t][0, None, None], drawn, raw)
        return realise(reading, _smoothed(raw.cpu().numpy(), fps, known, known_mask))

    def _tracks(self, reading) -> tuple[list, tuple, Any, Any]:
        """``reading``'s tracks, the lead first (it drives the most joints), with their texts
        encoded (pooled, tokens, padding), their joint masks [K, 14] and count levels: "walk
        while waving": each track's text drives its joints; one action is one track of every
        joint (its mask all ones)."""
        import torch

        from .robot import JOINT_NAMES
        from .understanding import Track

        tracks = reading.tracks or [Track(reading.text, reading.kind, reading.side, list(JOINT_NAMES), reading.count)]
        tracks = sorted(tracks, key=lambda t: -len(t.joints))
        texts = [t.text for t in tracks]
        masks = torch.tensor([[j in t.joints for j in JOINT_NAMES] for t in tracks], device=self.device)
        return tracks, self._text_batch(texts), masks, self._counts(texts, [t.count for t in tracks])

    def _counts(self, texts: list[str], read: list[int | None] | None = None):
        """The texts' count levels for a model conditioned on counts (None for one that is not):
        the count the understanding ``read`` where there is one ("squat": one), else the words'."""
        from .diffusion.model import caption_counts

        levels = self.model.config.count_levels
        if not levels:
            return None
        counts = caption_counts(texts, levels)
        for i, n in enumerate(read or []):
            if n is not None and n <= levels:
                counts[i] = n
        return counts.to(self.device)

    def _draw(
        self,
        reading,
        frames: int,
        num_samples: int,
        candidates: int,
        seed: int | None,
        judged: Callable[[np.ndarray], tuple[Any, list[Failure]]],
        **sampling,
    ) -> list[tuple[Any, list[Failure]]]:
        """``num_samples`` judged draws: ``judged`` turns a raw sample [frames, 14] into what is
        kept and the conditions it fails. A draw that fails is replaced by the first of
        ``candidates - 1`` more (drawn for all such at once) that passes, or else by the one
        failing the fewest conditions (``failure.rank``); so a prompt the model gets right costs one draw."""
        generator = self._generator(seed)
        results = [judged(r) for r in self._sample(reading, frames, num_samples, generator, **sampling)]
        again = [i for i, (_, failed) in enumerate(results) if failed]
        if again and candidates > 1:
            more = self._sample(reading, frames, len(again) * (candidates - 1), generator, **sampling)
            for i, group in zip(again, more.reshape(len(again), candidates - 1, *more.shape[1:]), strict=False):
                for r in group:
                    kept, failed = judged(r)
                    if rank(failed) < rank(results[i][1]):
                        results[i] = (kept, failed)
                    if not failed:
                        break
        return results

    def sample_raw(
        self,
        text: str,
        frames: int,
        seed: int | None = None,
        guidance: float | None = None,
        steps: int | None = None,
        sampler: str | None = None,
        known: np.ndarray | None = None,
        known_mask: np.ndarray | None = None,
        candidates: int = 1,
        judge_from: int = 0,
        reading=None,
        lead_known_mask: np.ndarray | None = None,
    ) -> np.ndarray:
        """One raw sample [frames, 14] at the model's frame rate; ``known``/``known_mask`` inpaint.
        With ``candidates`` > 1, draws until one whose frames from ``judge_from`` on pass the rule
        checks of what ``text`` asks (``_draw``); ``reading`` is its understanding, if the caller
        has read it already."""
        # the segment's own length: the frames before ``judge_from`` overlap the previous one's
        seconds = max(MIN_DURATION, (frames - judge_from) / self.model.config.fps)
        text, steps, guidance, sampler = self._check(text, seconds, steps, guidance, sampler)
        _check_candidates(candidates)
        if reading is None:
            reading = self.interpreter.read([text])[0]
        fps = self.model.config.fps

        def by_words(r: np.ndarray) -> tuple[np.ndarray, list[Failure]]:
            return r, verdict(Motion(r[judge_from:], fps, text), reading)

        return self._draw(
            reading,
            frames,
            1,
            candidates,
            seed,
            by_words,
            guidance=guidance,
            steps=steps,
            sampler=sampler,
            known=known,
            known_mask=known_mask,
            lead_known_mask=lead_known_mask,
        )[0][0]

    def predict_duration(self, text: str) -> float:
        """Seconds that motions captioned like ``text`` last in the training data (1 to 10):
        "nod twice" is short, "wave three times slowly" long. Actions at the same time ("run in place
        while nodding") last as long as the longest of them: the data has no captions with "while"."""
        return self._reading_seconds(self.interpreter.read([self._nonempty(text)])[0])

    def _reading_seconds(self, reading) -> float:
        """``predict_duration`` of what the understanding read (its tracks' texts, if any), and
        ``STAY_SECONDS`` more where its deepest pose is kept."""
        texts = [t.text for t in reading.tracks] or [reading.text]
        seconds = self._predicted_seconds(texts, self._text_batch(texts)[0])
        return clip_duration(seconds + STAY_SECONDS) if reading.stays else seconds

    def _predicted_seconds(self, texts: list[str], pooled) -> float:
        """The longest of the texts' (pooled embeddings ``pooled``) predicted lengths, in seconds
        within the limits."""
        seconds = self.model.predict_duration(pooled, self._counts(texts)).max().item()
        return float(np.clip(seconds, MIN_DURATION, MAX_DURATION))

    def action_seconds(self, text: str, duration: float) -> float:
        """How much of a ``duration``-second clip the action of ``text`` takes: all of it, unless the
        words fix how many times (the counted head) and the clip is over ``COUNT_SLACK`` times the
        predicted length (the duration head); "nod three times" in 4 s is three nods in about
        2.2 s, then standing still."""
        text = self._nonempty(text)
        pooled, _, _ = self._text_batch([text])
        if self.model.counted(pooled)[0].item() <= 0.5:
            return duration
        natural = self._predicted_seconds([text], pooled)
        return duration if duration <= COUNT_SLACK * natural else natural

    def action_frames(self, text: str, duration: float, frames: int) -> int:
        """``action_seconds`` in model frames, within a clip of ``frames`` (``duration`` seconds)."""
        seconds = self.action_seconds(text, duration)
        return min(frames, max(2, round(seconds * self.model.config.fps)))

    def generate(
        self,
        text: str | Plan,
        duration: float | None = None,
        num_samples: int = 1,
        seed: int | None = None,
        guidance: float | None = None,
        steps: int | None = None,
        fps: float = FPS,
        sampler: str | None = None,
        durations: list[float] | None = None,
        allow_unknown: bool = False,
        candidates: int = DEFAULT_CANDIDATES,
        balance: bool = True,
        physics: bool = True,
        execute: bool = False,
    ) -> list[Motion]:
        """``num_samples`` motions for ``text`` (or its ``plan``), projected onto the limits and (``balance``) kept
        balanced over the feet (``balance.balance``, where that changes no check of the words).

        One action: ``duration`` seconds (None: as long as such motions last in the data,
        ``predict_duration``); when the words name a count, the action keeps its own length
        (``action_seconds``) and the last pose is held for the rest. Several ("wave, then nod"):
        a sequence (``compose.sequence``) whose segments last ``durations`` (one each), or share
        ``duration`` in proportion to their predicted lengths, or (None) each its predicted length.
        A length the words say ("march in place for 5 seconds", ``Reading.seconds``) is the one
        used where the call asks none (``duration``, ``durations``); one asked of the call wins, and
        ``metadata["length_overridden"]`` names the words' it set aside.
        A prompt naming no known action, or one this body cannot do, raises
        ``UnknownActionError`` unless ``allow_unknown``. Each motion (each segment of a sequence)
        is the first of ``candidates`` draws that passes the rule checks of what its words ask
        (``choice``) and, for one action with ``physics``, stays up in the validator's standing
        check where it stands or sits (``sim.standing.standing_failures``: a draw on still legs
        well inside its support passes by the centre of mass and zero-moment point, any other is
        replayed in PyBullet, about 0.2 s a 4-s draw on 2 CPU cores; not for the kinds the replay
        cannot pass, ``INFEASIBLE``);
        ``metadata["checks"]`` lists what the kept one fails, if any. ``execute``: each motion is
        also executed by the tracking policy in physics, its report in ``metadata["execution"]``,
        and the draws are judged by that execution instead of the standing check (a draw the
        tracker falls with fails), the ``INFEASIBLE`` kinds too; a sequence is drawn whole again
        where the tracker falls with it."""
        # one method: the public entry, its arguments checked and turned into one plan and one set
        # of options in the order the docstring tells them, before the one-action or sequence path
        from .understanding import Plan

        plan = text if isinstance(text, Plan) else self.plan(text)
        text, readings = plan.text, (plan if allow_unknown else plan.check()).readings
        if num_samples < 1:
            raise GenerationError(f"num_samples must be at least 1, got {num_samples}")
        if not MIN_FPS <= fps <= MAX_FPS:
            raise GenerationError(f"fps must be in {MIN_FPS:g}..{MAX_FPS:g}, got {fps:g}")
        _check_candidates(candidates)
        if execute:
            from .extras import require

            require("walk", "executing motions in physics", "gymnasium", "stable_baselines3", "pybullet")
        understanding = [r.to_dict() for r in readings]
        said = [r.seconds for r in readings]  # "march in place for 5 seconds"
        overridden = any(said) and (duration is not None or durations is not None)
        if any(said) and not overridden:
            if len(readings) == 1:
                duration = said[0]
            else:
                durations = [s or self._reading_seconds(r) for s, r in zip(said, readings, strict=True)]
        options = _Options(num_samples, seed, guidance, steps, fps, sampler, candidates, balance, physics, execute)
        if len(readings) > 1 or durations is not None:
            out = self._generate_sequence(text, readings, duration, durations, options)
        else:
            out = self._generate_one(readings[0], duration, options)
        ignored = sorted({w for r in readings for w in r.ignored})
        for m in out:
            m.metadata["understanding"] = understanding
            m.metadata["ignored"] = ignored  # words of the prompt nothing read (``Reading.ignored``)
            if overridden:  # the length asked of the call over the one the words say
                m.metadata["length_overridden"] = ", ".join(f"{s:g} s" for s in said if s)
            if len(readings) == 1 and readings[0].tracks:
                m.metadata["tracks"] = [asdict(t) for t in readings[0].tracks]
        if execute:  # what the robot does with it in physics (``sim.track_ppo.execute``)
            from .sim.track_ppo import default_tracker
            from .sim.track_ppo import execute as run

            policy = default_tracker()
            for m in out:  # a draw the judge executed has its report already (``judge.execution_failures``)
                if "execution" not in m.metadata:
                    m.metadata["execution"] = run(m, policy).to_dict()
        return out

    def _generate_sequence(
        self,
        text: str,
        readings: list,
        duration: float | None,
        durations: list[float] | None,
        o: _Options,
    ) -> list[Motion]:
        """``generate`` for several segments: ``compose.sequence`` per sample, each judged by its
        segments' words (``judge.failures``) and balanced where that changes none of them; to be
        executed, whole sequences are drawn (up to ``SEQUENCE_DRAWS``) until the tracker executes
        one that passes its words."""
        from .compose import sequence

        lengths = self._segment_durations(readings, duration, durations)
        seeds = [None] * o.num_samples if o.seed is None else [o.seed + i for i in range(o.num_samples)]
        executed = o.execute and o.physics and o.candidates > 1
        out = []
        for s in seeds:
            best: tuple[Motion, list[Failure]] | None = None
            for draw in range(SEQUENCE_DRAWS if executed else 1):
                m = sequence(
                    self,
                    text,
                    readings,
                    lengths,
                    # the other samples' seeds are s + 1 ... s + num_samples - 1
                    seed=None if s is None else s + o.num_samples * draw,
                    fps=o.fps,
                    guidance=o.guidance,
                    steps=o.steps,
                    sampler=o.sampler,
                    candidates=o.candidates,
                )
                failed = judge.failures(m, readings)
                if o.balance:
                    m, failed = judge.balanced(m, readings, failed)
                if executed and not failed:
                    failed = judge.execution_failures(m)
                if best is None or rank(failed) < rank(best[1]):
                    best = (m, failed)
                if not failed:
                    break
            assert best is not None
            m, failed = best
            m.metadata["checks"] = {
                "candidates": o.candidates,
                "failed": texts(failed),
                "physics": judge.EXECUTED if executed else SEQUENCE_PHYSICS,
            }
            out.append(m)
        return out

    def _segment_durations(self, readings: list, total: float | None, durations: list[float] | None) -> list[float]:
        """Seconds per segment (``readings``, one each): as given, or ``total`` shared in proportion
        to the predicted lengths."""
        segments = [r.written for r in readings]  # as the user wrote them: "clap 10 times (1 of 2)"
        if durations is not None:
            if len(durations) != len(segments):
                noun = "segment" if len(segments) == 1 else "segments"
                raise GenerationError(f"{len(durations)} durations for {len(segments)} {noun}: {segments}")
            lengths = [float(d) for d in durations]
        else:
            lengths = [self._reading_seconds(r) for r in readings]
            if total is not None:
                lengths = [total * d / sum(lengths) for d in lengths]
        for seg, d in zip(segments, lengths, strict=False):
            if not MIN_DURATION <= d <= MAX_DURATION:
                why = f" (its share of {total:g} s)" if durations is None and total is not None else ""
                raise GenerationError(
                    f"segment {seg!r}: {d:.2f} s{why}; a segment lasts {MIN_DURATION:g} to {MAX_DURATION:g} s"
                )
        if sum(lengths) > MAX_TOTAL:
            each = ", ".join(f"{seg!r} {d:.1f} s" for seg, d in zip(segments, lengths, strict=True))
            raise GenerationError(f"the segments last {sum(lengths):.1f} s in all ({each}); at most {MAX_TOTAL:g} s")
        return lengths

    def _generate_one(self, reading, duration: float | None, o: _Options) -> list[Motion]:
        """``generate`` of one segment: its draws judged (``judge``), drawn again where they fail
        (``_again``) and re-timed where the count is off (``_recount``), then finished."""
        num_samples, seed, fps, candidates, balance = o.num_samples, o.seed, o.fps, o.candidates, o.balance
        text = reading.text
        predicted = duration is None
        seconds = self._reading_seconds(reading) if duration is None else duration
        guidance_default = o.guidance is None
        text, steps, guidance, sampler = self._check(text, seconds, o.steps, o.guidance, o.sampler)
        model_fps = self.model.config.fps
        frames = max(2, round(seconds * model_fps))
        active = frames if predicted else self.action_frames(text, seconds, frames)
        sampling = {
            "guidance": TRACK_GUIDANCE if reading.tracks and guidance_default else guidance,
            "steps": steps,
            "sampler": sampler,
        }

        kinds = [t.kind for t in reading.tracks] or [reading.kind]
        physics_judge = judge.physics_judge(o.physics, candidates, kinds, o.execute)

        def judge_at(active: int) -> Callable:
            # a predicted length is the action's; a requested one holds the last pose after it, or
            # grows to the action's where the count needs more time than was asked
            clip = max(active, round(MIN_DURATION * model_fps)) if predicted else max(active, frames)

            def judged(r: np.ndarray):
                # labelled with the words as written ("walk backwards"), not as the model read them ("walk")
                label = reading.written
                projected, report = project(Motion(hold_last(r, clip), model_fps, label).resample(fps))
                shown = _shown(active, clip, fps, model_fps)
                projected, failed = judge.judge(projected, [reading], shown, balance, physics_judge)
                return (projected, report, active), failed

            return judged

        drawn = self._draw(reading, active, num_samples, candidates, seed, judge_at(active), **sampling)
        read_as, drawn_how = self._again(drawn, reading, active, candidates, seed, judge_at(active), sampling, guidance)
        for i in range(num_samples if candidates > 1 else 0):
            drawn[i] = self._recount(
                drawn[i],
                read_as[i],
                frames if not predicted else None,
                candidates,
                None if seed is None else seed + 1 + RETIMES * i,
                judge_at,
                drawn_how[i],
            )
        info = {"model": str(self.path), "seed": seed, "steps": steps, "guidance": sampling["guidance"]}
        info |= {"sampler": sampler, "duration_predicted": predicted}
        checks = {"candidates": candidates, "physics": physics_judge}
        asked = None if duration is None else (frames, duration)
        out = [self._finished(d, i, reading, fps, balance, asked, info, checks) for i, d in enumerate(drawn)]
        for m, r, how in zip(out, read_as, drawn_how, strict=True):
            if r is not reading:
                m.metadata["drawn_as"] = r.text  # what the model read (``understanding.plain``)
            if how.get("apart"):
                m.metadata["tracks_drawn_apart"] = True
        return out

    def _finished(
        self,
        drawn: tuple,
        i: int,
        reading,
        fps: float,
        balance: bool,
        asked: tuple[int, float] | None,
        info: dict,
        checks: dict,
    ) -> Motion:
        """Sample ``i``'s kept draw as the motion returned: balanced where it failed its words too
        (a best effort), and its metadata: ``info``, its lengths, the projection's report and
        ``checks`` with what it fails; ``asked``: the frames and seconds of a requested length."""
        model_fps = self.model.config.fps
        (projected, report, action), failed = drawn
        clip = projected.num_frames * model_fps / fps
        if balance and "balance" not in projected.metadata:  # a best effort, failing its words
            shown = _shown(action, round(clip), fps, model_fps)
            projected, failed = judge.balanced(projected, [reading], failed, shown)
        projected.metadata = {
            **projected.metadata,  # the balance projection's report
            **info,
            "sample": i,
            "duration_s": projected.duration,
            "held_s": (clip - action) / model_fps,
            "projection": report.to_dict(),
            "checks": checks | {"failed": texts(failed)},
        }
        if asked is not None and clip > asked[0]:
            what = counted(reading)
            n = what[2] if what else reading.count
            projected.metadata["lengthened"] = (
                f"{n} repetitions take {clip / model_fps:.1f} s; {asked[1]:g} s were asked"
            )
        return projected

    def _again(
        self,
        drawn: list,
        reading,
        active: int,
        candidates: int,
        seed: int | None,
        judged: Callable,
        sampling: dict,
        guidance: float,
    ) -> tuple[list, list[dict]]:
        """The judged ``drawn`` samples no draw of which passes drawn again, in place: from the
        captions' words (``understanding.plain``), and actions at the same time that no draw does
        together each on its own (``_sample``'s ``apart``, at the ``guidance`` of one action, not
        the tracks'); what each kept draw was drawn from (the reading) and how (the sampling)."""
        n = len(drawn)
        read_as, drawn_how = [reading] * n, [sampling] * n
        failing = [i for i, (_, failed) in enumerate(drawn) if failed] if candidates > 1 else []
        plain = plain_text(reading) if failing else None
        said = replace(reading, text=plain) if plain not in (None, reading.text) else None
        ways = [] if said is None else [(said, sampling)]
        ways += [(reading, sampling | {"guidance": guidance, "apart": True})] if failing and reading.tracks else []
        for way, how in ways:
            for i in [i for i in failing if drawn[i][1]]:
                again = None if seed is None else seed + 1 + RETIMES * n + i
                redrawn = self._draw(way, active, 1, candidates, again, judged, **how)[0]
                if rank(redrawn[1]) < rank(drawn[i][1]):
                    drawn[i], read_as[i], drawn_how[i] = redrawn, way, how
        return read_as, drawn_how

    def _recount(
        self,
        drawn: tuple,
        reading,
        asked: int | None,
        candidates: int,
        seed: int | None,
        judge_at: Callable,
        sampling: dict,
    ) -> tuple:
        """A judged draw whose action shows the wrong number of repetitions ("jump five times" in
        the length predicted for it, two claps that came out as four) drawn again, up to
        ``RETIMES`` times, at the length the repetitions it shows ask for: within the ``asked``
        frames first where a length was asked, else anywhere in 0.5 to 10 s."""
        fps = self.model.config.fps
        what = counted(reading)
        for attempt in range(RETIMES):
            (motion, _, action), failed = drawn
            n = found(motion, reading) if failed else None
            if n is None or what is None or n == what[2]:
                break
            retimed = min(round(MAX_DURATION * fps), round(action * what[2] / max(1, n)))
            if asked is not None and action < asked < retimed:
                retimed = asked
            if retimed == action or retimed < MIN_DURATION * fps / 2:
                break
            redrawn = self._draw(
                reading, retimed, 1, candidates, None if seed is None else seed + attempt, judge_at(retimed), **sampling
            )[0]
            if rank(redrawn[1]) < rank(failed):
                drawn = redrawn
        return drawn

    def sequence(
        self,
        text: str,
        durations: list[float] | None = None,
        seed: int | None = None,
        fps: float = FPS,
        duration: float | None = None,
        **kwargs,
    ) -> Motion:
        """A multi-part prompt ("raise your right arm, then step forward") as one motion: what
        ``generate`` returns for it, one sample."""
        if durations is None:
            durations = self._segment_durations(self.interpret(text), duration, None)
        return self.generate(text, None, 1, seed, fps=fps, durations=durations, **kwargs)[0]

    def edit(
        self,
        motion: Motion,
        text: str,
        keep: str | list[str] = "legs",
        seed: int | None = None,
        allow_unknown: bool = False,
        **kwargs,
    ) -> Motion:
        """Keep body parts of ``motion`` (arms, left_arm, right_arm, legs, waist, head, or joint names)
        and generate the rest from ``text`` (refused like ``generate`` unless ``allow_unknown``)."""
        from .compose import edit

        if not allow_unknown:
            self.interpreter.check([self._nonempty(text)])
        return edit(self, motion, text, keep=keep, seed=seed, **kwargs)

    def inbetween(
        self,
        text: str,
        duration: float = 4.0,
        start=None,
        end=None,
        keys=None,
        seed: int | None = None,
        fps: float = FPS,
        **kwargs,
    ) -> Motion:
        """A motion for ``text`` through fixed poses ([14] arrays): start, end, and {time: pose} keys."""
        from .compose import inbetween

        return inbetween(self, text, duration, start=start, end=end, keys=keys, seed=seed, fps=fps, **kwargs)


_DEFAULT: TextMotionModel | None = None


def load_model(
    path: str | Path | None = None, text_encoder: str | Path | None = None, device: str = "cpu", jit: bool = True
) -> TextMotionModel:
    """Load a checkpoint (a run folder or its model.safetensors) or a shipped model by name
    (``SHIPPED``); the default model when ``path`` is None. ``jit``: see ``TextMotionModel``."""
    return TextMotionModel(path, text_encoder, device, jit)


def default_model() -> TextMotionModel:
    """The shipped model, loaded once, then kept."""
    global _DEFAULT
    if _DEFAULT is None:
        _DEFAULT = TextMotionModel()
    return _DEFAULT


def generate(
    text: str | Plan, duration: float | None = None, num_samples: int = 1, seed: int | None = None, **kwargs
) -> list[Motion]:
    """Motions for ``text`` from the shipped default model (see ``TextMotionModel.generate``)."""
    return default_model().generate(text, duration, num_samples, seed, **kwargs)


def interpret(text: str):
    """What the shipped model understands of ``text``, per segment (``TextMotionModel.interpret``)."""
    return default_model().interpret(text)


def plan(text: str) -> Plan:
    """The shipped model's reading of ``text``, for ``generate`` to draw from (``TextMotionModel.plan``)."""
    return default_model().plan(text)
