"""Executors: where the episodes of a run execute.

* ``serial``: in this process, one scene after another.
* ``ray``: Ray actors (``eval.ray_address=auto`` joins a running cluster;
  unset starts a local one with ``eval.workers`` CPUs), one whole scene per
  actor and one episode per call.
* ``process``: ``eval.workers`` processes of the standard library's
  ``ProcessPoolExecutor`` (spawned, so no pybullet or thread state is
  inherited). Each task is one whole scene, so a house is built once per
  task, and every finished episode travels back through a queue at once, so
  a worker that dies loses only the episodes in flight. Each of those is
  retried once, alone in a fresh pool; one that dies again is recorded as an
  ``error``.

Every worker (and the serial run) keeps to one core: one OpenCV thread and
one BLAS/OpenMP thread. Results do not depend on the executor: the lines of
``episodes.jsonl`` are equal once sorted by id with ``timing`` left out.
"""

from __future__ import annotations

import multiprocessing
import os
import queue as queue_mod
from collections.abc import Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from skillnav_core.errors import ConfigError
from skillnav_core.eval.config import RunConfig
from skillnav_core.eval.runner import (
    EpisodeResult,
    EpisodeSource,
    Executor,
    error_line,
    run_group,
)
from skillnav_core.registry import Registry
from skillnav_core.state import EpisodeSpec

__all__ = [
    "ProcessExecutor",
    "RayExecutor",
    "SerialExecutor",
    "make_executor",
    "single_thread",
]

_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def single_thread() -> None:
    """Keep this process on one core: OpenCV and (for children) BLAS use one thread."""
    import cv2

    cv2.setNumThreads(1)
    for var in _THREAD_VARS:
        os.environ.setdefault(var, "1")


class SerialExecutor:
    """Runs every group in this process."""

    def __init__(self, source: EpisodeSource, step_logs: bool, concurrency: int = 1) -> None:
        self.source, self.step_logs, self.concurrency = source, step_logs, concurrency

    def run(self, groups: list[list[EpisodeSpec]]) -> Iterator[EpisodeResult]:
        """Yield results scene by scene (``concurrency`` episodes of a scene in flight)."""
        single_thread()
        for group in groups:
            yield from run_group(self.source, group, self.step_logs, self.concurrency)


# -- process executor -----------------------------------------------------------
_WORKER: dict[str, Any] = {}
_DIED = "the worker process running this episode died twice (e.g. killed or crashed)"


def _init_worker(config: dict[str, Any], results: Any, step_logs: bool) -> None:
    # Processes run their scene's episodes one at a time, so that a dying worker
    # loses one episode; eval.concurrency applies to the serial executor.
    single_thread()
    from skillnav_core.eval.sources import episode_source
    from skillnav_core.registry import get_registry

    _WORKER["source"] = episode_source(get_registry(), RunConfig.model_validate(config))
    _WORKER["results"] = results
    _WORKER["step_logs"] = step_logs


def _run_task(group: list[EpisodeSpec]) -> int:
    results = _WORKER["results"]
    episodes = run_group(_WORKER["source"], group, _WORKER["step_logs"])
    for episode in group:
        results.put(("start", episode.id, None))
        results.put(("done", episode.id, next(episodes)))
    episodes.close()
    return len(group)


class ProcessExecutor:
    """Runs groups in ``workers`` spawned processes; see the module docstring."""

    def __init__(self, config: RunConfig, workers: int, step_logs: bool) -> None:
        self.config, self.workers, self.step_logs = config, workers, step_logs

    def run(self, groups: list[list[EpisodeSpec]]) -> Iterator[EpisodeResult]:
        """Yield results as workers finish them, retrying a dead worker's episode once.

        When a worker dies, the pool breaks and takes every in-flight episode
        with it, so the culprit is not known. Each episode that was in flight
        is therefore retried alone, in a pool of its own: an innocent one
        finishes there, and one that kills its worker a second time is
        recorded as an ``error``. Episodes that had not started go back to the
        shared pool with their scene.
        """
        single_thread()
        pending = [list(g) for g in groups if g]
        while pending:
            finished: set[str] = set()
            started: set[str] = set()
            yield from self._pool_round(pending, self.workers, finished, started)
            suspects, remaining = [], []
            for group in pending:
                left = [ep for ep in group if ep.id not in finished]
                suspects += [ep for ep in left if ep.id in started]
                rest = [ep for ep in left if ep.id not in started]
                if rest:
                    remaining.append(rest)
            for episode in suspects:
                done: set[str] = set()
                yield from self._pool_round([[episode]], 1, done, set())
                if episode.id not in done:
                    yield EpisodeResult({**error_line(episode, _DIED), "timing": {}}, [])
            pending = remaining

    def _pool_round(
        self,
        groups: list[list[EpisodeSpec]],
        workers: int,
        finished: set[str],
        started: set[str],
    ) -> Iterator[EpisodeResult]:
        ctx = multiprocessing.get_context("spawn")
        manager = ctx.Manager()
        results = manager.Queue()
        pool = ProcessPoolExecutor(
            max_workers=min(workers, len(groups)),
            mp_context=ctx,
            initializer=_init_worker,
            initargs=(self.config.model_dump(mode="json"), results, self.step_logs),
        )
        try:
            futures: list[Future[int]] = []
            for group in groups:
                futures.append(pool.submit(_run_task, group))
            while True:
                try:
                    kind, episode_id, result = results.get(timeout=0.2)
                except queue_mod.Empty:
                    if all(f.done() for f in futures) and results.empty():
                        break
                    continue
                started.add(episode_id)
                if kind == "done":
                    finished.add(episode_id)
                    yield result
            for f in futures:
                exc = f.exception()
                if exc is not None and not isinstance(exc, BrokenProcessPool):
                    raise exc
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
            manager.shutdown()


