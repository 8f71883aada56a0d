"""Run folders in, configurations out: load, group by configuration, merge, re-summarise.

A *configuration* is everything in a run's ``config.run`` that can change a
result, plus the ``episodes_hash`` (which episodes the run was drawn from).
Folders with equal configurations are pieces of one evaluation (shards,
resumed runs, re-runs of the same episodes) and are merged into one list of
episode lines; folders with different configurations stay apart and are
only ever compared side by side.

What is ignored when comparing (:data:`IGNORED_KEYS`): the ``eval.*`` keys
that only say *how* the run was executed, and ``hydra.*`` (output paths).
Provenance (``versions``, ``git_commit``, ``plugins``) does not split a
configuration, but a difference is reported as a warning.

The merged summary is recomputed by :func:`skillnav_core.eval.summary.summarize`
from the merged lines, so merging the shards of a run gives the summary of
the same run done in one go.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from skillnav_core.errors import SkillNavError

# Only ``eval.summary``: ``eval.runner`` imports the agent (and so the VLM layer), which the
# report must not depend on. The file names are those of DESIGN.md, "Outputs of an evaluation run".
from skillnav_core.eval.summary import summarize

__all__ = [
    "IGNORED_KEYS",
    "PROVENANCE_KEYS",
    "VOLATILE_LINE_KEYS",
    "Configuration",
    "ReportError",
    "RunFolder",
    "comparable_config",
    "config_differences",
    "expand_run_dirs",
    "flatten",
    "group_runs",
    "load_run",
    "merge_lines",
    "read_jsonl",
]

EPISODES_FILE = "episodes.jsonl"
SUMMARY_FILE = "summary.json"
STEPS_DIR = "steps"

#: Dotted keys of ``config.run`` that describe the execution, not the experiment.
IGNORED_KEYS = frozenset(
    {
        "eval.shard",
        "eval.num_shards",
        "eval.resume",
        "eval.executor",
        "eval.workers",
        "eval.concurrency",
        "eval.progress",
        "eval.step_logs",
    }
)
#: Top-level sections of ``config.run`` ignored as a whole (output directories).
IGNORED_SECTIONS = frozenset({"hydra"})
#: Provenance fields of ``summary.json``'s ``config``: reported, never blocking.
PROVENANCE_KEYS = ("versions", "git_commit", "plugins")
#: Fields of an episode line that may differ between two runs of the same episode.
#: ``timing`` is host-dependent by design; a crash's ``traceback`` holds file paths.
VOLATILE_LINE_KEYS = frozenset({"timing", "traceback"})


class ReportError(SkillNavError):
    """A run folder cannot be read or merged (printed as one line by the CLI)."""


@dataclass
class RunFolder:
    """One ``skillnav eval`` output folder as read from disk."""

    path: Path
    lines: list[dict[str, Any]]
    config: dict[str, Any]
    summary: dict[str, Any] | None = None
    warnings: list[str] = field(default_factory=list)

    @property
    def run_config(self) -> dict[str, Any]:
        """The resolved Hydra config of the run (``config.run``)."""
        run = self.config.get("run")
        return dict(run) if isinstance(run, Mapping) else {}

    @property
    def steps_dir(self) -> Path:
        """Where the run's per-step logs live."""
        return self.path / STEPS_DIR


@dataclass
class Configuration:
    """Run folders of one configuration, merged.

    ``lines`` are the merged episode lines sorted by id, ``origin`` maps each
    episode id to the folder whose step log is used for it, and ``summary``
    is recomputed from ``lines``.
    """

    label: str
    runs: list[RunFolder]
    lines: list[dict[str, Any]]
    origin: dict[str, RunFolder]
    summary: dict[str, Any]
    comparable: dict[str, Any]
    warnings: list[str] = field(default_factory=list)

    @property
    def slug(self) -> str:
        """A file-name-safe form of the label."""
        return re.sub(r"[^A-Za-z0-9._-]+", "-", self.label).strip("-")[:60] or "config"

    def steps_file(self, episode_id: str) -> Path:
        """The step log of one episode (it may not exist)."""
        return self.origin[episode_id].steps_dir / f"{episode_id}.jsonl"


def read_jsonl(path: Path) -> list[dict[str, Any]]:
    """Read a JSON-lines file; a torn last line (a run killed mid-write) is dropped.

    A bad line anywhere else means a damaged file and is a :class:`ReportError`.
    """
    lines: list[dict[str, Any]] = []
    with path.open(encoding="utf-8") as fh:
        raw_lines = fh.read().splitlines()
    for number, raw in enumerate(raw_lines, 1):
        if not raw.strip():
            continue
        try:
            lines.append(json.loads(raw))
        except json.JSONDecodeError:
            if any(r.strip() for r in raw_lines[number:]):
                raise ReportError(f"{path}:{number}: not valid JSON; the file is damaged") from None
    return lines


