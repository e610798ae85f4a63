import json
import os
from pathlib import Path

import numpy as np
import pytest
import torch
from conftest import TINY

from textmotion.api import SHIPPED, GenerationError, load_model
from textmotion.cli import main
from textmotion.diffusion.model import ModelConfig, MotionDiffusion, blur_text, caption_counts
from textmotion.diffusion.schedule import SAMPLERS, Schedule
from textmotion.motion import Motion, project
from textmotion.synth import KINDS, sample_clip, write_dataset
from textmotion.text import TextEncoder
from textmotion.training import TrainConfig, embed_captions, fit_duration_head, refit_heads, train
from textmotion.training.data import backward_kinds


def test_the_api_names_every_sampler():
    from textmotion.defaults import DEFAULT_SAMPLER, SAMPLER_NAMES

    assert sorted(SAMPLER_NAMES) == sorted(SAMPLERS) and DEFAULT_SAMPLER in SAMPLERS


@pytest.mark.parametrize("name", sorted(SAMPLERS))
@pytest.mark.parametrize("steps, tolerance", [(200, 0.02), (20, 0.12)])
def test_samplers_recover_a_gaussian_with_the_exact_denoiser(name, steps, tolerance):
    """For data ~ N(mu, s^2) the ideal x0 predictor is known in closed form; a correct sampler
    driven by it must reproduce the data distribution, ever closer with more steps."""
    schedule = Schedule()
    mu, s = 0.7, 0.5
    sampler = SAMPLERS[name](schedule)
    sampler.set_timesteps(steps)
    gen = torch.Generator().manual_seed(0)
    x = torch.randn(20000, generator=gen)
    for i, t in enumerate(sampler.timesteps):
        ab = schedule.alphas_cumprod[t]
        # E[x0 | x_t] for a Gaussian prior
        x0 = mu + ab.sqrt() * s**2 / (ab * s**2 + 1 - ab) * (x - ab.sqrt() * mu)
        x = sampler.step(x0, i, x)
    assert float(x.mean()) == pytest.approx(mu, abs=0.02)
    assert float(x.std()) == pytest.approx(s, rel=tolerance)


def test_trailing_timesteps_spend_no_model_call_on_a_clean_sample():
    sampler = SAMPLERS["dpmpp"](Schedule())
    sampler.set_timesteps(8)
    assert sampler.timesteps.tolist() == [999, 874, 749, 624, 499, 374, 249, 124]
    sampler.set_timesteps(1000)
    assert sampler.timesteps.tolist() == list(range(999, -1, -1))


def test_text_blur_keeps_unit_length_and_the_first_token():
    g = torch.Generator().manual_seed(0)
    pooled = torch.nn.functional.normalize(torch.randn(256, 384, generator=g), dim=-1)
    pad = torch.zeros(256, 12, dtype=torch.bool)
    pad[:, 10:] = True  # two padding tokens per caption
    blurred, dropped = blur_text(pooled, pad, 0.02, 0.15, g)
    assert torch.allclose(blurred.norm(dim=-1), torch.ones(256))
    cos = (blurred * pooled).sum(-1)
    assert 0.85 < float(cos.mean()) < 0.97  # noise of norm ~0.4 on a unit vector
    assert not dropped[:, 0].any() and dropped[:, 10:].all()  # the first token stays, padding stays padding
    assert abs(float(dropped[:, 1:10].float().mean()) - 0.15) < 0.03
    same_pooled, same_pad = blur_text(pooled, pad, 0.0, 0.0)
    assert same_pooled is pooled and same_pad is pad  # off by default: no random draws


def test_the_30_minute_recipe_is_the_default_recipe_with_fewer_steps_and_mish():
    from dataclasses import asdict, replace

    default, short = (TrainConfig.from_toml(TINY.parent / f"{n}.toml") for n in ("default", "fast"))
    assert short.steps < default.steps and (short.model.activation, default.model.activation) == ("mish", "silu")
    assert {**asdict(short), "steps": default.steps} == asdict(
        replace(default, model=replace(default.model, activation="mish"))
    )


def test_the_unet_activation_is_a_setting_and_older_checkpoints_read_as_mish():
    small = {"dims": (16, 32), "cond_dim": 32, "attention_levels": 1}
    kinds = {type(m) for m in MotionDiffusion(ModelConfig(**small, activation="silu")).unet.modules()}
    assert torch.nn.SiLU in kinds and torch.nn.Mish not in kinds
    assert ModelConfig.from_saved({}).activation == "mish"  # saved before the setting existed
    assert ModelConfig.from_saved({"activation": "silu"}).activation == "silu"
    with pytest.raises(ValueError, match="activation"):
        MotionDiffusion(ModelConfig(**small, activation="relu"))


