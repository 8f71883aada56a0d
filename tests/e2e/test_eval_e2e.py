"""End to end: `skillnav eval` on real pybullet episodes writes complete, resumable results."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

SMALL = [
    "benchmark.scene_seeds=[0]",
    "benchmark.episodes_per_scene=3",
    "benchmark.max_steps=12",
    "eval.progress=false",
]
SUMMARY_KEYS = {
    "episodes",
    "sr",
    "spl",
    "fp_rate",
    "ms_rate",
    "errors",
    "per_category",
    "tokens_per_episode",
    "vlm_calls_per_episode",
    "vlm_errors",
    "vlm_fallbacks",
    "skill_activations",
    "stuck_events",
    "loop_events",
    "config",
    "cache_hits",
}
LINE_KEYS = {
    "id",
    "scene",
    "category",
    "outcome",
    "spl",
    "path_length",
    "geodesic_start",
    "geodesic_end",
    "steps",
    "vlm_calls",
    "prompt_tokens",
    "completion_tokens",
    "skill_activations",
    "stuck_events",
    "loop_events",
    "error",
    "timing",
}


def skillnav(*args: str, **kwargs) -> subprocess.CompletedProcess:
    env = {**os.environ, "SKILLNAV_LOAD_PLUGINS": ""}
    return subprocess.run(
        [sys.executable, "-m", "skillnav_core.cli", *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        **kwargs,
    )


def lines(run: Path) -> list[dict]:
    return [json.loads(x) for x in (run / "episodes.jsonl").read_text().splitlines()]


def without_config(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k != "config"}


def test_eval_writes_files_and_resume_matches_an_uninterrupted_run(tmp_path: Path) -> None:
    full = tmp_path / "full"
    done = skillnav("eval", *SMALL, f"hydra.run.dir={full}")
    assert done.returncode == 0, done.stderr
    assert "SR %" in done.stdout
    summary = json.loads((full / "summary.json").read_text())
    assert set(summary) >= SUMMARY_KEYS
    assert summary["episodes"] == 3
    for key in ("sr", "spl", "fp_rate", "ms_rate"):
        assert 0.0 <= summary[key] <= 100.0
    assert summary["config"]["versions"]["pybullet"]
    assert {p["distribution"] for p in summary["config"]["plugins"]} == {"skillnav"}
    assert len(summary["config"]["episodes_hash"]) == 64
    episodes = lines(full)
    assert [e["id"] for e in episodes] == ["houses-0000-00", "houses-0000-01", "houses-0000-02"]
    for e in episodes:
        assert set(e) >= LINE_KEYS, LINE_KEYS - set(e)
        assert e["outcome"] in {"success", "false_positive", "max_steps"}
        steps = (full / "steps" / f"{e['id']}.jsonl").read_text().splitlines()
        assert len(steps) == e["steps"]
        first = json.loads(steps[0])
        assert {"pose", "predict", "read", "refined", "heading", "trace", "action"} <= set(first)

    for e in episodes:  # eval.viz=failures (the default) draws every episode that failed
        picture = full / "episodes" / f"{e['id']}.png"
        assert picture.exists() == (e["outcome"] != "success")
        if picture.exists():
            assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    # kill a second run after its first episode lands, then resume it
    killed = tmp_path / "killed"
    env = {**os.environ, "SKILLNAV_LOAD_PLUGINS": ""}
    proc = subprocess.Popen(
        [sys.executable, "-m", "skillnav_core.cli", "eval", *SMALL, f"hydra.run.dir={killed}"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    target = killed / "episodes.jsonl"
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        if target.exists() and target.read_text().count("\n") >= 1:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert 1 <= len(lines(killed)) < 3, "the kill should land mid-run"
    assert not (killed / "summary.json").exists()

    refused = skillnav("eval", *SMALL, f"hydra.run.dir={killed}")
    assert refused.returncode == 2 and "eval.resume=true" in refused.stderr
    assert "Traceback" not in refused.stderr

    resumed = skillnav("eval", *SMALL, "eval.resume=true", f"hydra.run.dir={killed}")
    assert resumed.returncode == 0, resumed.stderr
    again = json.loads((killed / "summary.json").read_text())
    assert without_config(again) == without_config(summary)

    def strip(ls):
        return sorted(
            ({k: v for k, v in e.items() if k != "timing"} for e in ls),
            key=lambda e: e["id"],
        )

    assert strip(lines(killed)) == strip(episodes)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("skills=[no_such_skill]", "unknown skill 'no_such_skill'"),
        ("vlm.backend=nope", "unknown VLM backend 'nope'"),
        ("agent.stop_distance=-1", "agent.stop_distance"),
        ("skill_params.ghost.x=1", "skill_params.ghost: unknown skill"),
        ("benchmark.generator=castles", "unknown scene generator 'castles'"),
        ("vlm.plan_recall=2", "vlm.plan_recall"),
        ("world.sensor.width=-5", "world.sensor.width"),
    ],
)
def test_user_errors_exit_2_with_one_message(tmp_path: Path, override: str, message: str) -> None:
    out = skillnav("eval", *SMALL, override, f"hydra.run.dir={tmp_path}")
    assert out.returncode == 2, (out.returncode, out.stderr)
    assert message in out.stderr
    assert "Traceback" not in out.stderr


@pytest.mark.parametrize(
    ("override", "message"),
    [("benchmark=atlantis", "benchmark/atlantis"), ("nonsense_key=1", "nonsense_key")],
)
def test_hydra_composition_errors_exit_2(tmp_path: Path, override: str, message: str) -> None:
    out = skillnav("eval", override, f"hydra.run.dir={tmp_path}")
    assert out.returncode == 2 and message in out.stderr
    assert "Traceback" not in out.stderr
