"""The runner keeps going past a crashed episode and records it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from skillnav_core.errors import ConfigError
from skillnav_core.eval.config import validate_run_config
from skillnav_core.eval.executors import SerialExecutor
from skillnav_core.eval.runner import EpisodeSource, run_evaluation
from skillnav_core.state import EpisodeSpec, Pose


class CrashingAgent:
    def run_episode(self, env, episode, *, step_logs=True):
        raise RuntimeError(f"boom in {episode.id}")


def _episodes(n: int) -> list[EpisodeSpec]:
    return [EpisodeSpec(f"toy-{i}", "toy", 0, "chair", Pose(0, 0), i) for i in range(n)]


def _cfg(**eval_cfg):
    return validate_run_config(
        {"benchmark": {}, "vlm": {}, "eval": {"progress": False, **eval_cfg}}
    )


def test_a_crashed_episode_is_recorded_and_the_run_continues(tmp_path: Path) -> None:
    source = EpisodeSource(
        make_world=lambda ep: (None, None), agent_factory=CrashingAgent, skills=[]
    )
    out = run_evaluation(_cfg(), tmp_path, _episodes(3), "h", SerialExecutor(source, True), {})
    lines = [json.loads(x) for x in (tmp_path / "episodes.jsonl").read_text().splitlines()]
    assert [ln["outcome"] for ln in lines] == ["error"] * 3
    assert "boom in toy-1" in lines[1]["error"] and "RuntimeError" in lines[1]["traceback"]
    assert out.summary["episodes"] == 3 and out.summary["errors"] == 3 and out.summary["sr"] == 0.0


def test_existing_results_are_never_overwritten(tmp_path: Path) -> None:
    source = EpisodeSource(
        make_world=lambda ep: (None, None), agent_factory=CrashingAgent, skills=[]
    )
    run_evaluation(_cfg(), tmp_path, _episodes(1), "h", SerialExecutor(source, True), {})
    with pytest.raises(ConfigError, match="eval.resume=true"):
        run_evaluation(_cfg(), tmp_path, _episodes(2), "h", SerialExecutor(source, True), {})
    again = run_evaluation(
        _cfg(resume=True), tmp_path, _episodes(2), "h", SerialExecutor(source, True), {}
    )
    assert (again.ran, again.skipped) == (1, 1)


def test_a_torn_last_line_is_repaired_on_resume(tmp_path: Path) -> None:
    source = EpisodeSource(
        make_world=lambda ep: (None, None), agent_factory=CrashingAgent, skills=[]
    )
    run_evaluation(_cfg(), tmp_path, _episodes(1), "h", SerialExecutor(source, True), {})
    with (tmp_path / "episodes.jsonl").open("a") as fh:
        fh.write('{"id": "toy-1", "outc')  # killed mid-write
    out = run_evaluation(
        _cfg(resume=True), tmp_path, _episodes(2), "h", SerialExecutor(source, True), {}
    )
    assert out.ran == 1 and out.summary["episodes"] == 2
