"""A local OpenAI-compatible VLM server that answers with the pixel engine.

``skillnav serve-vlm`` runs it, and tests start it with :func:`start_server`.
It lets the ``openai`` backend, the official client and all the reliability
code be exercised end to end with no network, no key and no GPU.

Endpoints (``/v1`` prefix optional):

* ``POST /v1/chat/completions``: any model name. The server recognises which
  of the four SkillNav prompts it got, decodes the data-URL image(s) and
  answers with :class:`~skillnav_core.vlm.pixel.PixelEngine`, in the
  ``chat.completion`` JSON shape with a ``usage`` block (the project's token
  estimate). Any other conversation gets ``"OK"``.
* ``GET /v1/models``: one model, ``pixel``.

It binds to loopback only (``127.0.0.1``; any other host is refused), and it
answers only loopback peers. Images must be ``data:`` URLs: nothing is
fetched.

Test hooks
    ``require_key``: demand this bearer token (HTTP 401 otherwise). The magic
    model names ``error-401``, ``error-403`` and ``error-404`` get that
    status. The 401 body echoes the presented key, as some real services do,
    so a test can check that the client side scrubs it.

Fault injection (seeded with ``seed``; one draw per chat request, in arrival order)
    With probability ``fault_rate`` a request fails in one of three ways,
    chosen uniformly: a **garbage** reply (HTTP 200, prose with no JSON),
    **HTTP 500**, or a **timeout** (the request is held about 2 s and the
    connection is dropped without a response). ``latency_ms`` delays every
    chat reply. :attr:`VLMServer.stats` counts requests and faults.
"""

from __future__ import annotations

import contextlib
import json
import random
import socket
import threading
import time
import uuid
from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

from skillnav_core.errors import ConfigError
from skillnav_core.vlm.imaging import decode_data_url, decode_image, image_tiles
from skillnav_core.vlm.pixel import PixelEngine, conversation_contents
from skillnav_core.vlm.prompting import estimate_tokens

__all__ = ["FAULTS", "LOOPBACK_HOSTS", "VLMServer", "serve", "start_server"]

#: Hosts the server may bind to.
LOOPBACK_HOSTS = ("127.0.0.1", "localhost")
#: The kinds of injected fault.
FAULTS = ("garbage", "http500", "timeout")
#: How long a "timeout" fault holds the request before dropping it, seconds.
HOLD_S = 2.0
#: Largest request body accepted, bytes.
MAX_BODY = 64 * 1024 * 1024

_MAGIC_STATUS = {"error-401": 401, "error-403": 403, "error-404": 404}
_GARBAGE = "Sure! Looking at the image, I would say the second option looks most promising."


class VLMServer(ThreadingHTTPServer):
    """The HTTP server; its settings are plain attributes read by the handler."""

    daemon_threads = True
    block_on_close = False

    def __init__(
        self,
        port: int = 0,
        *,
        latency_ms: float = 0.0,
        fault_rate: float = 0.0,
        seed: int = 0,
        require_key: str | None = None,
        host: str = "127.0.0.1",
        engine: PixelEngine | None = None,
        verbose: bool = False,
    ) -> None:
        if host not in LOOPBACK_HOSTS:
            raise ConfigError(
                f"serve-vlm: host {host!r} refused; the server binds to loopback only "
                f"({', '.join(LOOPBACK_HOSTS)})"
            )
        if not 0.0 <= fault_rate <= 1.0:
            raise ConfigError(f"serve-vlm: --fault-rate must be in [0, 1], got {fault_rate}")
        if latency_ms < 0:
            raise ConfigError(f"serve-vlm: --latency-ms must be >= 0, got {latency_ms}")
        self.latency_ms = float(latency_ms)
        self.fault_rate = float(fault_rate)
        self.require_key = require_key
        self.engine = engine or PixelEngine()
        self.verbose = verbose
        self.stats: Counter[str] = Counter()
        self.stopping = threading.Event()
        self._rng = random.Random(seed)
        self._lock = threading.Lock()
        super().__init__(("127.0.0.1", int(port)), _Handler)

    @property
    def port(self) -> int:
        """The bound port (useful with ``port=0``)."""
        return int(self.server_address[1])

    @property
    def url(self) -> str:
        """The base URL for an OpenAI client: ``http://127.0.0.1:PORT/v1``."""
        return f"http://127.0.0.1:{self.port}/v1"

    def draw_fault(self) -> str | None:
        """This request's fault, or ``None`` (one seeded draw per chat request)."""
        with self._lock:
            self.stats["requests"] += 1
            hit = self._rng.random() < self.fault_rate
            kind = self._rng.choice(FAULTS) if hit else None
            if kind:
                self.stats[kind] += 1
            return kind


