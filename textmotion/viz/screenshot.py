"""Screenshots of the Rerun viewer itself, without a display: Rerun's web viewer rendered by
headless Chromium on its software rasteriser (SwiftShader).

``rerun --serve-web`` serves the recording; Chromium opens the viewer and is driven over its
DevTools protocol: the page is captured every ``POLL`` seconds once it has had ``SETTLE`` seconds
to load, until two captures agree (the frame has settled) or ``TIMEOUT`` runs out. A one-shot
``chromium --screenshot`` fires before the app has loaded, which is why the protocol is used.
The viewer opens with its time cursor at the start (a ``#when=`` fragment on the server's URL
does not move it, and the server's gRPC proxy does not implement Rerun's viewer control); ``at``
seconds moves it with the viewer's own shortcut, the right arrow, which steps it one logged frame,
each step pressed until the page shows it.
"""

from __future__ import annotations

import asyncio
import base64
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request
from pathlib import Path

from .. import atomic
from ..errors import TextMotionError
from ..timing import FPS

SETTLE, POLL, TIMEOUT = 8.0, 2.0, 180.0  # seconds
KEY_WAIT = 4.0  # s a step of the time cursor may take to show before its key is pressed again
SCREENSHOT_FPS = 10.0  # frames per second of a recording made for a screenshot: one step each
BROWSERS = ("chromium", "chromium-browser", "google-chrome")
# software rendering: WebGL through ANGLE on SwiftShader
GPU_FLAGS = ("--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--use-gl=angle")


class ScreenshotError(TextMotionError):
    pass


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for(url: str, until: float):
    while True:
        try:
            return json.load(urllib.request.urlopen(url, timeout=2))
        except OSError:
            if time.time() > until:
                raise ScreenshotError(f"no answer from {url}") from None
            time.sleep(0.3)


async def _capture(
    ws_url: str, settle: float, poll: float, until: float, steps: int = 0, pause: bool = False
) -> tuple[bytes, int]:
    """The settled page and how many of ``steps`` steps of the time cursor it shows; ``pause``: the
    recording plays as it opens, and is paused first (where it happens to be)."""
    # one function: the helpers share one DevTools connection and its call counter, and the steps
    # (settle, pause, step the cursor) only make sense in this order on that one page
    import websockets

    async with websockets.connect(ws_url, max_size=64_000_000) as ws:
        calls = 0

        async def call(method: str, params: dict) -> dict:
            nonlocal calls
            calls += 1
            await ws.send(json.dumps({"id": calls, "method": method, "params": params}))
            while True:
                message = json.loads(await ws.recv())
                if message.get("id") == calls:
                    return message

        async def settled(pause: float) -> bytes:
            """A capture once two in a row, ``pause`` s apart, agree: the viewer has loaded and painted."""
            last = None
            while True:
                message = await call("Page.captureScreenshot", {"format": "png"})
                png = base64.b64decode(message["result"]["data"])
                if png == last or time.time() > until:
                    return png
                last = png
                await asyncio.sleep(pause)

        async def press(key: str, code: int) -> None:
            for kind in ("rawKeyDown", "keyUp"):
                await call(
                    "Input.dispatchKeyEvent", {"type": kind, "key": key, "code": key, "windowsVirtualKeyCode": code}
                )

        async def still(pause: float) -> bool:
            """Whether two captures ``pause`` s apart agree."""
            first = await call("Page.captureScreenshot", {"format": "png"})
            await asyncio.sleep(pause)
            return (await call("Page.captureScreenshot", {"format": "png"}))["result"]["data"] == first["result"][
                "data"
            ]

        async def changed(since: bytes) -> bool:
            """Whether the page shows something other than ``since`` within ``KEY_WAIT`` s."""
            deadline = min(until, time.time() + KEY_WAIT)
            while time.time() < deadline:
                message = await call("Page.captureScreenshot", {"format": "png"})
                if base64.b64decode(message["result"]["data"]) != since:
                    return True
                await asyncio.sleep(poll / 4)
            return False

        await asyncio.sleep(settle)
        # a playing page never settles: the viewer's own shortcut, space, pauses it, pressed until
        # it holds still (a key that comes between the software renderer's paints is dropped)
        while pause and time.time() < until:
            await press(" ", 32)
            if await still(poll):
                break
        png = await settled(poll)
        # the viewer's own shortcut, once it has loaded: the right arrow steps the time cursor one
        # logged frame. The software-rendered viewer drops keys it gets between paints, so each
        # step is pressed until the page shows it moved, then left to settle
        done = 0
        while done < steps and time.time() < until:
            await press("ArrowRight", 39)
            if await changed(png):
                png = await settled(poll / 4)
                done += 1
        return png, done