def test_training_writes_a_safetensors_checkpoint_with_its_config(tiny_run):
    data, out, cfg = tiny_run
    assert (out / "model.safetensors").exists() and (out / "config.json").exists()
    config = json.loads((out / "config.json").read_text())
    assert config["encoder"]["name"] == "all-MiniLM-L6-v2" and config["step"] == cfg.steps
    model, _ = MotionDiffusion.load(out)
    assert float(model.std.min()) > 0  # per-joint normalisation travels with the model
    assert not list(out.glob(".*")), "temporary files left behind"
    # what the data did backwards, so that the understanding sends "walk backwards" as written
    assert config["backward_kinds"] == backward_kinds([data])
    assert set(config["backward_kinds"]) <= {k for k in KINDS if KINDS[k].backward_templates}


def test_the_kinds_a_dataset_does_backwards_are_read_from_its_tags(tmp_path):
    from textmotion.dataset import write_part

    walk = sample_clip(np.random.default_rng(0), kind="walk", direction="backward")
    wave = sample_clip(np.random.default_rng(0), kind="wave")
    lines = write_part(tmp_path, 0, [(c.motion, c.texts, c.tags) for c in (walk, wave)], shard=False)
    (tmp_path / "manifest.jsonl").write_text("\n".join(lines) + "\n")
    assert backward_kinds([tmp_path]) == ["walk"]


@pytest.mark.slow
def test_loss_falls(tmp_path):
    data = write_dataset(tmp_path / "d", 16, seed=2, workers=1, progress=False)
    cfg = TrainConfig.from_toml(TINY)
    cfg.steps, cfg.checkpoint_every, cfg.warmup = 300, 300, 20
    out = train(data, tmp_path / "run", cfg, progress=False)
    log = [json.loads(line)["loss"] for line in (out / "log.jsonl").read_text().splitlines()]
    assert log[-1] < 0.7 * log[0]


def test_training_is_reproducible(tiny_run, tmp_path):
    data, out, _cfg = tiny_run
    again = train(data, tmp_path / "again", TrainConfig.from_toml(TINY), progress=False)
    a, b = MotionDiffusion.load(out)[0].state_dict(), MotionDiffusion.load(again)[0].state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.slow
def test_killed_training_resumes_to_the_same_weights(tiny_run, tmp_path):
    """SIGKILL a run after its first checkpoint, resume it, and land where an uninterrupted run does."""
    import signal
    import subprocess
    import sys
    import time

    from safetensors import safe_open

    data, _, _ = tiny_run
    config = tmp_path / "cfg.toml"
    config.write_text(TINY.read_text().replace("steps = 30", "steps = 400"))
    cmd = [sys.executable, "-m", "textmotion", "train", "--data", str(data), "--config", str(config)]
    # one thread, as in this process: bit-identical weights need the same reduction order
    proc = subprocess.Popen(
        [*cmd, "--out", str(tmp_path / "killed")],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "OMP_NUM_THREADS": "1"},
    )
    state = tmp_path / "killed" / "train_state.safetensors"
    deadline = time.time() + 120
    while not state.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL  # killed, not finished
    with safe_open(str(state), "pt") as f:
        assert int(f.metadata()["step"]) < 400  # the kill landed before the end
    (tmp_path / "killed" / ".model.safetensors.abcd1234.safetensors").write_bytes(b"half")  # as a kill mid-write leaves
    with open(tmp_path / "killed" / "log.jsonl", "a") as f:
        f.write('{"step": 99')  # a line cut short
    MotionDiffusion.load(tmp_path / "killed")  # whatever was on disk at the kill is a whole checkpoint
    cfg = TrainConfig.from_toml(config)
    train(data, tmp_path / "killed", cfg, resume=True, progress=False)
    assert not list((tmp_path / "killed").glob(".*.safetensors"))  # the stray temporary is gone
    assert all(json.loads(line) for line in (tmp_path / "killed" / "log.jsonl").read_text().splitlines())
    train(data, tmp_path / "straight", TrainConfig.from_toml(config), progress=False)
    a = MotionDiffusion.load(tmp_path / "killed")[0].state_dict()
    b = MotionDiffusion.load(tmp_path / "straight")[0].state_dict()
    assert all(torch.allclose(a[k], b[k], atol=1e-6) for k in a)


