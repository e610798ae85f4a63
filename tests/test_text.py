import shutil

import numpy as np
import pytest

from textmotion import text
from textmotion.text import TextEncoder, TextEncoderError, check_compatible, cosine


def test_encoder_matches_sentence_transformers_and_the_measured_facts():
    from sentence_transformers import SentenceTransformer

    enc = TextEncoder()
    assert enc.info.sha256 == text.DEFAULT_SHA256 and enc.info.dim == 384
    sentences = ["wave with your left hand", "wave with your right hand", "nod twice", "nod three times"]
    ours = enc.encode(sentences, use_cache=False)
    ref = SentenceTransformer(str(enc.folder), device="cpu")
    theirs = ref.encode(sentences, normalize_embeddings=True)
    for a, b in zip(ours, theirs, strict=False):
        assert cosine(a.pooled, b) > 0.99999
    tokens = ref.encode(sentences[:1], output_value="token_embeddings")[0].numpy()
    np.testing.assert_allclose(ours[0].tokens, tokens, atol=1e-4)
    assert cosine(ours[0].pooled, ours[1].pooled) == pytest.approx(0.976, abs=0.001)
    assert cosine(ours[2].pooled, ours[3].pooled) == pytest.approx(0.871, abs=0.001)


def test_cache_skips_loading_the_encoder(tmp_path, monkeypatch):
    monkeypatch.setenv("TEXTMOTION_CACHE", str(tmp_path))
    first = TextEncoder().encode(["raise your left arm"])[0]
    fresh = TextEncoder()
    again = fresh.encode(["raise your left arm"])[0]
    assert fresh._bert is None  # served from the cache
    np.testing.assert_array_equal(first.pooled, again.pooled)
    assert list((tmp_path / "embeddings").rglob("*.npz"))


def test_a_tampered_encoder_is_refused(tmp_path, monkeypatch):
    monkeypatch.setenv("TEXTMOTION_CACHE", str(tmp_path / "cache"))
    fake = tmp_path / "model"
    shutil.copytree(text.default_encoder_dir(), fake)
    with open(fake / "model.safetensors", "r+b") as f:
        f.seek(-4, 2)
        f.write(b"\0\0\0\1")
    monkeypatch.setattr(text, "default_encoder_dir", lambda: fake)
    with pytest.raises(TextEncoderError, match="does not match the expected"):
        TextEncoder()
    info = text.encoder_info(fake)  # given explicitly, it is a different encoder...
    with pytest.raises(TextEncoderError, match="trained with text encoder"):
        check_compatible({"name": "all-MiniLM-L6-v2", "sha256": text.DEFAULT_SHA256, "dim": 384}, info)