def screenshot(
    recording: str | Path,
    out: str | Path,
    size: tuple[int, int] = (1600, 900),
    timeout: float = TIMEOUT,
    at: float | None = None,
    fps: float = FPS,
    playing: bool = False,
) -> Path:
    """Render ``recording`` (.rrd) in Rerun's web viewer and save a PNG of it to ``out``, with the
    time cursor ``at`` seconds in (default: where the viewer opens it), for a recording logged at
    ``fps`` frames per second. ``playing``: the recording was saved to play as it opens (as
    ``--rerun`` saves them); it is paused where it happens to be, and ``at`` cannot be given."""
    # one function: the viewer server and the browser are started and always stopped together
    # (their process groups killed in one ``finally``), so they live in one scope
    if playing and at is not None:
        raise ScreenshotError(
            f"{recording}: --time is for a motion file; a recording plays as it opens (as --rerun saves "
            "it), so it is taken paused where it happens to be"
        )
    browser = next((b for b in map(shutil.which, BROWSERS) if b), None)
    if browser is None:
        raise ScreenshotError("--screenshot needs Chromium (Debian: apt-get install chromium)")
    web, grpc, devtools = _free_port(), _free_port(), _free_port()
    source = f"rerun+http://127.0.0.1:{grpc}/proxy"
    url = f"http://127.0.0.1:{web}/?url={urllib.parse.quote(source, safe='')}"
    until = time.time() + timeout
    with tempfile.TemporaryDirectory() as profile:
        # own process groups: `python -m rerun` runs the viewer binary as a child, and Chromium has many
        serve = ["-m", "rerun", "--serve-web", "--web-viewer-port", str(web), "--port", str(grpc), str(recording)]
        server = subprocess.Popen(
            [sys.executable, *serve], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
        )
        chrome = None
        try:
            _wait_for_port(web, until)
            chrome = subprocess.Popen(
                [
                    browser,
                    "--headless=new",
                    "--no-sandbox",
                    "--disable-gpu-sandbox",
                    f"--user-data-dir={profile}",
                    f"--remote-debugging-port={devtools}",
                    f"--window-size={size[0]},{size[1]}",
                    *GPU_FLAGS,
                    url,
                ],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
            )
            pages = _wait_for(f"http://127.0.0.1:{devtools}/json/list", until)
            page = next(p for p in pages if p["type"] == "page")
            steps = 0 if at is None else round(at * fps)
            png, done = asyncio.run(_capture(page["webSocketDebuggerUrl"], SETTLE, POLL, until, steps, playing))
            if done < steps:
                raise ScreenshotError(
                    f"the viewer reached {done / fps:.2f} s of the {at:.2f} s asked in {timeout:.0f} s "
                    "(software rendering on a busy machine); try again, or ask for an earlier --time"
                )
        finally:
            for proc in (chrome, server):
                if proc is not None:
                    os.killpg(proc.pid, signal.SIGTERM)
                    proc.wait(timeout=10)
    out = Path(out)
    atomic.write_with(out, lambda tmp: tmp.write_bytes(png))
    return out


def _wait_for_port(port: int, until: float) -> None:
    while True:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        if time.time() > until:
            raise ScreenshotError(f"the Rerun web viewer did not start on port {port}")
        time.sleep(0.2)
