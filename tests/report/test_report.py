"""`skillnav report`: report.md and a self-contained report.html with the expected sections."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from skillnav_core.cli import main
from skillnav_core.report import build_report

SECTIONS = (
    "Configurations",
    "Configuration differences",
    "Summary",
    "Comparison with 95% confidence intervals",
    "Per category",
    "Failure modes",
    "Skill activations",
    "Episodes",
)
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def two_configs(run_factory, lines_factory, config_factory) -> list[Path]:
    lines = lines_factory(12, seed=4, success_p=0.6)
    base = [
        run_factory("all0", lines[0::2], run=config_factory(**{"eval.num_shards": 2})),
        run_factory(
            "all1", lines[1::2], run=config_factory(**{"eval.num_shards": 2, "eval.shard": 1})
        ),
    ]
    # The same episode ids with skills off: every other success becomes a failure.
    worse = [dict(ln) for ln in lines]
    for ln in worse[::2]:
        if ln["outcome"] == "success":
            ln.update(outcome="max_steps", success=False, spl=0.0, stopped=False)
    return [*base, run_factory("none", worse, run=config_factory(skills="none"), seed=1)]


def test_report_sections_tables_and_figures(two_configs, tmp_path: Path):
    out = tmp_path / "report"
    result = build_report(two_configs, out, episodes="none", resamples=300)
    md = result.markdown.read_text()
    for title in SECTIONS:
        assert f"\n## {title}\n" in md
    assert [c.label for c in result.configurations] == ["skills=all", "skills=none"]
    assert "| `skills` | `all` | `none` |" in md
    assert "ΔSR vs skills=all" in md and "(baseline)" in md
    assert "| **all** |" in md  # per-category total row
    assert re.search(r"\| skills=all \| 12 \| [\d.]+ \[[\d.]+, [\d.]+\]", md)
    assert "false positive" in md and "stuck/ep" in md
    for name in ("report-sr-spl.png", "report-outcomes.png", "report-skills.png"):
        assert (out / name).read_bytes().startswith(PNG)
        assert f"]({name})" in md


def test_html_is_self_contained(two_configs, tmp_path: Path):
    result = build_report(
        two_configs, tmp_path / "r", episodes="failures", max_pictures=2, resamples=200
    )
    page = result.html.read_text()
    assert page.startswith("<!DOCTYPE html>")
    assert "http://" not in page and "https://" not in page
    assert "<script" not in page and "<link" not in page and "@import" not in page
    sources = re.findall(r'src="([^"]*)"', page)
    assert len(sources) >= 3 + 2
    assert all(s.startswith("data:image/png;base64,") for s in sources)
    for title in SECTIONS:
        assert f">{title}</h2>" in page


def test_failure_pictures_are_written_and_linked(two_configs, tmp_path: Path):
    out = tmp_path / "r"
    result = build_report(
        two_configs, out, episodes="failures", max_pictures=2, resamples=100, plots=False
    )
    assert len(result.pictures) == 4  # two per configuration (capped)
    assert any("drawing 2 of" in w for w in result.warnings)
    failing = {ln["id"] for c in result.configurations for ln in c.lines if not ln["success"]}
    md = result.markdown.read_text()
    for pic in result.pictures:
        assert pic.parent.parent == out / "episodes"
        assert pic.stem in failing
        assert pic.read_bytes().startswith(PNG)
        assert f"]({pic.relative_to(out).as_posix()})" in md


def test_a_report_is_reproducible(two_configs, tmp_path: Path):
    a = build_report(two_configs, tmp_path / "a", episodes="none", resamples=200)
    b = build_report(two_configs, tmp_path / "b", episodes="none", resamples=200)
    assert a.markdown.read_text() == b.markdown.read_text()
    assert a.html.read_text() == b.html.read_text()


def test_cli_writes_the_report(two_configs, tmp_path: Path, capsys):
    out = tmp_path / "cli"
    args = ["report", *map(str, two_configs), "--out", str(out), "--episodes", "none"]
    assert main([*args, "--resamples", "100", "--no-plots"]) == 0
    printed = capsys.readouterr().out
    assert "skills=all (12 episodes), skills=none (12 episodes)" in printed
    assert (out / "report.md").is_file() and (out / "report.html").is_file()
    assert not (out / "report-sr-spl.png").exists()


def test_cli_reports_conflicts_as_user_errors(run_factory, lines_factory, tmp_path, capsys):
    lines = lines_factory(4)
    a = run_factory("a", lines)
    b = run_factory("b", [dict(ln, steps=77) for ln in lines])
    assert main(["report", str(a), str(b), "--out", str(tmp_path / "x")]) == 2
    assert "conflicting results" in capsys.readouterr().err
    assert main(["report", str(tmp_path / "missing")]) == 2


def test_single_configuration_defaults_to_a_folder_inside_the_run(run_factory, lines_factory):
    run = run_factory("solo", lines_factory(5))
    assert main(["report", str(run), "--episodes", "none", "--no-plots"]) == 0
    md = (run / "report" / "report.md").read_text()
    assert "Configuration differences" not in md  # one configuration: nothing to compare
    assert "| houses | 5 |" in md


@pytest.mark.slow
def test_real_run_report(tmp_path: Path):
    """A tiny real evaluation, then its report with a picture of every episode."""
    run = tmp_path / "run"
    cmd = [
        sys.executable,
        "-m",
        "skillnav_core.cli",
        "eval",
        "benchmark.scene_seeds=[0]",
        "benchmark.episodes_per_scene=1",
        "benchmark.max_steps=4",
        "eval.progress=false",
        f"hydra.run.dir={run}",
    ]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    assert main(["report", str(run), "--episodes", "all", "--resamples", "100"]) == 0
    pics = list((run / "report" / "episodes").glob("*.png"))
    assert len(pics) == 1 and pics[0].read_bytes().startswith(PNG)