def test_generate_from_a_checkpoint(tiny_run):
    _, out, _ = tiny_run
    model = load_model(out)
    motions = model.generate("wave goodbye", duration=2.0, num_samples=3, seed=0)
    assert len(motions) == 3
    for m in motions:
        assert m.positions.shape == (100, 14) and m.fps == 50.0 and m.text == "wave goodbye"
        assert project(m)[1].frames_changed == 0  # already projected
    same = model.generate("wave goodbye", duration=2.0, num_samples=3, seed=0)
    np.testing.assert_array_equal(motions[0].positions, same[0].positions)
    for bad, match in [
        ({"text": ""}, "empty"),
        ({"text": "wave", "duration": 11}, "between 1 and 10"),
        ({"text": "wave", "duration": 0.5}, "between"),
        ({"text": "wave", "steps": 0}, "steps"),
        ({"text": "wave", "guidance": -1}, "guidance"),
    ]:
        with pytest.raises(GenerationError, match=match):
            model.generate(**bad)


def test_the_sampler_pads_past_the_clip_by_at_least_one_multiple(tiny_run):
    """Sampled flush with the window, a clip's last frames jumped: training saw ends followed by
    padding. Every length, a multiple of the UNet's or not, gets frames past it."""
    _, out, _ = tiny_run
    model = load_model(out, jit=False)
    seen = []
    unet_forward = model.model.unet.forward
    model.model.unet.forward = lambda x, t, condition: seen.append(x.shape[-1]) or unet_forward(x, t, condition)
    multiple = model.model.frame_multiple
    for frames in (4 * multiple, 4 * multiple + 1, 5 * multiple - 1):
        seen.clear()
        assert model.sample_raw("wave goodbye", frames, seed=0).shape == (frames, 14)
        assert set(seen) == {-(-(frames + multiple) // multiple) * multiple}


def test_the_traced_unet_samples_what_the_module_samples(tiny_run):
    """One trace serves every later pass: other batch sizes, lengths, captions and tracks."""
    _, out, _ = tiny_run
    eager, traced = load_model(out, jit=False), load_model(out, jit=True)
    cases = [("wave goodbye", 2.0, 1), ("nod three times slowly", 3.3, 3), ("walk while waving", 1.5, 2)]
    for text, duration, n in cases:
        for a, b in zip(
            eager.generate(text, duration=duration, num_samples=n, seed=1),
            traced.generate(text, duration=duration, num_samples=n, seed=1),
            strict=True,
        ):
            np.testing.assert_allclose(a.positions, b.positions, atol=1e-5)
    assert traced.model._traced is not None and traced.model._traced.graph is not None
    # where a gradient is wanted (training) the module runs, not the trace's frozen weights
    x = torch.randn(2, 16, 14)
    pooled, tokens, pad = torch.randn(2, 384), torch.randn(2, 5, 384), torch.zeros(2, 5, dtype=torch.bool)
    condition = traced.model.condition(torch.tensor([16, 16]), 16, pooled, tokens, pad)
    traced.model.denoise(x, torch.tensor([3, 500]), condition).sum().backward()
    assert traced.model.unet.final[1].weight.grad is not None


def test_the_counted_head_tells_named_counts_and_the_action_keeps_its_length(tiny_run):
    _, out, _ = tiny_run
    fitted = json.loads((out / "config.json").read_text())["counted_head"]
    assert fitted["train_captions"] > 100 and fitted["train_accuracy"] >= 0.9
    model = load_model(out)

    # the counted head: named counts keep the action's own length in a long clip, no count fills it
    assert model.action_seconds("nod", 10.0) == 10.0 > model.action_seconds("nod three times", 10.0)
    uncounted = model.generate("nod", duration=10.0, seed=0)[0]
    assert uncounted.metadata["held_s"] == 0.0
    natural = model.predict_duration("nod three times")
    assert natural < 6.0
    # within COUNT_SLACK of the predicted length the requested length may be the action's own
    assert model.action_seconds("nod three times", natural * 1.15) == pytest.approx(natural * 1.15)
    # (without the balance projection: its smoothed ankle changes need not be constant along a hold)
    counted = model.generate("nod three times", duration=10.0, seed=0, balance=False)[0]
    active = model.action_seconds("nod three times", 10.0)
    assert active == pytest.approx(natural)
    assert counted.metadata["held_s"] == pytest.approx(10.0 - active, abs=0.04)
    assert counted.num_frames == 500
    tail = counted.positions[-int(counted.metadata["held_s"] * 50) + 10 :]  # the spline resampling rings briefly
    np.testing.assert_allclose(tail, tail[-1:].repeat(len(tail), 0), atol=1e-3)
    # the predicted duration is the action's own: nothing to hold
    assert model.generate("nod three times", duration=None, seed=0)[0].metadata["held_s"] == 0.0


def test_cli_sample_and_its_errors(tiny_run, tmp_path, capsys):
    _, out, _ = tiny_run
    target = tmp_path / "wave.npz"
    assert (
        main(
            [
                "sample",
                "wave goodbye",
                "--model",
                str(out),
                "--num-samples",
                "2",
                "--seed",
                "1",
                "--duration",
                "2",
                "--out",
                str(target),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    assert "projection" in printed
    assert Motion.load(tmp_path / "wave_0.npz").num_frames == 100 and (tmp_path / "wave_1.npz").exists()
    assert main(["sample", "wave", "--model", str(out), "--duration", "auto", "--out", str(target)]) == 0
    predicted = float(capsys.readouterr().out.split("duration: ")[1].split(" s")[0])
    assert 1 <= predicted <= 10 and abs(Motion.load(target).duration - predicted) < 0.05
    before = target.read_bytes()
    assert main(["sample", "nod", "--model", str(out), "--out", str(target)]) == 2  # the user's file is kept
    assert "pass --overwrite" in capsys.readouterr().err and target.read_bytes() == before
    target = tmp_path / "nod.npz"
    assert main(["sample", "nod three times", "--model", str(out), "--duration", "10", "--out", str(target)]) == 0
    assert "the words name a count" in capsys.readouterr().out and Motion.load(target).duration == pytest.approx(10.0)
    target = tmp_path / "never.npz"
    assert main(["sample", "  ", "--model", str(out), "--out", str(target)]) == 2
    assert main(["sample", "wave", "--model", str(out), "--duration", "12", "--out", str(target)]) == 2
    assert main(["sample", "wave", "--model", str(tmp_path / "nope"), "--out", str(target)]) == 2
    assert "no such checkpoint" in capsys.readouterr().err
    (tmp_path / "junk.safetensors").write_bytes(b"junk")
    assert main(["sample", "wave", "--model", str(tmp_path / "junk.safetensors"), "--out", str(target)]) == 2
    with pytest.raises(SystemExit):
        main(["sample", "wave", "--sampler", "euler"])
    with pytest.raises(SystemExit):
        main(["sample", "wave", "--duration", "soon"])
    assert "give seconds (1 to 10) or 'auto'" in capsys.readouterr().err
    assert not target.exists()


def test_a_checkpoint_refuses_a_different_text_encoder(tiny_run, tmp_path):
    import shutil

    from textmotion.text import TextEncoderError, default_encoder_dir

    _, out, _ = tiny_run
    other = tmp_path / "other-encoder"
    shutil.copytree(default_encoder_dir(), other)
    with open(other / "model.safetensors", "r+b") as f:
        f.seek(-4, 2)
        f.write(b"\0\0\0\1")
    with pytest.raises(TextEncoderError, match="trained with text encoder"):
        load_model(out, text_encoder=other)


@pytest.mark.slow
def test_two_process_torchrun_training(tiny_run, tmp_path):
    """DDP over gloo: both ranks train, the loss falls, and rank 0's checkpoint loads in one
    process with exactly the weights rank 0 ended with."""
    import re
    import socket
    import subprocess
    import sys

    from textmotion.training import state_digest

    with socket.socket() as sock:  # a port no other run holds
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]

    data, _, _ = tiny_run
    config = tmp_path / "cfg.toml"
    config.write_text(
        TINY.read_text().replace("steps = 30", "steps = 150").replace("checkpoint_every = 10", "checkpoint_every = 50")
    )
    out = tmp_path / "ddp"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "torch.distributed.run",
            "--nproc_per_node",
            "2",
            "--master_port",
            str(port),
            "-m",
            "textmotion",
            "train",
            "--data",
            str(data),
            "--config",
            str(config),
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, "OMP_NUM_THREADS": "1"},
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    ranks = dict(re.findall(r"rank (\d)/2: 150 steps, loss [\d.]+, weights ([0-9a-f]{64})", proc.stdout))
    assert set(ranks) == {"0", "1"}, proc.stdout[-2000:]
    assert ranks["0"] == ranks["1"]  # DDP kept the replicas identical
    log = [json.loads(line)["loss"] for line in (out / "log.jsonl").read_text().splitlines()]
    assert log[-1] < log[0]
    assert state_digest(MotionDiffusion.load(out)[0]) == ranks["0"]
    assert json.loads((out / "config.json").read_text())["world_size"] == 2


def test_fine_tune_from_a_checkpoint_on_imported_mocap(tiny_run, tmp_path):
    import pybullet_data

    from textmotion.mocap import import_deepmimic

    data, out, _ = tiny_run
    walk = Path(pybullet_data.getDataPath()) / "data" / "motions" / "humanoid3d_walk.txt"
    mocap, _ = import_deepmimic([walk], tmp_path / "mocap")
    cfg = TrainConfig.from_toml(TINY)
    cfg.steps = 5
    tuned = train([mocap, data], tmp_path / "tuned", cfg, init=out, progress=False)
    base, tuned_model = MotionDiffusion.load(out)[0], MotionDiffusion.load(tuned)[0]
    assert torch.equal(base.mean, tuned_model.mean)  # the normalisation of the model fine-tuned
    assert not torch.equal(base.state_dict()["unet.final.1.weight"], tuned_model.state_dict()["unet.final.1.weight"])
    assert load_model(tuned).generate("walk like a person", duration=2.0, seed=0)[0].positions.shape == (100, 14)


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_every_shipped_model_is_pinned_by_its_hash(monkeypatch, name):
    from textmotion import api

    api.TextMotionModel(name, jit=False)  # the file as shipped
    folder, _ = api.SHIPPED[name]
    monkeypatch.setitem(api.SHIPPED, name, (folder, "0" * 64))
    with pytest.raises(GenerationError, match="pinned sha256"):
        api.TextMotionModel(None if name == "default" else name)


def test_the_shipped_understanding_classifier_is_pinned_by_its_hash(monkeypatch):
    from textmotion.understanding import classifier

    classifier.KindClassifier.load()  # the file as shipped
    monkeypatch.setattr(classifier, "DEFAULT_SHA256", "0" * 64)
    with pytest.raises(classifier.ClassifierError, match="pinned sha256"):
        classifier.KindClassifier.load()


def test_the_duration_head_reads_the_count_the_words_name():
    model = MotionDiffusion(ModelConfig(dims=(16, 32), cond_dim=32, attention_levels=1, count_levels=5))
    encoder = TextEncoder()
    forms = ("{n} times", "{n} times in a row", "for me {n} times")
    per_repetition = {"kick with your right foot": 1.7, "nod": 0.5}
    rows = [
        (f"{action} {form.format(n=n)}", {"count_named": True}, 0.4 + seconds * n)
        for action, seconds in per_repetition.items()
        for form in forms
        for n in range(1, 6)
    ]
    fitted = fit_duration_head(model, embed_captions({"train": rows, "heldout": []}, encoder))
    assert fitted["train_error"] < 0.1
    # the same words, told another count: the head reads the count input, not only the text
    pooled = torch.from_numpy(encoder.encode(["kick with your right foot 3 times"])[0].pooled)[None]
    once, five = (model.predict_duration(pooled, torch.tensor([n])).item() for n in (1, 5))
    assert five > 2 * once
    assert caption_counts(["nod 3 times"], 5).tolist() == [3]


def test_refitting_the_heads_takes_the_recipes_classifier_as_it_is_now(tiny_run, tmp_path):
    from textmotion.understanding.classifier import KindClassifier

    data = tiny_run[0]
    cfg = TrainConfig.from_toml(TINY)
    cfg.steps, cfg.checkpoint_every, cfg.understanding = 2, 2, "default"
    run = train(data, tmp_path / "run", cfg, progress=False)
    stale, saved = MotionDiffusion.load(run)
    for w in stale.kind_head.parameters():  # as if the classifier had been fitted again since
        w.data.zero_()
    stale.save(tmp_path / "stale", {k: saved[k] for k in ("train_config", "step")})
    refit, _ = MotionDiffusion.load(refit_heads(tmp_path / "stale", data, tmp_path / "refit"))
    shipped, _ = KindClassifier.load()
    heads = refit.kind_head.state_dict()
    assert all(torch.equal(v, heads[k.removeprefix("net.")]) for k, v in shipped.state_dict().items())


def test_refitting_the_heads_keeps_the_unet_bit_for_bit(tiny_run, tmp_path, capsys):
    data, out, _ = tiny_run
    refit = refit_heads(out, data, tmp_path / "refit")
    before, _ = MotionDiffusion.load(out)
    after, config = MotionDiffusion.load(refit)
    assert config["duration_understanding"] and config["heads_refit_from"] == str(out)
    assert 0 <= config["duration_head"]["heldout_error"] < 1
    unet = after.unet.state_dict()
    assert all(torch.equal(v, unet[k]) for k, v in before.unet.state_dict().items())
    assert main(["train", "--data", str(data), "--out", str(tmp_path / "r"), "--heads-only"]) == 2
    assert "--init" in capsys.readouterr().err
