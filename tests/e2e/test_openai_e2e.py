"""End to end through the real `openai` client: `skillnav eval vlm=openai` against serve-vlm."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from skillnav_core.vlm.server import FAULTS, start_server

pytestmark = pytest.mark.slow

SMALL = [
    "benchmark.scene_seeds=[0]",
    "benchmark.episodes_per_scene=2",
    "benchmark.max_steps=5",
    "eval.progress=false",
    "vlm=openai",
    "vlm.model=skillnav-pixel",
    "vlm.api_key_env=SKILLNAV_TEST_KEY",
    "vlm.max_retries=0",
    "vlm.timeout_s=1.0",
]
SECRET = "sk-test-DO-NOT-LEAK-0123456789"


def eval_against(url: str, out: Path, *extra: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "SKILLNAV_LOAD_PLUGINS": "", "SKILLNAV_TEST_KEY": SECRET}
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "skillnav_core.cli",
            "eval",
            *SMALL,
            f"vlm.base_url={url}",
            f"vlm.cache_dir={out.parent / 'cache'}",
            f"hydra.run.dir={out}",
            *extra,
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_eval_through_the_openai_client(tmp_path: Path) -> None:
    with start_server() as (server, url):
        out = tmp_path / "run"
        done = eval_against(url, out)
        assert done.returncode == 0, done.stderr
        assert "VLM cost estimate" in done.stdout and "VLM check passed" in done.stdout
        summary = json.loads((out / "summary.json").read_text())
        assert summary["episodes"] == 2 and summary["errors"] == 0
        assert summary["vlm_calls_per_episode"] > 0 and summary["tokens_per_episode"] > 0
        first_requests = server.stats["requests"]
        # a rerun is served from the on-disk cache: no repeat requests
        again = eval_against(url, tmp_path / "rerun")
        assert again.returncode == 0, again.stderr
        rerun = json.loads((tmp_path / "rerun" / "summary.json").read_text())
        assert rerun["cache_hits"] > 0
        assert server.stats["requests"] - first_requests <= 1  # only the pre-flight check
    written = [p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()]
    assert not any(SECRET.encode() in data for data in written), "the API key leaked into a file"
    assert SECRET not in done.stdout + done.stderr


def test_bad_model_stops_before_any_episode(tmp_path: Path) -> None:
    with start_server() as (_, url):
        out = tmp_path / "run"
        done = eval_against(url, out, "vlm.model=error-404")
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert not (out / "episodes.jsonl").exists() or not (out / "episodes.jsonl").read_text()


def test_faults_are_counted_and_nothing_is_lost(tmp_path: Path) -> None:
    with start_server(fault_rate=0.2, seed=3) as (server, url):
        out = tmp_path / "run"
        done = eval_against(url, out, "vlm.cache=off", "vlm.max_retries=2")
    assert done.returncode == 0, done.stderr
    lines = [json.loads(x) for x in (out / "episodes.jsonl").read_text().splitlines()]
    assert len(lines) == 2 and all(r["outcome"] != "error" for r in lines)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["vlm_errors"] + summary["vlm_fallbacks"] > 0
    assert sum(server.stats[kind] for kind in FAULTS) > 0
