"""``skillnav serve-vlm``: the sub-command parses, starts, prints its URL and answers."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys

import openai
import pytest

from skillnav_core.cli import serve_vlm
from skillnav_core.errors import ConfigError


def test_parser_options() -> None:
    parser = argparse.ArgumentParser()
    serve_vlm.add_parser(parser.add_subparsers(dest="command"))
    ns = parser.parse_args(
        ["serve-vlm", "--port", "0", "--latency-ms", "5", "--fault-rate", "0.1", "--seed", "3"]
    )
    assert ns.handler is serve_vlm.run
    assert (ns.port, ns.latency_ms, ns.fault_rate, ns.seed, ns.host) == (
        0,
        5.0,
        0.1,
        3,
        "127.0.0.1",
    )


def test_other_hosts_are_refused() -> None:
    ns = argparse.Namespace(
        port=0, latency_ms=0.0, fault_rate=0.0, seed=0, require_key=None, host="0.0.0.0",
        verbose=False,
    )  # fmt: skip
    with pytest.raises(ConfigError, match="loopback"):
        serve_vlm.run(ns)


def test_command_serves_the_openai_client() -> None:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "skillnav_core.cli", "serve-vlm", "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    try:
        assert proc.stdout is not None
        url = proc.stdout.readline().strip()
        assert url.startswith("http://127.0.0.1:") and url.endswith("/v1")
        client = openai.OpenAI(api_key="unused", base_url=url, max_retries=0, timeout=5.0)
        reply = client.chat.completions.create(
            model="anything", messages=[{"role": "user", "content": "Say OK"}], max_tokens=1
        )
        assert reply.choices[0].message.content == "OK" and reply.usage is not None
        client.close()
    finally:
        proc.terminate()
        proc.wait(timeout=10)