def expand_run_dirs(paths: Iterable[str | Path]) -> list[Path]:
    """Run folders named on the command line; a folder without results is searched one level down.

    This lets ``skillnav report multirun/2024-01-01/12-00-00`` pick up every
    job of a Hydra multirun.
    """
    out: list[Path] = []
    for raw in paths:
        path = Path(raw)
        if (path / EPISODES_FILE).is_file():
            out.append(path)
            continue
        if not path.is_dir():
            raise ReportError(f"{path}: no such run folder")
        children = sorted(
            (p for p in path.iterdir() if (p / EPISODES_FILE).is_file()),
            key=lambda p: (not p.name.isdigit(), int(p.name) if p.name.isdigit() else 0, p.name),
        )
        if not children:
            raise ReportError(
                f"{path}: not a run folder (no {EPISODES_FILE} in it or in its sub-folders)"
            )
        out.extend(children)
    return out


def load_run(path: str | Path) -> RunFolder:
    """Read a run folder: its episode lines and the config from ``summary.json``.

    An interrupted run has no ``summary.json`` yet; its config is then read
    from ``.hydra/config.yaml`` (without provenance) and a warning says so.
    """
    path = Path(path)
    episodes = path / EPISODES_FILE
    if not episodes.is_file():
        raise ReportError(f"{path}: no {EPISODES_FILE}; is this a `skillnav eval` output folder?")
    lines = read_jsonl(episodes)
    warnings: list[str] = []
    summary_path = path / SUMMARY_FILE
    summary: dict[str, Any] | None = None
    if summary_path.is_file():
        try:
            summary = json.loads(summary_path.read_text(encoding="utf-8"))
        except json.JSONDecodeError as exc:
            raise ReportError(f"{summary_path}: not valid JSON ({exc})") from None
    if summary is not None and isinstance(summary.get("config"), Mapping):
        config = dict(summary["config"])
    else:
        hydra_cfg = path / ".hydra" / "config.yaml"
        if not hydra_cfg.is_file():
            raise ReportError(f"{path}: neither {SUMMARY_FILE} nor .hydra/config.yaml to read")
        # Unresolved interpolations would compare as text; the eval configs use none.
        config = {"run": yaml.safe_load(hydra_cfg.read_text(encoding="utf-8")) or {}}
        warnings.append(
            f"{path}: no {SUMMARY_FILE} (interrupted run?); config read from .hydra/config.yaml, "
            "provenance unknown"
        )
    return RunFolder(path, lines, config, summary, warnings)


def flatten(data: Any, prefix: str = "") -> dict[str, Any]:
    """Nested mappings as ``{dotted.path: leaf}``; lists are leaves (compared whole)."""
    if isinstance(data, Mapping) and data:
        out: dict[str, Any] = {}
        for key in sorted(data, key=str):
            out.update(flatten(data[key], f"{prefix}.{key}" if prefix else str(key)))
        return out
    return {prefix: data} if prefix else {}


def comparable_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """The dotted keys that define a configuration (``run.*`` minus the ignored, plus the hash)."""
    run = config.get("run")
    run = run if isinstance(run, Mapping) else {}
    flat = {
        key: value
        for key, value in flatten(run).items()
        if key not in IGNORED_KEYS and key.split(".", 1)[0] not in IGNORED_SECTIONS
    }
    if config.get("episodes_hash") is not None:
        flat["episodes_hash"] = config["episodes_hash"]
    return flat


def _canonical(value: Any) -> str:
    return json.dumps(value, sort_keys=True, default=str)


def config_differences(configs: Sequence[Mapping[str, Any]]) -> list[tuple[str, list[Any]]]:
    """Dotted keys whose values are not all equal, with each configuration's value.

    ``configs`` are outputs of :func:`comparable_config`; a key missing from
    one of them has the value ``None`` there.
    """
    keys = sorted(set().union(*(c.keys() for c in configs))) if configs else []
    out = []
    for key in keys:
        values = [c.get(key) for c in configs]
        if len({_canonical(v) for v in values}) > 1:
            out.append((key, values))
    return out