# -- ray executor -------------------------------------------------------------------
class _RayWorker:
    """A Ray actor holding one process's worlds and agents (see ``RayExecutor``)."""

    def __init__(self, config: dict[str, Any], step_logs: bool) -> None:
        single_thread()
        from skillnav_core.eval.sources import episode_source
        from skillnav_core.registry import get_registry

        self.source = episode_source(get_registry(), RunConfig.model_validate(config))
        self.step_logs = step_logs
        self.episodes: Iterator[EpisodeResult] | None = None

    def start(self, group: list[EpisodeSpec]) -> int:
        """Begin a scene: the world is built once, on the first ``next_result``."""
        self.episodes = run_group(self.source, group, self.step_logs)
        return len(group)

    def next_result(self) -> EpisodeResult:
        """Run the scene's next episode."""
        assert self.episodes is not None
        return next(self.episodes)


class RayExecutor:
    """Runs scenes on Ray actors, one episode per call, so a dead actor loses one episode.

    ``address`` joins an existing cluster (``auto``); ``None`` starts a local
    one with ``workers`` CPUs. Each actor takes whole scenes. When an actor
    dies, its in-flight episode is retried once on a fresh actor and then
    recorded as an ``error``; the scene's remaining episodes continue there.
    """

    def __init__(
        self, config: RunConfig, workers: int, step_logs: bool, address: str | None
    ) -> None:
        self.config, self.workers, self.step_logs, self.address = (
            config,
            workers,
            step_logs,
            address,
        )

    def run(self, groups: list[list[EpisodeSpec]]) -> Iterator[EpisodeResult]:
        """Yield results as actors finish them."""
        import ray

        started_here = not ray.is_initialized()
        if started_here:
            ray.init(
                address=self.address,
                num_cpus=None if self.address else self.workers,
                include_dashboard=False,
                log_to_driver=False,
                configure_logging=False,
            )
        try:
            yield from self._schedule(ray, [list(g) for g in groups if g])
        finally:
            if started_here:
                ray.shutdown()

    def _schedule(self, ray: Any, queue: list[list[EpisodeSpec]]) -> Iterator[EpisodeResult]:
        actor_cls: Any = ray.remote(num_cpus=1, max_restarts=0)(_RayWorker)
        config = self.config.model_dump(mode="json")
        attempts: dict[str, int] = {}
        busy: dict[Any, tuple[Any, list[EpisodeSpec]]] = {}  # ref -> (actor, rest of its scene)

        def launch(group: list[EpisodeSpec]) -> None:
            actor: Any = actor_cls.remote(config, self.step_logs)
            actor.start.remote(group)
            busy[actor.next_result.remote()] = (actor, group)

        while queue or busy:
            while queue and len(busy) < self.workers:
                launch(queue.pop(0))
            (ref,), _ = ray.wait(list(busy), num_returns=1)
            worker, group = busy.pop(ref)
            episode, rest = group[0], group[1:]
            try:
                result = ray.get(ref)
            except ray.exceptions.RayActorError:
                attempts[episode.id] = attempts.get(episode.id, 0) + 1
                if attempts[episode.id] < 2:
                    queue.insert(0, group)  # retry the scene from this episode on a new actor
                else:
                    yield EpisodeResult({**error_line(episode, _DIED), "timing": {}}, [])
                    if rest:
                        queue.insert(0, rest)
                continue
            yield result
            if rest:
                busy[worker.next_result.remote()] = (worker, rest)
            else:
                ray.kill(worker)


def make_executor(registry: Registry, cfg: RunConfig) -> Executor:
    """The executor ``eval.executor`` names, validated before any episode runs."""
    from skillnav_core.eval.sources import episode_source

    source = episode_source(registry, cfg)  # validates skills, params and the VLM config
    if cfg.eval.executor == "process":
        return ProcessExecutor(cfg, cfg.eval.workers, cfg.eval.step_logs)
    if cfg.eval.executor == "ray":
        try:
            import ray  # noqa: F401
        except ModuleNotFoundError:
            raise ConfigError(
                "eval.executor=ray needs Ray: pip install 'skillnav[ray]' (or pip install ray)"
            ) from None
        return RayExecutor(cfg, cfg.eval.workers, cfg.eval.step_logs, cfg.eval.ray_address)
    return SerialExecutor(source, cfg.eval.step_logs, cfg.eval.concurrency)
