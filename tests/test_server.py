"""`textmotion serve`, run as a user runs it, answered over HTTP by a real client (urllib)."""

import json
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from textmotion.robot import JOINT_NAMES

pytest.importorskip("fastapi")
pytest.importorskip("uvicorn")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server():
    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "textmotion", "serve", "--port", str(port), "--max-body", "4096"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    url = f"http://127.0.0.1:{port}"
    deadline = time.time() + 120
    while time.time() < deadline:
        try:
            with urllib.request.urlopen(f"{url}/health", timeout=2) as r:
                if r.status == 200:
                    break
        except OSError:
            if proc.poll() is not None:
                pytest.fail(f"the server exited: {proc.stdout.read() if proc.stdout else ''}")
            time.sleep(0.5)
    else:
        proc.kill()
        pytest.fail("the server did not answer /health within 120 s")
    yield url
    proc.terminate()
    proc.wait(timeout=20)


def _post(url: str, body: bytes | dict, content_type: str = "application/json") -> tuple[int, dict]:
    data = body if isinstance(body, bytes) else json.dumps(body).encode()
    request = urllib.request.Request(url, data=data, headers={"Content-Type": content_type}, method="POST")
    try:
        with urllib.request.urlopen(request, timeout=120) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


def test_health(server):
    with urllib.request.urlopen(f"{server}/health", timeout=5) as r:
        body = json.loads(r.read())
    assert body["status"] == "ok" and body["model"].endswith("model.safetensors")


def test_generate_answers_the_motion_the_api_gives(server):
    status, body = _post(f"{server}/generate", {"text": "wave goodbye", "duration": 4.0, "seed": 0})
    assert status == 200
    (motion,) = body["motions"]
    assert motion["joint_names"] == list(JOINT_NAMES) and motion["fps"] == 50.0
    positions = np.array(motion["positions"])
    assert positions.shape == (200, 14)
    assert motion["metadata"]["understanding"][0]["kind"] == "wave"
    assert motion["metadata"]["checks"]["failed"] == []


def test_generate_executes_on_request(server):
    status, body = _post(f"{server}/generate", {"text": "nod twice", "seed": 0, "execute": True})
    assert status == 200
    (motion,) = body["motions"]
    assert motion["metadata"]["checks"]["physics"] == "executed by the tracker"
    assert {"fell", "tracking_rmse_rad"} <= set(motion["metadata"]["execution"])


def test_a_refusal_is_422_with_the_reason_and_nearest_actions(server):
    status, body = _post(f"{server}/generate", {"text": "do a backflip"})
    assert status == 422 and body["refused"] is True
    assert "flips" in body["reason"] and len(body["nearest"]) == 3


def test_explain(server):
    status, body = _post(f"{server}/explain", {"text": "wave twice, then nod"})
    assert status == 200
    assert [(r["kind"], r["count"]) for r in body["readings"]] == [("wave", 2), ("nod", None)]


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ({"text": "wave", "num_samples": 100}, "num_samples"),
        ({"text": "wave", "duration": 50}, "duration"),
        ({"text": ""}, "text"),
        ({"text": "wave", "bogus": 1}, "bogus"),
        ({"text": "wave", "sampler": "euler"}, "sampler"),
        (b"not json", "JSON object"),
    ],
)
def test_bad_requests_are_400_naming_the_field(server, body, message):
    status, answer = _post(f"{server}/generate", body)
    assert status == 400 and message in answer["error"]


def test_a_body_over_the_limit_is_413(server):
    status, answer = _post(f"{server}/generate", {"text": "wave " * 2000})
    assert status == 413 and "4096 bytes" in answer["error"]


def test_four_concurrent_clients_are_all_served(server):
    prompts = ["wave goodbye", "nod twice", "raise your left arm", "clap"]
    with ThreadPoolExecutor(4) as pool:
        answers = list(
            pool.map(lambda t: _post(f"{server}/generate", {"text": t, "duration": 3.0, "seed": 1}), prompts)
        )
    assert [status for status, _ in answers] == [200] * 4
    assert [a["motions"][0]["text"] for _, a in answers] == prompts
