"""``report.md`` + ``report.html`` (+ PNGs) from run folders: what ``skillnav report`` does.

The steps: read the folders, group them by configuration and merge each
group (:mod:`.merge`), compute tables and bootstrap intervals
(:mod:`.tables`), draw the charts (:mod:`.plots`) and, if asked, episode
pictures (:mod:`.episode_viz`), then render the one document twice. The
output is deterministic: no timestamps, seeded bootstrap, PNGs without
dates, so a report made twice from the same folders is byte-identical.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from skillnav_core.report.bootstrap import DEFAULT_RESAMPLES
from skillnav_core.report.document import (
    Block,
    BulletList,
    Document,
    Figure,
    Gallery,
    Paragraph,
    Section,
    Table,
    to_markdown,
)
from skillnav_core.report.html import to_html
from skillnav_core.report.merge import (
    Configuration,
    ReportError,
    expand_run_dirs,
    group_runs,
    load_run,
    read_jsonl,
)
from skillnav_core.report.tables import (
    OUTCOME_NAMES,
    category_table,
    compare,
    comparison_table,
    configurations_table,
    differences_table,
    failure_table,
    skill_table,
    skill_timeline,
    summary_table,
)

__all__ = ["EpisodeSelection", "ReportResult", "build_report"]

EpisodeSelection = Literal["failures", "all", "none"]
MD_FILE, HTML_FILE, EPISODES_DIR = "report.md", "report.html", "episodes"
_EPISODE_ROWS = 40  # episodes listed per configuration in the episodes section


@dataclass
class ReportResult:
    """What :func:`build_report` wrote, and the warnings it raised."""

    markdown: Path
    html: Path
    figures: list[Path] = field(default_factory=list)
    pictures: list[Path] = field(default_factory=list)
    configurations: list[Configuration] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def _wanted(config: Configuration, selection: EpisodeSelection) -> list[dict[str, Any]]:
    if selection == "none":
        return []
    if selection == "all":
        return list(config.lines)
    return [ln for ln in config.lines if ln.get("outcome") != "success"]


def _pictures(
    configs: Sequence[Configuration],
    out_dir: Path,
    selection: EpisodeSelection,
    limit: int,
    generators: Mapping[str, Callable[[int], Any]] | None,
    warnings: list[str],
) -> dict[tuple[int, str], Path]:
    """Draw the selected episodes (at most ``limit`` per configuration); scene by scene."""
    from skillnav_core.report.episode_viz import episode_picture, load_ground_truth

    out: dict[tuple[int, str], Path] = {}
    scenes: dict[tuple[str, int], Any] = {}
    for ci, config in enumerate(configs):
        wanted = _wanted(config, selection)
        if len(wanted) > limit:
            warnings.append(
                f"{config.label}: drawing {limit} of {len(wanted)} selected episodes "
                "(raise --max-pictures for more)"
            )
            wanted = wanted[:limit]
        folder = out_dir / EPISODES_DIR
        if len(configs) > 1:  # the same episode id can be in every configuration
            folder = folder / f"{ci + 1}-{config.slug}"
        for line in sorted(wanted, key=lambda ln: (str(ln["scene"]), int(ln["scene_seed"]))):
            key = (str(line["scene"]), int(line["scene_seed"]))
            if key not in scenes:
                if len(scenes) >= 4:  # a GroundTruth holds several grids: keep only a few
                    scenes.pop(next(iter(scenes)))
                scenes[key] = load_ground_truth(*key, generators)
            steps = config.steps_file(str(line["id"]))
            records = read_jsonl(steps) if steps.is_file() else []
            path = folder / f"{line['id']}.png"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(episode_picture(line, records, scenes[key]))
            out[(ci, str(line["id"]))] = path
    return out


def _episode_blocks(
    config: Configuration,
    ci: int,
    pictures: Mapping[tuple[int, str], Path],
    out_dir: Path,
    embed: int,
) -> list[Block]:
    failing = [ln for ln in config.lines if ln.get("outcome") != "success"]
    rows = []
    for line in failing[:_EPISODE_ROWS]:
        eid = str(line["id"])
        pic = pictures.get((ci, eid))
        name = f"[{eid}]({pic.relative_to(out_dir).as_posix()})" if pic else eid
        rows.append(
            [
                name,
                str(line.get("category")),
                OUTCOME_NAMES.get(str(line.get("outcome")), str(line.get("outcome"))),
                str(line.get("steps", "-")),
                str(line.get("geodesic_start", "-")),
                str(line.get("geodesic_end", "-")),
                str(line.get("stuck_events", "-")),
                str(line.get("loop_events", "-")),
                str(line.get("error") or "")[:60],
            ]
        )
    blocks: list[Block] = [
        Paragraph(f"**{config.label}**: {len(failing)} of {len(config.lines)} episodes failed."),
    ]
    if rows:
        blocks.append(
            Table(
                [
                    "episode",
                    "target",
                    "outcome",
                    "steps",
                    "geodesic start m",
                    "geodesic end m",
                    "stuck",
                    "loops",
                    "error",
                ],
                rows,
                f"first {min(len(failing), _EPISODE_ROWS)} failing episodes, by id",
            )
        )
    items = [
        (f"{config.label}: {eid}", path.relative_to(out_dir).as_posix(), path.read_bytes())
        for (c, eid), path in sorted(pictures.items())
        if c == ci
    ]
    if items:
        blocks.append(Gallery(items, embed))
    return blocks


def build_report(
    run_dirs: Iterable[str | Path],
    out_dir: str | Path,
    *,
    episodes: EpisodeSelection = "failures",
    resamples: int = DEFAULT_RESAMPLES,
    seed: int = 0,
    plots: bool = True,
    max_pictures: int = 50,
    embed_pictures: int = 12,
    title: str | None = None,
    generators: Mapping[str, Callable[[int], Any]] | None = None,
) -> ReportResult:
    """Write ``report.md``, ``report.html``, the charts and episode pictures into ``out_dir``.

    Folders of the same configuration are merged (see
    :func:`~skillnav_core.report.merge.group_runs`); different configurations
    are compared, the first one given being the baseline.
    """
    out = Path(out_dir)
    runs = [load_run(p) for p in expand_run_dirs(run_dirs)]
    configs = group_runs(runs)
    warnings = [w for c in configs for w in c.warnings]
    if any(not c.lines for c in configs):
        empty = [c.label for c in configs if not c.lines]
        raise ReportError(f"no finished episodes in configuration(s): {', '.join(empty)}")
    out.mkdir(parents=True, exist_ok=True)
    comparisons = compare(configs, resamples=resamples, seed=seed)
    timelines = [skill_timeline(c) for c in configs]

    figures: list[Figure] = []
    if plots:
        from skillnav_core.report.plots import activation_chart, failure_chart, sr_spl_chart

        figures = [
            Figure(
                "report-sr-spl.png",
                sr_spl_chart(comparisons),
                "SR and SPL per configuration; error bars are 95% bootstrap intervals",
            ),
            Figure(
                "report-outcomes.png", failure_chart(configs), "Outcome shares per configuration"
            ),
            Figure(
                "report-skills.png",
                activation_chart(timelines),
                "Share of the steps at step index t in which each skill fired",
            ),
        ]
        for fig in figures:
            (out / fig.filename).write_bytes(fig.png)
    by_name = {f.filename: f for f in figures}

    pictures = _pictures(configs, out, episodes, max_pictures, generators, warnings)

    n_eps = sum(len(c.lines) for c in configs)
    intro: list[Block] = [
        Paragraph(
            f"{len(runs)} run folder(s), {len(configs)} configuration(s), {n_eps} episodes. "
            "Folders with the same configuration are merged and their summary recomputed; "
            "different configurations are shown side by side, never pooled. "
            f"The first configuration (**{configs[0].label}**) is the baseline."
        )
    ]
    if warnings:
        intro += [Paragraph("**Warnings**"), BulletList(warnings)]
    sections = [Section("Configurations", [configurations_table(configs)])]
    if len(configs) > 1:
        diff = differences_table(configs)
        sections.append(
            Section(
                "Configuration differences",
                [
                    Paragraph(
                        "Config keys (dotted paths) whose values differ between the "
                        "configurations; execution-only keys (`eval.shard`, `eval.workers`, "
                        "...) and `hydra.*` are ignored."
                    ),
                    diff,
                ],
            )
        )
    sections.append(Section("Summary", [summary_table(configs)]))
    cmp_blocks: list[Block] = [comparison_table(comparisons, resamples, seed)]
    if "report-sr-spl.png" in by_name:
        cmp_blocks.append(by_name["report-sr-spl.png"])
    sections.append(Section("Comparison with 95% confidence intervals", cmp_blocks))
    sections.append(Section("Per category", [category_table(configs)]))
    fail_blocks: list[Block] = [failure_table(configs)]
    if "report-outcomes.png" in by_name:
        fail_blocks.append(by_name["report-outcomes.png"])
    sections.append(Section("Failure modes", fail_blocks))
    skill_blocks: list[Block] = [skill_table(configs, timelines)]
    if "report-skills.png" in by_name:
        skill_blocks.append(by_name["report-skills.png"])
    sections.append(Section("Skill activations", skill_blocks))
    ep_blocks: list[Block] = []
    if episodes == "none":
        ep_blocks.append(Paragraph("Episode pictures were not requested (`--episodes none`)."))
    else:
        ep_blocks.append(
            Paragraph(
                "Pictures: house plan and target (ground truth), trajectory, refined direction "
                "scores (ticks), chosen headings, anchors and the refinement trace (from the "
                "step logs)."
            )
        )
    for ci, c in enumerate(configs):
        ep_blocks += _episode_blocks(c, ci, pictures, out, embed_pictures)
    sections.append(Section("Episodes", ep_blocks))

    doc = Document(title or "SkillNav evaluation report", intro, sections)
    md_path, html_path = out / MD_FILE, out / HTML_FILE
    md_path.write_text(to_markdown(doc), encoding="utf-8")
    html_path.write_text(to_html(doc), encoding="utf-8")
    return ReportResult(
        md_path,
        html_path,
        [out / f.filename for f in figures],
        sorted(pictures.values()),
        configs,
        warnings,
    )
