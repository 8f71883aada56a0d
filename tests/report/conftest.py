"""Fixture run folders for the report tests, written the way `skillnav eval` writes them.

The episode lines, step logs and `summary.json` are synthetic but follow the
real schema; `summary.json` is produced by the real `summarize()`. Scenes are
`houses` seed 0 (a real generator), so episode pictures can be drawn.
"""

from __future__ import annotations

import copy
import json
import math
import random
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from skillnav_core.eval.summary import summarize

CATEGORIES = ("bed", "chair", "plant", "sofa", "toilet", "tv_monitor")
BASE_RUN: dict[str, Any] = {
    "agent": {"alpha_max": 10.0, "alpha_soft": 7.0, "k": 6, "memory": "hints"},
    "benchmark": {"name": "houses", "generator": "houses", "scene_seeds": [0], "max_steps": 8},
    "eval": {
        "concurrency": 1,
        "executor": "serial",
        "num_shards": 1,
        "progress": True,
        "resume": False,
        "shard": 0,
        "step_logs": True,
        "workers": 1,
    },
    "skill_params": {},
    "skills": "all",
    "vlm": {"backend": "sim", "seed": 0},
    "world": {"max_move": 1.7},
}
PROVENANCE: dict[str, Any] = {
    "versions": {"skillnav": "0.1.0", "numpy": "2.0"},
    "git_commit": "abc123",
    "plugins": [{"plugin": "skillnav:vlm_sim", "version": "0.1.0"}],
    "episodes_hash": "h0",
}


def episode_line(i: int, rng: random.Random, success_p: float = 0.5) -> dict[str, Any]:
    """One synthetic `episodes.jsonl` line (scene `houses` seed 0)."""
    outcome = rng.choices(
        ["success", "false_positive", "max_steps", "error"],
        [success_p, (1 - success_p) * 0.45, (1 - success_p) * 0.45, (1 - success_p) * 0.1],
    )[0]
    success = outcome == "success"
    steps = 0 if outcome == "error" else rng.randint(3, 8)
    line: dict[str, Any] = {
        "id": f"houses-0000-{i:02d}",
        "scene": "houses",
        "scene_seed": 0,
        "category": CATEGORIES[i % len(CATEGORIES)],
        "outcome": outcome,
        "success": success,
        "spl": round(rng.uniform(0.3, 1.0), 6) if success else 0.0,
        "path_length": round(rng.uniform(1, 9), 4),
        "geodesic_start": round(rng.uniform(2, 8), 4),
        "geodesic_end": round(0.0 if success else rng.uniform(0.5, 6), 4),
        "steps": steps,
        "stopped": outcome in ("success", "false_positive"),
        "skills": ["anti_stuck", "revisit_penalty"],
        "vlm_calls": 3 * steps,
        "cache_hits": 0,
        "prompt_tokens": 900 * steps,
        "completion_tokens": 40 * steps,
        "vlm_errors": 0,
        "vlm_fallbacks": 0,
        "skill_activations": {"anti_stuck": rng.randint(0, 2), "revisit_penalty": steps},
        "skill_failures": [],
        "stuck_events": rng.randint(0, 2),
        "loop_events": rng.randint(0, 1),
        "error": "RuntimeError: boom" if outcome == "error" else None,
        "timing": {"wall_s": round(rng.uniform(1, 3), 3), "pid": rng.randint(1, 9999)},
    }
    if outcome == "error":
        line["traceback"] = "Traceback ...\nRuntimeError: boom"
    return line