class _Handler(BaseHTTPRequestHandler):
    server: VLMServer
    protocol_version = "HTTP/1.1"
    # Headers and body are separate writes; without this, Nagle's algorithm and the
    # client's delayed ACK add about 40 ms to every reply.
    disable_nagle_algorithm = True

    def log_message(self, format: str, *args: Any) -> None:
        if self.server.verbose:
            super().log_message(format, *args)

    # -- helpers --------------------------------------------------------------
    def _send_json(self, status: int, body: dict[str, Any]) -> None:
        data = json.dumps(body).encode("utf-8")
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def _error(self, status: int, message: str, kind: str = "invalid_request_error") -> None:
        self._send_json(status, {"error": {"message": message, "type": kind, "code": status}})

    def _bearer(self) -> str:
        auth = self.headers.get("Authorization", "")
        return auth[7:] if auth.lower().startswith("bearer ") else ""

    def _allowed(self) -> bool:
        """Refuse non-loopback peers and, with ``require_key``, a wrong key."""
        if not str(self.client_address[0]).startswith("127."):
            self._error(403, "only loopback clients are served", "permission_error")
            return False
        key = self.server.require_key
        if key is not None and self._bearer() != key:
            self._error(401, "Incorrect API key provided.", "authentication_error")
            return False
        return True

    @staticmethod
    def _route(path: str) -> str:
        path = path.split("?", 1)[0].rstrip("/")
        return path[3:] if path.startswith("/v1") else path

    # -- endpoints ------------------------------------------------------------
    def do_GET(self) -> None:
        """``GET /v1/models``."""
        if self._route(self.path) != "/models":
            self._error(404, f"no route GET {self.path}")
            return
        if not self._allowed():
            return
        model = {"id": "pixel", "object": "model", "created": 0, "owned_by": "skillnav"}
        self._send_json(200, {"object": "list", "data": [model]})

    def do_POST(self) -> None:
        """``POST /v1/chat/completions``."""
        if self._route(self.path) != "/chat/completions":
            self._error(404, f"no route POST {self.path}")
            return
        length = int(self.headers.get("Content-Length") or 0)
        if length <= 0 or length > MAX_BODY:
            self._error(400, "a JSON body of at most 64 MB is required")
            return
        raw = self.rfile.read(length)
        if not self._allowed():
            return
        try:
            body = json.loads(raw)
            messages = body["messages"]
            model = str(body.get("model", "pixel"))
        except (ValueError, KeyError, TypeError):
            self._error(400, "the body must be JSON with a messages list")
            return
        status = _MAGIC_STATUS.get(model)
        if status == 401:
            self._error(
                401, f"Incorrect API key provided: {self._bearer()}.", "authentication_error"
            )
            return
        if status is not None:
            self._error(status, f"magic model {model!r} answers HTTP {status}")
            return

        fault = self.server.draw_fault()
        if self.server.latency_ms:
            time.sleep(self.server.latency_ms / 1000.0)
        if fault == "http500":
            self._error(500, "injected fault: internal server error", "server_error")
            return
        if fault == "timeout":
            self._hold_and_drop()
            return
        try:
            text = _GARBAGE if fault == "garbage" else self.server.engine.answer(messages)
            prompt_tokens = _prompt_tokens(messages)
        except (ValueError, TypeError, AttributeError) as exc:
            self._error(400, f"could not read the request: {exc}")
            return
        completion_tokens = estimate_tokens(text)
        self._send_json(
            200,
            {
                "id": f"chatcmpl-{uuid.uuid4().hex[:24]}",
                "object": "chat.completion",
                "created": int(time.time()),
                "model": model,
                "choices": [
                    {
                        "index": 0,
                        "message": {"role": "assistant", "content": text},
                        "finish_reason": "stop",
                    }
                ],
                "usage": {
                    "prompt_tokens": prompt_tokens,
                    "completion_tokens": completion_tokens,
                    "total_tokens": prompt_tokens + completion_tokens,
                },
            },
        )

    def _hold_and_drop(self) -> None:
        """Hold the request about ``HOLD_S`` seconds, then close without answering."""
        deadline = time.monotonic() + HOLD_S
        while time.monotonic() < deadline and not self.server.stopping.is_set():
            time.sleep(0.05)
        self.close_connection = True
        # OSError: the client already gave up and closed its end.
        with contextlib.suppress(OSError):
            self.connection.shutdown(socket.SHUT_RDWR)


def _prompt_tokens(messages: Any) -> int:
    """The project's estimate for a conversation: its text plus each image's tiles."""
    texts, images = conversation_contents(messages)
    for m in messages:
        if m.get("role") != "user" and isinstance(m.get("content"), str):
            texts.append(m["content"])
    tiles = 0
    for url in images:
        h, w = decode_image(decode_data_url(url)).shape[:2]
        tiles += image_tiles(w, h)
    return estimate_tokens("".join(texts), tiles)


@contextmanager
def start_server(
    port: int = 0,
    latency_ms: float = 0.0,
    fault_rate: float = 0.0,
    seed: int = 0,
    **kwargs: Any,
) -> Iterator[tuple[VLMServer, str]]:
    """Run a :class:`VLMServer` in a background thread; yields ``(server, base_url)``.

    Extra keyword arguments (``require_key``, ``host``, ``engine``) go to the server.
    """
    server = VLMServer(port, latency_ms=latency_ms, fault_rate=fault_rate, seed=seed, **kwargs)
    # A short poll interval makes shutdown quick (the default waits up to 0.5 s).
    thread = threading.Thread(
        target=server.serve_forever,
        kwargs={"poll_interval": 0.05},
        name="skillnav-vlm",
        daemon=True,
    )
    thread.start()
    try:
        yield server, server.url
    finally:
        server.stopping.set()
        server.shutdown()
        server.server_close()
        thread.join(timeout=5.0)


def serve(server: VLMServer) -> None:
    """Serve until interrupted (the command line's loop)."""
    try:
        server.serve_forever()
    finally:
        server.stopping.set()
        server.server_close()