def _stable(line: Mapping[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in line.items() if k not in VOLATILE_LINE_KEYS}


def merge_lines(
    runs: Sequence[RunFolder],
) -> tuple[list[dict[str, Any]], dict[str, RunFolder]]:
    """Union of the runs' episode lines, by id.

    The same id in two folders is fine when both lines agree on everything
    but :data:`VOLATILE_LINE_KEYS` (a resumed or repeated run); a line that
    disagrees means the folders are not the same evaluation, and that is a
    :class:`ReportError` naming the episode, the folders and the fields.
    """
    merged: dict[str, dict[str, Any]] = {}
    origin: dict[str, RunFolder] = {}
    for run in runs:
        for line in run.lines:
            eid = str(line["id"])
            if eid not in merged:
                merged[eid], origin[eid] = line, run
                continue
            old, new = _stable(merged[eid]), _stable(line)
            if _canonical(old) != _canonical(new):
                fields = sorted(
                    k
                    for k in set(old) | set(new)
                    if _canonical(old.get(k)) != _canonical(new.get(k))
                )
                raise ReportError(
                    f"episode {eid!r} has conflicting results in {origin[eid].path} and "
                    f"{run.path} (fields: {', '.join(fields)}); these folders have the same "
                    "configuration, so they should agree. Remove the wrong one."
                )
    return [merged[k] for k in sorted(merged)], origin


def _provenance_warnings(runs: Sequence[RunFolder]) -> list[str]:
    out = []
    first = runs[0]
    for run in runs[1:]:
        for key in PROVENANCE_KEYS:
            a, b = first.config.get(key), run.config.get(key)
            if a is None or b is None or _canonical(a) == _canonical(b):
                continue
            detail = ""
            if isinstance(a, Mapping) and isinstance(b, Mapping):
                diffs = [k for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]
                detail = ": " + ", ".join(f"{k} {a.get(k)} vs {b.get(k)}" for k in diffs)
            elif not isinstance(a, list):
                detail = f": {a} vs {b}"
            warnings_line = f"{key} differ between {first.path} and {run.path}{detail}"
            out.append(warnings_line)
    return out


def _shard_warnings(runs: Sequence[RunFolder]) -> list[str]:
    """Say so when the merged folders are shards and some shard is missing."""
    shards: dict[int, set[int]] = {}
    for run in runs:
        ev = run.run_config.get("eval") or {}
        n = int(ev.get("num_shards", 1) or 1)
        shards.setdefault(n, set()).add(int(ev.get("shard", 0) or 0))
    out = []
    for n, seen in sorted(shards.items()):
        missing = sorted(set(range(n)) - seen)
        if n > 1 and missing:
            out.append(
                f"only shards {sorted(seen)} of eval.num_shards={n} are present "
                f"(missing {missing}); the summary covers those episodes only"
            )
    return out


def _short(value: Any, width: int = 28) -> str:
    text = value if isinstance(value, str) else _canonical(value)
    return text if len(text) <= width else text[: width - 1] + "…"


def _labels(comparables: Sequence[Mapping[str, Any]], runs: Sequence[RunFolder]) -> list[str]:
    """Short names: the differing keys' values; the benchmark name when there is one config."""
    diffs = config_differences(comparables)
    labels = []
    for i, _ in enumerate(comparables):
        if not diffs:
            bench = runs[0].run_config.get("benchmark") or {}
            labels.append(str(bench.get("name") or runs[0].path.name or "run"))
            continue
        # The hash only changes with the benchmark: name it last, and only if nothing else differs.
        keys = [k for k, _ in diffs if k != "episodes_hash"] or ["episodes_hash"]
        parts = [f"{k.rsplit('.', 1)[-1]}={_short(dict(diffs)[k][i], 16)}" for k in keys[:2]]
        if len(keys) > 2:
            parts.append(f"+{len(keys) - 2}")
        labels.append(" ".join(parts))
    # Two configurations may still share a label (truncated values): number them.
    for i, label in enumerate(labels):
        if labels.count(label) > 1:
            labels[i] = f"{label} #{i + 1}"
    return labels


def group_runs(runs: Sequence[RunFolder]) -> list[Configuration]:
    """Group folders by configuration (first appearance first: the first is the baseline)."""
    if not runs:
        raise ReportError("no run folders given")
    groups: dict[str, list[RunFolder]] = {}
    comparables: dict[str, dict[str, Any]] = {}
    for run in runs:
        comp = comparable_config(run.config)
        key = _canonical(comp)
        groups.setdefault(key, []).append(run)
        comparables.setdefault(key, comp)
    keys = list(groups)
    labels = _labels([comparables[k] for k in keys], [groups[k][0] for k in keys])
    out = []
    for key, label in zip(keys, labels):
        members = groups[key]
        lines, origin = merge_lines(members)
        warnings = [w for run in members for w in run.warnings]
        warnings += _provenance_warnings(members) + _shard_warnings(members)
        summary = summarize(lines, members[0].config)
        out.append(
            Configuration(label, members, lines, origin, summary, comparables[key], warnings)
        )
    return out