def step_records(line: dict[str, Any], rng: random.Random) -> list[dict[str, Any]]:
    """A plausible step log: a walk through the house with some skill firings."""
    x, y = 2.0, 2.0
    out = []
    for t in range(int(line["steps"])):
        refined = [round(rng.uniform(0, 8), 4) for _ in range(6)]
        heading = max(range(6), key=lambda k: refined[k])
        trace = []
        if t % 3 == 2:
            refined[1] = 0.0
            trace.append(
                {
                    "skill": "anti_stuck",
                    "tier": "override",
                    "fired": True,
                    "directions": [1, 4],
                    "before": [3.1, 2.0],
                    "proposed": [0.0, 10.0],
                    "after": [0.0, 10.0],
                    "disks": [],
                }
            )
        if t >= 1:
            trace.append(
                {
                    "skill": "revisit_penalty",
                    "tier": "soft",
                    "fired": True,
                    "directions": [heading],
                    "before": [refined[heading]],
                    "proposed": [0.9],
                    "after": [refined[heading]],
                    "disks": [],
                }
            )
        last = line["stopped"] and t == line["steps"] - 1
        bearing = 2 * math.pi * heading / 6
        out.append(
            {
                "step": t,
                "pose": [round(x, 4), round(y, 4), 0.0],
                "predict": refined,
                "read": refined,
                "refined": refined,
                "heading": heading,
                "trace": trace,
                "subgoal": "the door",
                "detected": t > 3,
                "goal_pixel": None,
                "anchor": [3.0, 3.0, 0.4] if t > 4 else None,
                "action": "STOP" if last else {"distance": 0.8, "bearing": round(bearing, 4)},
                "choice": 1,
                "moved": 0.0 if last else 0.8,
                "collided": False,
                "timing": {"agent_ms": 20.0},
            }
        )
        if not last:
            x = min(8.0, max(1.0, x + 0.8 * math.cos(bearing)))
            y = min(7.5, max(1.0, y + 0.8 * math.sin(bearing)))
    return out


def write_run(
    path: Path,
    lines: list[dict[str, Any]],
    *,
    run: dict[str, Any] | None = None,
    provenance: dict[str, Any] | None = None,
    steps: bool = True,
    seed: int = 0,
) -> Path:
    """Write `episodes.jsonl`, `steps/*.jsonl` and `summary.json` into `path`."""
    path.mkdir(parents=True, exist_ok=True)
    with (path / "episodes.jsonl").open("w") as fh:
        for line in lines:
            fh.write(json.dumps(line, sort_keys=True) + "\n")
    if steps:
        (path / "steps").mkdir(exist_ok=True)
        for line in lines:
            if line["outcome"] == "error":
                continue
            rng = random.Random(f"{seed}-{line['id']}")
            with (path / "steps" / f"{line['id']}.jsonl").open("w") as fh:
                for rec in step_records(line, rng):
                    fh.write(json.dumps(rec, sort_keys=True) + "\n")
    config = {**copy.deepcopy(provenance or PROVENANCE), "run": run or copy.deepcopy(BASE_RUN)}
    (path / "summary.json").write_text(json.dumps(summarize(lines, config), indent=2))
    return path


def run_config(**changes: Any) -> dict[str, Any]:
    """`BASE_RUN` with dotted-key changes, e.g. `run_config(**{"eval.shard": 1})`."""
    run = copy.deepcopy(BASE_RUN)
    for dotted, value in changes.items():
        node = run
        *parents, leaf = dotted.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return run


def make_lines(n: int, seed: int = 0, success_p: float = 0.5) -> list[dict[str, Any]]:
    """`n` synthetic episode lines."""
    rng = random.Random(seed)
    return [episode_line(i, rng, success_p) for i in range(n)]


@pytest.fixture
def lines_factory() -> Callable[..., list[dict[str, Any]]]:
    return make_lines


@pytest.fixture
def run_factory(tmp_path: Path) -> Callable[..., Path]:
    """`run_factory(name, lines, **kw)` writes a run folder under `tmp_path`."""

    def make(name: str, lines: list[dict[str, Any]], **kw: Any) -> Path:
        return write_run(tmp_path / name, lines, **kw)

    return make


@pytest.fixture
def config_factory() -> Callable[..., dict[str, Any]]:
    return run_config
