"""The evaluation runner: episodes in, ``episodes.jsonl`` + ``summary.json`` out.

Each finished episode is appended to ``episodes.jsonl`` and flushed to disk
at once, so an interrupted run loses at most the episode in flight and
``eval.resume=true`` picks up where it stopped. A crashed episode is recorded
with outcome ``error`` and its message, and the run goes on. Every
host-dependent value (wall times, latencies, pid) sits under ``timing``;
everything else in a line is deterministic.
"""

from __future__ import annotations

import json
import os
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from skillnav_core.agent import Agent, EpisodeLog
from skillnav_core.errors import ConfigError
from skillnav_core.eval.config import RunConfig
from skillnav_core.eval.evaluator import label_episode
from skillnav_core.eval.summary import summarize
from skillnav_core.registry import Registry
from skillnav_core.state import EpisodeSpec

__all__ = ["EpisodeSource", "RunOutputs", "load_lines", "run_evaluation"]

EPISODES_FILE = "episodes.jsonl"
SUMMARY_FILE = "summary.json"
STEPS_DIR = "steps"


@dataclass
class EpisodeSource:
    """What the runner needs from a benchmark: its episodes and a world per scene.

    ``make_world(scene_seed)`` returns ``(env, ground_truth)``; the runner
    only hands the env to the agent and the ground truth to the evaluator.
    ``ground_truth`` exposes ``geodesic(xy, category)`` and
    ``is_success(xy, category)``.
    """

    episodes: list[EpisodeSpec]
    make_world: Callable[[EpisodeSpec], tuple[Any, Any]]
    episodes_hash: str
    close_world: Callable[[Any], None] = lambda env: None


@dataclass(frozen=True)
class RunOutputs:
    """Where a run wrote its results, and its summary."""

    directory: Path
    summary: dict[str, Any]
    ran: int
    skipped: int


def load_lines(path: Path) -> list[dict[str, Any]]:
    """Read ``episodes.jsonl``; a torn last line (a kill mid-write) is dropped."""
    if not path.exists():
        return []
    lines = []
    with path.open(encoding="utf-8") as fh:
        for number, raw in enumerate(fh, 1):
            raw = raw.strip()
            if not raw:
                continue
            try:
                lines.append(json.loads(raw))
            except json.JSONDecodeError:
                rest = fh.read().strip()
                if rest:
                    raise ConfigError(
                        f"{path}:{number}: not valid JSON; the file is damaged. Move it away "
                        "or start a new run directory."
                    ) from None
    return lines


def _append(path: Path, line: dict[str, Any]) -> None:
    with path.open("a", encoding="utf-8") as fh:
        fh.write(json.dumps(line, sort_keys=True) + "\n")
        fh.flush()
        os.fsync(fh.fileno())


def _repair_tail(path: Path) -> None:
    """Drop a partial last line left by a kill, so appends start on a new line."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        path.write_bytes(data[: data.rfind(b"\n") + 1])


def _episode_line(
    episode: EpisodeSpec, log: EpisodeLog, ground_truth: Any, skills: Sequence[str]
) -> dict[str, Any]:
    points = [(p.x, p.y) for p in log.poses]
    labels = label_episode(
        points,
        log.stopped,
        lambda xy: float(ground_truth.geodesic(xy, episode.target)),
        lambda xy: bool(ground_truth.is_success(xy, episode.target)),
    )
    return {
        "id": episode.id,
        "scene": episode.scene,
        "scene_seed": episode.scene_seed,
        "category": episode.target,
        **labels,
        "steps": log.steps,
        "stopped": log.stopped,
        "skills": list(skills),
        "vlm_calls": log.vlm_calls,
        "cache_hits": log.cache_hits,
        "prompt_tokens": log.prompt_tokens,
        "completion_tokens": log.completion_tokens,
        "vlm_errors": log.vlm_errors,
        "vlm_fallbacks": log.vlm_fallbacks,
        "skill_activations": dict(sorted(log.skill_activations.items())),
        "skill_failures": log.skill_failures,
        "error": None,
    }


def _error_line(episode: EpisodeSpec, exc: BaseException) -> dict[str, Any]:
    return {
        "id": episode.id,
        "scene": episode.scene,
        "scene_seed": episode.scene_seed,
        "category": episode.target,
        "outcome": "error",
        "success": False,
        "spl": 0.0,
        "steps": 0,
        "stopped": False,
        "error": f"{type(exc).__name__}: {exc}",
        "traceback": traceback.format_exc(limit=8),
    }


def _progress(total: int, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, desc="episodes", unit="ep", disable=not enabled, dynamic_ncols=True)


def _grouped(episodes: Sequence[EpisodeSpec]) -> Iterator[list[EpisodeSpec]]:
    """Episodes of the same scene together, so each house is built once."""
    by_scene: dict[str, list[EpisodeSpec]] = {}
    for ep in episodes:
        by_scene.setdefault(ep.scene, []).append(ep)
    yield from by_scene.values()


def run_evaluation(
    cfg: RunConfig,
    out_dir: Path,
    registry: Registry,
    source: EpisodeSource,
    agent_factory: Callable[[], Agent],
    provenance: dict[str, Any],
) -> RunOutputs:
    """Run the episodes of ``source`` not already in ``out_dir`` and write the summary."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / EPISODES_FILE
    if path.exists() and not cfg.eval.resume and load_lines(path):
        raise ConfigError(
            f"eval.resume: {path} already holds results. Pass eval.resume=true to continue that "
            "run, or choose another hydra.run.dir."
        )
    _repair_tail(path)
    done = {line["id"] for line in load_lines(path)}
    wanted = source.episodes[cfg.eval.shard :: cfg.eval.num_shards]
    todo = [ep for ep in wanted if ep.id not in done]
    skills = registry.resolve_skills(cfg.skills)
    steps_dir = out_dir / STEPS_DIR
    if cfg.eval.step_logs:
        steps_dir.mkdir(exist_ok=True)
    bar = _progress(len(wanted), cfg.eval.progress)
    bar.update(len(wanted) - len(todo))
    ran = 0
    try:
        for group in _grouped(todo):
            env, ground_truth = source.make_world(group[0])
            try:
                for episode in group:
                    started = time.perf_counter()
                    log: EpisodeLog | None = None
                    try:
                        log = agent_factory().run_episode(
                            env, episode, step_logs=cfg.eval.step_logs
                        )
                        line = _episode_line(episode, log, ground_truth, skills)
                    except Exception as exc:
                        line = _error_line(episode, exc)
                    line["timing"] = {
                        "wall_s": round(time.perf_counter() - started, 3),
                        "vlm_latency_s": round(log.vlm_latency_s, 3) if log else None,
                        "pid": os.getpid(),
                    }
                    if log is not None and cfg.eval.step_logs:
                        _write_steps(steps_dir / f"{episode.id}.jsonl", log)
                    _append(path, line)
                    ran += 1
                    bar.update(1)
                    bar.set_postfix_str(f"{line['id']}: {line['outcome']}")
            finally:
                source.close_world(env)
    finally:
        bar.close()
    lines = [ln for ln in load_lines(path) if ln["id"] in {e.id for e in wanted}]
    config = {**provenance, "episodes_hash": source.episodes_hash}
    summary = summarize(lines, config)
    (out_dir / SUMMARY_FILE).write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    return RunOutputs(out_dir, summary, ran, len(wanted) - len(todo))


def _write_steps(path: Path, log: EpisodeLog) -> None:
    with path.open("w", encoding="utf-8") as fh:
        for record in log.step_log:
            fh.write(json.dumps(record, sort_keys=True) + "\n")
