"""A local HTTP server for robot applications: the model stays loaded, and a request is a motion.

    textmotion serve [--host 127.0.0.1] [--port 8000] [--model M]

- ``POST /generate``, a JSON ``GenerateRequest`` (text, duration, seed, num_samples and the other
  options of ``generate``): 200 ``{"motions": [Motion.to_dict(), ...]}``; 422 for a refused prompt,
  ``{"refused": true, "reason", "nearest"}``; 400 for bad input, ``{"error"}`` naming the field;
- ``POST /explain``, ``{"text": ...}``: 200 ``{"readings": [...]}``, what ``explain`` prints;
- ``GET /health``: 200 ``{"status": "ok", "model", "version"}``.

One request is computed at a time: the model already uses every core, so concurrent requests wait
their turn (at most ``queue_timeout_s``, then 503) instead of slowing each other down. A body
over ``max_body_bytes`` is 413. It binds to 127.0.0.1 unless told otherwise.

This module needs the ``serve`` extra (fastapi, uvicorn); the CLI imports it only for ``serve``.
Annotations stay evaluated (no ``from __future__ import annotations``): FastAPI reads the request
models from them.
"""

import asyncio
import json
from typing import TYPE_CHECKING, Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict, Field
from starlette.concurrency import run_in_threadpool

from . import __version__
from .defaults import SAMPLER_NAMES
from .errors import TextMotionError, UnknownActionError
from .timing import FPS, MAX_FPS, MAX_TEXT_CHARS, MAX_TOTAL, MIN_DURATION, MIN_FPS

if TYPE_CHECKING:
    from .api import TextMotionModel

MAX_BODY_BYTES = 64 * 1024  # a prompt and its options fit in far less
QUEUE_TIMEOUT_S = 30.0  # how long a request may wait for the model before it is turned away (503)
MAX_SAMPLES = 8


class ExplainRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    text: str = Field(min_length=1, max_length=MAX_TEXT_CHARS)


class GenerateRequest(ExplainRequest):
    """The options of ``TextMotionModel.generate``; what is left out takes its default."""

    duration: float | None = Field(None, ge=MIN_DURATION, le=MAX_TOTAL, description="seconds; null: predicted")
    durations: list[float] | None = Field(None, max_length=8, description="seconds of each segment of a sequence")
    seed: int | None = Field(None, ge=0, lt=2**63)
    num_samples: int = Field(1, ge=1, le=MAX_SAMPLES)
    candidates: int | None = Field(None, ge=1, le=64)
    guidance: float | None = Field(None, ge=0.0, le=10.0)
    steps: int | None = Field(None, ge=1, le=1000)
    sampler: str | None = Field(None, pattern=f"^({'|'.join(SAMPLER_NAMES)})$", description="null: the model's own")
    fps: float = Field(FPS, ge=MIN_FPS, le=MAX_FPS)
    balance: bool = True
    physics: bool = True
    execute: bool = Field(False, description="execute each motion with the tracking policy (its report in metadata)")
    allow_unknown: bool = False


class _LimitBody:
    """ASGI middleware: a request body over ``limit`` bytes is answered 413 before it is read whole."""

    def __init__(self, app: Any, limit: int):
        self.app, self.limit = app, limit

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await _reply(send, 413, {"error": f"request body over {self.limit} bytes"})
            return
        seen = 0

        async def limited() -> dict:
            nonlocal seen
            message = await receive()
            seen += len(message.get("body", b""))
            if seen > self.limit:
                raise _TooLarge
            return message

        try:
            await self.app(scope, limited, send)
        except _TooLarge:
            await _reply(send, 413, {"error": f"request body over {self.limit} bytes"})


class _TooLarge(Exception):
    pass


async def _reply(send: Any, status: int, body: dict) -> None:
    data = json.dumps(body).encode()
    headers = [(b"content-type", b"application/json"), (b"content-length", str(len(data)).encode())]
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": data})


def create_app(
    model: "TextMotionModel", max_body_bytes: int = MAX_BODY_BYTES, queue_timeout_s: float = QUEUE_TIMEOUT_S
) -> Any:
    """The ASGI application over a loaded model (see the module docstring)."""
    app = FastAPI(title="textmotion", version=__version__)
    turn = asyncio.Lock()

    async def in_turn(fn: Any, *args: Any, **kwargs: Any) -> Any:
        """Run ``fn`` on a worker thread once the model is free; 503 after ``queue_timeout_s``."""
        try:
            await asyncio.wait_for(turn.acquire(), queue_timeout_s)
        except TimeoutError:
            return JSONResponse({"error": f"busy: waited {queue_timeout_s:g} s for the model"}, status_code=503)
        try:
            return await run_in_threadpool(fn, *args, **kwargs)
        finally:
            turn.release()

    @app.exception_handler(RequestValidationError)
    async def bad_request(_: Request, e: RequestValidationError) -> JSONResponse:
        first = e.errors()[0]
        where = ".".join(str(p) for p in first.get("loc", ()) if p != "body")
        if not where or first.get("type") == "json_invalid":  # the body as a whole: not JSON, or not an object
            return JSONResponse({"error": "the body is a JSON object (Content-Type: application/json)"}, 400)
        return JSONResponse({"error": f"{where}: {first.get('msg')}"}, status_code=400)

    @app.exception_handler(UnknownActionError)
    async def refused(_: Request, e: UnknownActionError) -> JSONResponse:
        return JSONResponse({"refused": True, "reason": str(e), "nearest": e.nearest}, status_code=422)

    @app.exception_handler(TextMotionError)
    async def bad_input(_: Request, e: TextMotionError) -> JSONResponse:
        return JSONResponse({"error": str(e)}, status_code=400)

    @app.get("/health")
    async def health() -> dict:
        return {"status": "ok", "model": str(model.path), "version": __version__}

    @app.post("/explain")
    async def explain(request: ExplainRequest) -> Any:
        readings = await in_turn(model.interpret, request.text)
        if isinstance(readings, JSONResponse):
            return readings
        return {"readings": [r.to_dict() for r in readings]}

    @app.post("/generate")
    async def generate(request: GenerateRequest) -> Any:
        options = request.model_dump(exclude_none=True)
        text = options.pop("text")
        motions = await in_turn(model.generate, text, **options)
        if isinstance(motions, JSONResponse):
            return motions
        # a JSONResponse of plain lists: FastAPI's own encoder would walk every joint angle again
        return JSONResponse({"motions": [m.to_dict() for m in motions]})

    return _LimitBody(app, max_body_bytes)


def serve(
    model_path: str | None = None,
    host: str = "127.0.0.1",
    port: int = 8000,
    max_body_bytes: int = MAX_BODY_BYTES,
    queue_timeout_s: float = QUEUE_TIMEOUT_S,
) -> None:
    """Load the model, draw once so the first request pays no warm-up, and serve until stopped."""
    import uvicorn

    from .api import load_model

    model = load_model(model_path)
    model.generate("wave", duration=MIN_DURATION, seed=0, physics=False)  # traces the UNet, loads the encoder
    app = create_app(model, max_body_bytes, queue_timeout_s)
    print(f"textmotion serve: http://{host}:{port} (model {model.path}); Ctrl-C stops", flush=True)
    uvicorn.run(app, host=host, port=port, log_level="warning")
