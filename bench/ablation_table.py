"""Print the skill-ablation table of ``docs/results.md`` from finished run folders.

Usage::

    python bench/ablation_table.py BASELINE_DIR NAME=DIR [NAME=DIR ...]

Each row gives SR, SPL, FP and MS (percent), stuck events, stuck steps and
loop events per episode (all counted by the evaluator from the true
trajectory), and the paired 95 % bootstrap interval of the SR and SPL
difference against the baseline (episodes resampled together, 2000 draws,
seed 0).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from skillnav_core.eval.evaluator import STUCK_DISPLACEMENT, STUCK_WINDOW
from skillnav_core.report.bootstrap import episode_values, paired_difference


def _lines(run: Path) -> list[dict[str, Any]]:
    return [json.loads(x) for x in (run / "episodes.jsonl").read_text().splitlines() if x]


def _stuck_steps(run: Path, episode_id: str) -> int:
    """Steps whose 2-step window moved under 0.1 m, from the poses at each logged step start."""
    records = [
        json.loads(x) for x in (run / "steps" / f"{episode_id}.jsonl").read_text().splitlines()
    ]
    points = [tuple(r["pose"][:2]) for r in records]
    count = 0
    for t in range(STUCK_WINDOW, len(points)):
        (x0, y0), (x1, y1) = points[t - STUCK_WINDOW], points[t]
        count += int(((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5 < STUCK_DISPLACEMENT)
    return count


def row(name: str, run: Path, baseline: list[dict[str, Any]] | None) -> str:
    """One Markdown table row."""
    summary = json.loads((run / "summary.json").read_text())
    lines = _lines(run)
    stuck_steps = sum(_stuck_steps(run, e["id"]) for e in lines) / len(lines)
    cells = [
        name,
        f"{summary['sr']:.1f}",
        f"{summary['spl']:.1f}",
        f"{summary['fp_rate']:.1f}",
        f"{summary['ms_rate']:.1f}",
        f"{summary['stuck_events_per_episode']:.2f}",
        f"{stuck_steps:.2f}",
        f"{summary['loop_events_per_episode']:.2f}",
    ]
    if baseline is None:
        cells += ["—", "—"]
    else:
        for metric in ("sr", "spl"):
            diff = paired_difference(
                episode_values(baseline, metric), episode_values(lines, metric)
            )
            cells.append(diff.format(1, signed=True))
    return "| " + " | ".join(cells) + " |"


def main(argv: list[str]) -> None:
    if len(argv) < 2:
        raise SystemExit(__doc__)
    base = Path(argv[0])
    base_lines = _lines(base)
    print(
        "| skills | SR | SPL | FP | MS | stuck ev/ep | stuck steps/ep | loop ev/ep "
        "| ΔSR [95 % CI] | ΔSPL [95 % CI] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    print(row("none", base, None))
    for spec in argv[1:]:
        name, _, path = spec.partition("=")
        print(row(name, Path(path), base_lines))


if __name__ == "__main__":
    main(sys.argv[1:])
