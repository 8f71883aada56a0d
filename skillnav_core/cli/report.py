"""``skillnav report DIR... [--out OUTDIR]``: a Markdown + HTML report of evaluation runs.

Folders of the same configuration (shards, resumed runs) are merged into one
result; folders of different configurations are compared side by side, the
first one named being the baseline. A folder without ``episodes.jsonl``
(e.g. a Hydra multirun folder) is searched one level down.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

__all__ = ["add_parser", "run"]


def add_parser(sub: Any) -> None:
    """Add the ``report`` sub-command."""
    p = sub.add_parser(
        "report",
        help="write report.md and report.html for evaluation run folders",
        description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
    )
    p.add_argument("dirs", nargs="+", metavar="DIR", help="run folders (hydra.run.dir of eval)")
    p.add_argument(
        "--out",
        metavar="OUTDIR",
        help="output folder (default: DIR/report for one folder, ./report otherwise)",
    )
    p.add_argument(
        "--episodes",
        choices=("failures", "all", "none"),
        default="failures",
        help="which episodes get a picture in OUTDIR/episodes/ (default: failures)",
    )
    p.add_argument(
        "--max-pictures",
        type=int,
        default=50,
        metavar="N",
        help="at most N episode pictures per configuration (default: 50)",
    )
    p.add_argument(
        "--embed-pictures",
        type=int,
        default=12,
        metavar="N",
        help="embed the first N pictures per configuration in report.html, link the rest",
    )
    p.add_argument("--resamples", type=int, default=2000, help="bootstrap resamples (2000)")
    p.add_argument("--seed", type=int, default=0, help="bootstrap seed (0)")
    p.add_argument("--no-plots", action="store_true", help="tables only, no charts")
    p.add_argument("--title", help="report title")
    p.set_defaults(handler=run)


def run(ns: argparse.Namespace) -> int:
    """Build the report and print where it went."""
    from skillnav_core.report.build import build_report

    out = (
        Path(ns.out)
        if ns.out
        else (Path(ns.dirs[0]) / "report" if len(ns.dirs) == 1 else Path("report"))
    )
    result = build_report(
        ns.dirs,
        out,
        episodes=ns.episodes,
        resamples=ns.resamples,
        seed=ns.seed,
        plots=not ns.no_plots,
        max_pictures=ns.max_pictures,
        embed_pictures=ns.embed_pictures,
        title=ns.title,
    )
    for warning in result.warnings:
        print(f"skillnav report: warning: {warning}", file=sys.stderr)
    labels = ", ".join(f"{c.label} ({len(c.lines)} episodes)" for c in result.configurations)
    print(f"configurations: {labels}")
    print(f"wrote {result.markdown}")
    print(f"wrote {result.html}")
    if result.pictures:
        print(f"wrote {len(result.pictures)} episode pictures under {out / 'episodes'}")
    return 0
