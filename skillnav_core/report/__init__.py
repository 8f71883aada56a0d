"""Human reports of evaluation runs: merge run folders, compare configurations, draw pictures.

Public API:

* :func:`build_report` (what ``skillnav report`` calls): ``report.md``,
  a self-contained ``report.html``, charts and episode pictures;
* :func:`load_run`, :func:`group_runs`, :func:`merge_lines`,
  :func:`config_differences`: run folders into merged configurations;
* :func:`bootstrap_mean`, :func:`paired_difference`: seeded intervals;
* :func:`render_episode`: a top-down picture of one episode.

Layering: this package reads run folders and imports ``skillnav_core.eval``
(summaries), ``skillnav_core.sim`` (to draw the scene) and
``skillnav_core.state``; never the agent or the VLM layer. matplotlib is
imported only when a chart or picture is drawn.
"""

from skillnav_core.report.bootstrap import Interval, bootstrap_mean, paired_difference
from skillnav_core.report.build import ReportResult, build_report
from skillnav_core.report.episode_viz import render_episode
from skillnav_core.report.merge import (
    Configuration,
    ReportError,
    RunFolder,
    config_differences,
    group_runs,
    load_run,
    merge_lines,
)

__all__ = [
    "Configuration",
    "Interval",
    "ReportError",
    "ReportResult",
    "RunFolder",
    "bootstrap_mean",
    "build_report",
    "config_differences",
    "group_runs",
    "load_run",
    "merge_lines",
    "paired_difference",
    "render_episode",
]
