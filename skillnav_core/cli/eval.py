"""``skillnav eval``: the Hydra app that runs an evaluation.

Everything after ``eval`` is Hydra's command line: overrides such as
``skills=none vlm=sim benchmark=houses_val``, ``-m`` for multiruns,
``hydra.run.dir=DIR`` for the output folder. The composed config is validated
once, inside the task; a user error prints one message and exits with
status 2 instead of a traceback.
"""

from __future__ import annotations

import importlib.metadata as metadata
import logging
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from skillnav_core.errors import SkillNavError
from skillnav_core.resources import config_dir

__all__ = ["print_summary", "provenance", "run_hydra", "run_task"]

USER_ERROR = 2

PACKAGES = (
    "skillnav",
    "numpy",
    "pybullet",
    "pydantic",
    "hydra-core",
    "opencv-python-headless",
    "pluggy",
)


def provenance(registry: Any, run_config: dict[str, Any]) -> dict[str, Any]:
    """The resolved config plus package versions, git commit and loaded plugins."""
    versions: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    try:
        commit = (
            subprocess.run(
                ["git", "rev-parse", "HEAD"],
                cwd=Path(__file__).resolve().parent,
                capture_output=True,
                text=True,
                timeout=5,
                check=False,
            ).stdout.strip()
            or None
        )
    except (OSError, subprocess.SubprocessError):
        commit = None
    return {
        "run": run_config,
        "versions": versions,
        "git_commit": commit,
        "plugins": registry.plugins,
    }


def print_summary(summary: dict[str, Any], out_dir: Path) -> None:
    """A results table on stdout (rich)."""
    from rich.console import Console
    from rich.table import Table

    console = Console()
    table = Table(title=f"SkillNav evaluation: {summary['episodes']} episodes (per-episode means)")
    for col in ("SR %", "SPL %", "FP %", "MS %", "errors", "stuck", "loops", "VLM calls", "tokens"):
        table.add_column(col, justify="right")
    table.add_row(
        f"{summary['sr']:.1f}",
        f"{summary['spl']:.1f}",
        f"{summary['fp_rate']:.1f}",
        f"{summary['ms_rate']:.1f}",
        str(summary["errors"]),
        f"{summary['stuck_events_per_episode']:.2f}",
        f"{summary['loop_events_per_episode']:.2f}",
        f"{summary['vlm_calls_per_episode']:.1f}",
        f"{summary['tokens_per_episode']:.0f}",
    )
    console.print(table)
    cats = Table(title="per category")
    for col in ("category", "succ", "total", "SR %", "SPL %"):
        cats.add_column(col, justify="right")
    for name, row in summary["per_category"].items():
        cats.add_row(
            name, str(row["succ"]), str(row["total"]), f"{row['sr']:.1f}", f"{row['spl']:.1f}"
        )
    console.print(cats)
    if summary["skill_activations"]:
        acts = ", ".join(f"{k}: {v}" for k, v in summary["skill_activations"].items())
        console.print(f"skill activations: {acts}")
    console.print(f"results in {out_dir}")


def run_task(raw: dict[str, Any], out_dir: Path) -> dict[str, Any]:
    """Validate the composed config, run the evaluation, print and return the summary."""
    from skillnav_core.eval.config import validate_run_config
    from skillnav_core.eval.executors import make_executor
    from skillnav_core.eval.runner import run_evaluation
    from skillnav_core.eval.sources import benchmark_episodes, preflight
    from skillnav_core.registry import get_registry

    cfg = validate_run_config(raw)
    registry = get_registry()
    executor = make_executor(registry, cfg)
    episodes, digest = benchmark_episodes(registry, cfg)
    for line in preflight(registry, cfg, len(episodes[cfg.eval.shard :: cfg.eval.num_shards])):
        print(line, flush=True)
    outputs = run_evaluation(cfg, out_dir, episodes, digest, executor, provenance(registry, raw))
    if cfg.eval.viz != "none" and cfg.eval.step_logs:
        _pictures(registry, out_dir, cfg.eval.viz)
    print_summary(outputs.summary, out_dir)
    return outputs.summary


def _pictures(registry: Any, out_dir: Path, which: str) -> None:
    """Top-down pictures of the run's episodes (``eval.viz``) in ``out_dir/episodes``."""
    from skillnav_core.eval.runner import load_lines
    from skillnav_core.report.episode_viz import render_episode
    from skillnav_core.sim import GroundTruth

    lines = load_lines(out_dir / "episodes.jsonl")
    chosen = [ln for ln in lines if which == "all" or ln["outcome"] != "success"]
    chosen = [ln for ln in chosen if (out_dir / "steps" / f"{ln['id']}.jsonl").exists()]
    truths: dict[tuple[str, int], Any] = {}
    for line in chosen:
        key = (line["scene"], int(line["scene_seed"]))
        if key not in truths:
            truths[key] = GroundTruth(registry.scene(key[0])(key[1]))
        render_episode(
            out_dir,
            line["id"],
            out_dir / "episodes" / f"{line['id']}.png",
            ground_truth=truths[key],
        )
    if chosen:
        print(f"{len(chosen)} episode pictures in {out_dir / 'episodes'}")


def _hydra_args(args: Sequence[str]) -> list[str]:
    """Let ``skill_params.NAME.KEY=V`` add keys: skills are plugins our YAML cannot list."""
    return [f"++{a}" if a.startswith("skill_params.") else a for a in args]


def run_hydra(args: Sequence[str]) -> int:
    """Run the Hydra app with ``args`` as its command line; user errors exit with 2."""
    import hydra
    from hydra.core.hydra_config import HydraConfig
    from omegaconf import DictConfig, OmegaConf

    started = False

    @hydra.main(version_base=None, config_path=str(config_dir()), config_name="eval")
    def app(cfg: DictConfig) -> None:
        nonlocal started
        started = True
        # Hydra logs at INFO; the HTTP clients would log every VLM request.
        for name in ("httpx", "httpx2", "httpcore", "httpcore2", "openai"):
            logging.getLogger(name).setLevel(logging.WARNING)
        raw = OmegaConf.to_container(cfg, resolve=True)
        assert isinstance(raw, dict)
        out_dir = Path(HydraConfig.get().runtime.output_dir)
        try:
            run_task({str(k): v for k, v in raw.items()}, out_dir)
        except SkillNavError as exc:
            print(f"skillnav eval: error: {exc}", file=sys.stderr)
            sys.exit(2)

    saved = sys.argv
    sys.argv = ["skillnav eval", *_hydra_args(args)]
    try:
        app()
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
        # Hydra exits with 1 when the command line or the config cannot be composed:
        # that is a user error, reported by Hydra's own one-line message.
        return USER_ERROR if code == 1 and not started else code
    finally:
        sys.argv = saved
    return 0
