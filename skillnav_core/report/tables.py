"""The report's tables, computed from merged configurations.

Each function returns a :class:`~skillnav_core.report.document.Table` of
formatted cells; numbers come from the recomputed summaries (rates in
percent) or, for intervals, from :mod:`skillnav_core.report.bootstrap`.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from skillnav_core.eval.summary import OUTCOMES
from skillnav_core.report.bootstrap import (
    DEFAULT_RESAMPLES,
    Interval,
    bootstrap_mean,
    episode_values,
    paired_difference,
)
from skillnav_core.report.document import Table
from skillnav_core.report.merge import Configuration, config_differences, read_jsonl

__all__ = [
    "OUTCOME_NAMES",
    "Comparison",
    "SkillTimeline",
    "category_table",
    "compare",
    "comparison_table",
    "configurations_table",
    "differences_table",
    "failure_table",
    "skill_table",
    "skill_timeline",
    "summary_table",
]

OUTCOME_NAMES = {
    "success": "success",
    "false_positive": "false positive",
    "max_steps": "max steps",
    "error": "error",
}


def _f(value: Any, digits: int = 1) -> str:
    return f"{float(value):.{digits}f}" if value is not None else "-"


def configurations_table(configs: Sequence[Configuration]) -> Table:
    """Which folders make up each configuration, and their provenance."""
    rows = []
    for c in configs:
        first = c.runs[0].config
        commit = str(first.get("git_commit") or "-")[:10]
        folders = ", ".join(f"`{r.path}`" for r in c.runs)
        rows.append([f"**{c.label}**", str(len(c.lines)), str(len(c.runs)), commit, folders])
    return Table(["configuration", "episodes", "folders", "git commit", "run folders"], rows)


def differences_table(configs: Sequence[Configuration]) -> Table:
    """The dotted config keys that differ between configurations, with every value."""
    rows = []
    for key, values in config_differences([c.comparable for c in configs]):
        cells = []
        for v in values:
            text = "(absent)" if v is None else (v if isinstance(v, str) else json.dumps(v))
            cells.append(f"`{text if len(text) <= 60 else text[:59] + '…'}`")
        rows.append([f"`{key}`", *cells])
    return Table(["key", *(c.label for c in configs)], rows)


def summary_table(configs: Sequence[Configuration]) -> Table:
    """The headline numbers of each configuration (``summary.json``, recomputed)."""
    headers = [
        "configuration",
        "episodes",
        "SR %",
        "SPL %",
        "FP %",
        "MS %",
        "errors",
        "steps/ep",
        "VLM calls/ep",
        "tokens/ep",
        "stuck/ep",
        "loops/ep",
    ]
    rows = []
    for c in configs:
        s = c.summary
        rows.append(
            [
                c.label,
                str(s["episodes"]),
                _f(s["sr"]),
                _f(s["spl"]),
                _f(s["fp_rate"]),
                _f(s["ms_rate"]),
                str(s["errors"]),
                _f(s["mean_steps"]),
                _f(s["vlm_calls_per_episode"]),
                _f(s["tokens_per_episode"], 0),
                _f(s["stuck_events_per_episode"], 2),
                _f(s["loop_events_per_episode"], 2),
            ]
        )
    return Table(headers, rows)


def category_table(configs: Sequence[Configuration]) -> Table:
    """Per target category: ``SR / SPL (succ/total)`` of each configuration."""
    cats = sorted({cat for c in configs for cat in c.summary["per_category"]})
    rows = []
    for cat in [*cats, "all"]:
        row = [f"**{cat}**" if cat == "all" else cat]
        for c in configs:
            s = c.summary
            entry = (
                {
                    "sr": s["sr"],
                    "spl": s["spl"],
                    "succ": s["outcomes"]["success"],
                    "total": s["episodes"],
                }
                if cat == "all"
                else s["per_category"].get(cat)
            )
            row.append(
                "-"
                if not entry
                else f"{_f(entry['sr'])} / {_f(entry['spl'])} ({entry['succ']}/{entry['total']})"
            )
        rows.append(row)
    return Table(
        ["category", *(c.label for c in configs)],
        rows,
        "cells: SR % / SPL % (successes/episodes)",
    )


def failure_table(configs: Sequence[Configuration]) -> Table:
    """Outcome counts and shares, and stuck/loop events per episode."""
    headers = ["configuration", *(OUTCOME_NAMES[o] for o in OUTCOMES), "stuck/ep", "loops/ep"]
    rows = []
    for c in configs:
        s, n = c.summary, c.summary["episodes"]
        cells = [
            f"{s['outcomes'][o]} ({100.0 * s['outcomes'][o] / n:.1f}%)" if n else "0"
            for o in OUTCOMES
        ]
        rows.append(
            [
                c.label,
                *cells,
                _f(s["stuck_events_per_episode"], 2),
                _f(s["loop_events_per_episode"], 2),
            ]
        )
    return Table(headers, rows, "episodes (share of the configuration's episodes)")


@dataclass(frozen=True)
class Comparison:
    """SR and SPL of one configuration with intervals; deltas vs the baseline when paired."""

    label: str
    sr: Interval
    spl: Interval
    delta_sr: Interval | None
    delta_spl: Interval | None
    shared: int


def compare(
    configs: Sequence[Configuration], *, resamples: int = DEFAULT_RESAMPLES, seed: int = 0
) -> list[Comparison]:
    """Bootstrap SR/SPL per configuration and paired deltas vs the first configuration.

    A delta is computed only when the configuration shares episode ids with
    the baseline (then over those ids only).
    """
    base_sr = episode_values(configs[0].lines, "sr")
    base_spl = episode_values(configs[0].lines, "spl")
    out = []
    for i, c in enumerate(configs):
        sr, spl = episode_values(c.lines, "sr"), episode_values(c.lines, "spl")
        kw: dict[str, Any] = {"resamples": resamples, "seed": seed}
        shared = len(set(sr) & set(base_sr)) if i else 0
        out.append(
            Comparison(
                c.label,
                bootstrap_mean(list(sr.values()), **kw),
                bootstrap_mean(list(spl.values()), **kw),
                paired_difference(base_sr, sr, **kw) if shared else None,
                paired_difference(base_spl, spl, **kw) if shared else None,
                shared,
            )
        )
    return out


def comparison_table(comparisons: Sequence[Comparison], resamples: int, seed: int) -> Table:
    """SR/SPL with 95% intervals, and paired deltas vs the baseline."""
    rows = []
    base = comparisons[0].label
    for i, c in enumerate(comparisons):
        if i == 0:
            d_sr = d_spl = "(baseline)"
        elif c.delta_sr is None or c.delta_spl is None:
            d_sr = d_spl = "no shared episodes"
        else:
            d_sr = c.delta_sr.format(signed=True) + (" *" if c.delta_sr.excludes_zero else "")
            d_spl = c.delta_spl.format(signed=True) + (" *" if c.delta_spl.excludes_zero else "")
        rows.append(
            [
                c.label,
                str(c.sr.n),
                c.sr.format(),
                c.spl.format(),
                d_sr,
                d_spl,
                str(c.shared) if i else "-",
            ]
        )
    return Table(
        [
            "configuration",
            "episodes",
            "SR % [95% CI]",
            "SPL % [95% CI]",
            f"ΔSR vs {base}",
            f"ΔSPL vs {base}",
            "paired episodes",
        ],
        rows,
        f"percentile bootstrap, {resamples} resamples, seed {seed}; deltas are paired over the "
        "episodes both configurations ran; * = the interval excludes 0",
    )


@dataclass(frozen=True)
class SkillTimeline:
    """Per step index ``t``: how many episodes reached it, and in how many each skill fired."""

    label: str
    reached: np.ndarray
    fired: dict[str, np.ndarray]
    episodes_with_logs: int

    def fraction(self, skill: str) -> np.ndarray:
        """Fraction of the steps at index ``t`` in which ``skill`` fired."""
        return self.fired[skill] / np.maximum(self.reached, 1)


def skill_timeline(config: Configuration) -> SkillTimeline:
    """Count skill firings by step index from the step logs (episodes without one are skipped)."""
    reached: list[int] = []
    fired: dict[str, list[int]] = {}
    with_logs = 0
    for line in config.lines:
        path = config.steps_file(str(line["id"]))
        if not path.is_file():
            continue
        with_logs += 1
        for record in read_jsonl(path):
            t = int(record["step"])
            while len(reached) <= t:
                reached.append(0)
            reached[t] += 1
            for name in {str(tr["skill"]) for tr in record.get("trace") or [] if tr.get("fired")}:
                counts = fired.setdefault(name, [])
                counts.extend([0] * (t + 1 - len(counts)))
                counts[t] += 1
    n = len(reached)
    return SkillTimeline(
        config.label,
        np.array(reached, dtype=np.int64),
        {k: np.array(v + [0] * (n - len(v)), dtype=np.int64) for k, v in sorted(fired.items())},
        with_logs,
    )


def skill_table(configs: Sequence[Configuration], timelines: Sequence[SkillTimeline]) -> Table:
    """Activations per skill: total, per episode and share of all steps, per configuration."""
    skills = sorted({k for c in configs for k in c.summary["skill_activations"]})
    rows = []
    for name in skills:
        row = [name]
        for c, tl in zip(configs, timelines):
            total = c.summary["skill_activations"].get(name, 0)
            steps = int(tl.reached.sum())
            share = (
                f", {100.0 * int(tl.fired[name].sum()) / steps:.0f}% of steps"
                if (steps and name in tl.fired)
                else ""
            )
            per_ep = c.summary["skill_activations_per_episode"].get(name, 0.0)
            row.append(f"{total} ({per_ep:.1f}/ep{share})" if total else "-")
        rows.append(row)
    rows.append(["skill failures", *(str(c.summary["skill_failures"]) for c in configs)])
    return Table(
        ["skill", *(c.label for c in configs)],
        rows,
        "activations: total (per episode, share of logged steps in which it fired)",
    )
