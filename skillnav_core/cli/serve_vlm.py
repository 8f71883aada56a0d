"""``skillnav serve-vlm``: a local OpenAI-compatible VLM server backed by the pixel engine.

Point ``vlm=openai`` at the printed URL (``vlm.base_url=...``) to run the real
client path with no network and no key; ``--fault-rate`` and ``--latency-ms``
make it misbehave on purpose. See ``docs/vlm-backends.md``.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from typing import Any

__all__ = ["add_parser", "run"]


def add_parser(sub: Any) -> None:
    """Add the ``serve-vlm`` sub-command."""
    p = sub.add_parser(
        "serve-vlm",
        help="serve the pixel-only VLM over an OpenAI-compatible API on 127.0.0.1",
        description=(
            "Serve POST /v1/chat/completions and GET /v1/models on loopback, answering "
            "SkillNav's four prompts from the images alone (the pixel engine)."
        ),
    )
    p.add_argument("--host", default="127.0.0.1", help="loopback only: 127.0.0.1 or localhost")
    p.add_argument("--port", type=int, default=0, help="TCP port; 0 picks a free one (default)")
    p.add_argument("--latency-ms", type=float, default=0.0, help="delay every chat reply by N ms")
    p.add_argument(
        "--fault-rate",
        type=float,
        default=0.0,
        help="probability that a chat request fails (garbage text, HTTP 500 or a ~2 s timeout)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the fault draws")
    p.add_argument(
        "--require-key",
        default=None,
        metavar="KEY",
        help="answer HTTP 401 unless the client sends this bearer key",
    )
    p.add_argument("--verbose", action="store_true", help="log every request on stderr")
    p.set_defaults(handler=run)


def run(ns: argparse.Namespace) -> int:
    """Start the server, print its URL and serve until interrupted."""
    from skillnav_core.vlm.server import VLMServer, serve

    server = VLMServer(
        ns.port,
        latency_ms=ns.latency_ms,
        fault_rate=ns.fault_rate,
        seed=ns.seed,
        require_key=ns.require_key,
        host=ns.host,
        verbose=ns.verbose,
    )
    print(server.url, flush=True)
    print(
        f"serving the pixel VLM; use: skillnav eval vlm=openai vlm.base_url={server.url} "
        "vlm.model=pixel vlm.require_key=false   (Ctrl-C stops)",
        file=sys.stderr,
        flush=True,
    )
    with contextlib.suppress(KeyboardInterrupt):
        serve(server)
    return 0
