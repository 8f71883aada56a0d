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
import queue
import time
import traceback
from collections.abc import Callable, Generator, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from skillnav_core.agent import Agent, EpisodeLog
from skillnav_core.errors import ConfigError, FatalRunError
from skillnav_core.eval.config import RunConfig
from skillnav_core.eval.evaluator import label_episode
from skillnav_core.eval.summary import summarize
from skillnav_core.state import EpisodeSpec

__all__ = [
    "EpisodeResult",
    "EpisodeSource",
    "Executor",
    "RunOutputs",
    "error_line",
    "grouped",
    "load_lines",
    "run_evaluation",
    "run_group",
]

EPISODES_FILE = "episodes.jsonl"
SUMMARY_FILE = "summary.json"
STEPS_DIR = "steps"


@dataclass
class EpisodeSource:
    """What the runner needs from a benchmark and the agent, in one process.

    ``make_world(episode)`` returns ``(env, ground_truth)`` for the episode's
    scene; the runner only hands the env to the agent and the ground truth
    to the evaluator. ``ground_truth`` exposes ``geodesic(xy, category)`` and
    ``is_success(xy, category)``. ``agent_factory()`` builds a fresh agent
    (fresh VLM backend and skills) for each episode.
    """

    make_world: Callable[[EpisodeSpec], tuple[Any, Any]]
    agent_factory: Callable[[], Agent]
    skills: list[str]
    close_world: Callable[[Any], None] = lambda env: None


@dataclass(frozen=True)
class EpisodeResult:
    """One finished episode: its ``episodes.jsonl`` line and its per-step records."""

    line: dict[str, Any]
    steps: list[dict[str, Any]]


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


def error_line(episode: EpisodeSpec, message: str, trace: str | None = None) -> dict[str, Any]:
    """The ``episodes.jsonl`` line of an episode that crashed (outcome ``error``)."""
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
        "error": message,
        "traceback": trace,
    }


def _progress(total: int, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, desc="episodes", unit="ep", disable=not enabled, dynamic_ncols=True)


def grouped(episodes: Sequence[EpisodeSpec]) -> list[list[EpisodeSpec]]:
    """Episodes of the same scene together, so each house is built once."""
    by_scene: dict[tuple[str, int], list[EpisodeSpec]] = {}
    for ep in episodes:
        by_scene.setdefault((ep.scene, ep.scene_seed), []).append(ep)
    return list(by_scene.values())


def _run_one(
    source: EpisodeSource, env: Any, ground_truth: Any, episode: EpisodeSpec, step_logs: bool
) -> EpisodeResult:
    """One episode in ``env``; a crash becomes an ``error`` line, a fatal error propagates."""
    started = time.perf_counter()
    log: EpisodeLog | None = None
    try:
        log = source.agent_factory().run_episode(env, episode, step_logs=step_logs)
        line = _episode_line(episode, log, ground_truth, source.skills)
    except FatalRunError:
        raise  # the whole run stops; finished episodes are already on disk
    except Exception as exc:
        line = error_line(episode, f"{type(exc).__name__}: {exc}", traceback.format_exc(limit=8))
    line["timing"] = {
        "wall_s": round(time.perf_counter() - started, 3),
        "vlm_latency_s": round(log.vlm_latency_s, 3) if log else None,
        "pid": os.getpid(),
    }
    return EpisodeResult(line, log.step_log if (log is not None and step_logs) else [])


def run_group(
    source: EpisodeSource, group: Sequence[EpisodeSpec], step_logs: bool, concurrency: int = 1
) -> Generator[EpisodeResult, None, None]:
    """Run the episodes of one scene, yielding each as it finishes.

    With ``concurrency`` N > 1, N episodes are in flight at once in threads,
    each in a world of its own (one pybullet client per world), which pays
    off against a latency-bound VLM backend: a thread waiting on HTTP lets
    the others work. Every episode still has its own agent, maps and seeded
    backend, so the results equal a serial run's.
    """
    if concurrency <= 1 or len(group) == 1:
        env, ground_truth = source.make_world(group[0])
        try:
            for episode in group:
                yield _run_one(source, env, ground_truth, episode, step_logs)
        finally:
            source.close_world(env)
        return
    worlds: queue.SimpleQueue[tuple[Any, Any]] = queue.SimpleQueue()
    built = [source.make_world(group[0]) for _ in range(min(concurrency, len(group)))]
    for world in built:
        worlds.put(world)

    def task(episode: EpisodeSpec) -> EpisodeResult:
        env, ground_truth = worlds.get()
        try:
            return _run_one(source, env, ground_truth, episode, step_logs)
        finally:
            worlds.put((env, ground_truth))

    try:
        with ThreadPoolExecutor(max_workers=len(built)) as pool:
            futures = [pool.submit(task, episode) for episode in group]
            for future in as_completed(futures):
                yield future.result()
    finally:
        for env, _ in built:
            source.close_world(env)


class Executor(Protocol):
    """Runs groups of episodes somewhere and yields their results as they finish."""

    def run(self, groups: list[list[EpisodeSpec]]) -> Iterator[EpisodeResult]:
        """Yield one result per episode of ``groups``, in any order."""
        ...


def run_evaluation(
    cfg: RunConfig,
    out_dir: Path,
    episodes: Sequence[EpisodeSpec],
    episodes_hash: str,
    executor: Executor,
    provenance: dict[str, Any],
) -> RunOutputs:
    """Run the episodes not already in ``out_dir`` and write the summary."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / EPISODES_FILE
    if path.exists() and not cfg.eval.resume and load_lines(path):
        raise ConfigError(
            f"eval.resume: {path} already holds results. Pass eval.resume=true to continue that "
            "run, or choose another hydra.run.dir."
        )
    _repair_tail(path)
    done = {line["id"] for line in load_lines(path)}
    wanted = list(episodes)[cfg.eval.shard :: cfg.eval.num_shards]
    todo = [ep for ep in wanted if ep.id not in done]
    steps_dir = out_dir / STEPS_DIR
    if cfg.eval.step_logs:
        steps_dir.mkdir(exist_ok=True)
    bar = _progress(len(wanted), cfg.eval.progress)
    bar.update(len(wanted) - len(todo))
    ran = 0
    try:
        for result in executor.run(grouped(todo)):
            if cfg.eval.step_logs and result.steps:
                _write_steps(steps_dir / f"{result.line['id']}.jsonl", result.steps)
            _append(path, result.line)
            ran += 1
            bar.update(1)
            bar.set_postfix_str(f"{result.line['id']}: {result.line['outcome']}")
    finally:
        bar.close()
    wanted_ids = {e.id for e in wanted}
    lines = [ln for ln in load_lines(path) if ln["id"] in wanted_ids]
    summary = summarize(lines, {**provenance, "episodes_hash": episodes_hash})
    (out_dir / SUMMARY_FILE).write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    return RunOutputs(out_dir, summary, ran, len(wanted) - len(todo))


def _write_steps(path: Path, records: Sequence[dict[str, Any]]) -> None:
    with path.open("w", encoding="utf-8") as fh:
        for record in records:
            fh.write(json.dumps(record, sort_keys=True) + "\n")
