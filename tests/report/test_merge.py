"""Merging run folders: shards and resumed runs of one configuration; side by side otherwise."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from skillnav_core.eval.summary import summarize
from skillnav_core.report import ReportError, config_differences, group_runs, load_run
from skillnav_core.report.merge import comparable_config, expand_run_dirs, flatten


def _no_config(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k != "config"}


def test_merged_shards_equal_the_unsharded_summary(run_factory, lines_factory, config_factory):
    lines = lines_factory(20, seed=3)
    whole = run_factory("whole", lines)
    shards = [
        run_factory(
            f"shard{i}",
            lines[i::3],
            run=config_factory(**{"eval.shard": i, "eval.num_shards": 3, "eval.workers": 2}),
        )
        for i in range(3)
    ]
    [merged] = group_runs([load_run(p) for p in shards])
    [single] = group_runs([load_run(whole)])
    assert len(merged.runs) == 3
    assert merged.warnings == []
    assert _no_config(merged.summary) == _no_config(single.summary)
    assert _no_config(merged.summary) == _no_config(summarize(lines, {}))
    on_disk = json.loads((whole / "summary.json").read_text())
    assert _no_config(merged.summary) == _no_config(on_disk)


def test_identical_duplicates_are_deduplicated_ignoring_timing(run_factory, lines_factory):
    lines = lines_factory(10, seed=1)
    first = run_factory("first", lines[:6])
    again = [dict(ln, timing={"wall_s": 99.0, "pid": 1}) for ln in lines[3:]]
    resumed = run_factory("resumed", again, run=None)
    [config] = group_runs([load_run(first), load_run(resumed)])
    assert [ln["id"] for ln in config.lines] == sorted(ln["id"] for ln in lines)
    assert config.summary["episodes"] == 10
    # The step log comes from the folder that held the episode first.
    assert config.origin[lines[4]["id"]].path == first


def test_conflicting_duplicates_are_an_error(run_factory, lines_factory):
    lines = lines_factory(6, seed=2)
    a = run_factory("a", lines)
    changed = [dict(ln) for ln in lines]
    changed[2]["spl"], changed[2]["steps"] = 0.123, 99
    b = run_factory("b", changed)
    with pytest.raises(ReportError) as err:
        group_runs([load_run(a), load_run(b)])
    message = str(err.value)
    assert lines[2]["id"] in message and "spl" in message and "steps" in message
    assert str(a) in message and str(b) in message


def test_different_configurations_stay_apart_and_the_keys_are_named(
    run_factory, lines_factory, config_factory
):
    lines = lines_factory(8)
    base = run_factory("base", lines)
    other = run_factory(
        "other", lines_factory(8, seed=5), run=config_factory(skills="none", **{"agent.k": 8})
    )
    configs = group_runs([load_run(base), load_run(other)])
    assert [len(c.lines) for c in configs] == [8, 8]
    diffs = dict(config_differences([c.comparable for c in configs]))
    assert diffs == {"agent.k": [6, 8], "skills": ["all", "none"]}
    assert configs[0].label == "k=6 skills=all"
    assert configs[1].label == "k=8 skills=none"
    # Each summary is of its own lines only: nothing is averaged across configurations.
    assert configs[1].summary == summarize(configs[1].lines, configs[1].runs[0].config)


def test_execution_keys_and_hydra_are_ignored(config_factory):
    a = {"run": config_factory(**{"hydra.run.dir": "/x"}), "episodes_hash": "h"}
    b = {
        "run": config_factory(
            **{
                "eval.resume": True,
                "eval.progress": False,
                "eval.step_logs": False,
                "eval.executor": "process",
                "eval.concurrency": 4,
                "hydra.run.dir": "/y",
            }
        ),
        "episodes_hash": "h",
    }
    assert comparable_config(a) == comparable_config(b)
    c = {"run": config_factory(**{"benchmark.max_steps": 9}), "episodes_hash": "h"}
    assert dict(config_differences([comparable_config(a), comparable_config(c)])) == {
        "benchmark.max_steps": [8, 9]
    }


def test_a_different_episode_list_is_a_different_configuration(run_factory, lines_factory):
    a = run_factory("a", lines_factory(4))
    b = run_factory("b", lines_factory(4), provenance={"episodes_hash": "other"})
    configs = group_runs([load_run(a), load_run(b)])
    assert len(configs) == 2
    assert "episodes_hash" in dict(config_differences([c.comparable for c in configs]))


def test_provenance_differences_warn_but_do_not_split(run_factory, lines_factory):
    lines = lines_factory(6)
    a = run_factory("a", lines[:3])
    newer = {
        "versions": {"skillnav": "0.2.0", "numpy": "2.0"},
        "git_commit": "def456",
        "plugins": [],
        "episodes_hash": "h0",
    }
    b = run_factory("b", lines[3:], provenance=newer)
    [config] = group_runs([load_run(a), load_run(b)])
    joined = "\n".join(config.warnings)
    assert "git_commit differ" in joined and "abc123 vs def456" in joined
    assert "skillnav 0.1.0 vs 0.2.0" in joined
    assert "plugins differ" in joined


def test_a_missing_shard_is_reported(run_factory, lines_factory, config_factory):
    lines = lines_factory(9)
    a = run_factory("s0", lines[0::3], run=config_factory(**{"eval.num_shards": 3}))
    b = run_factory(
        "s2", lines[2::3], run=config_factory(**{"eval.num_shards": 3, "eval.shard": 2})
    )
    [config] = group_runs([load_run(a), load_run(b)])
    assert any("missing [1]" in w for w in config.warnings)


def test_multirun_folders_are_expanded(run_factory, lines_factory, tmp_path: Path):
    for k in (0, 1, 10, 2):
        run_factory(f"multi/{k}", lines_factory(2))
    found = expand_run_dirs([tmp_path / "multi"])
    assert [p.name for p in found] == ["0", "1", "2", "10"]
    with pytest.raises(ReportError, match="not a run folder"):
        expand_run_dirs([tmp_path])


def test_a_folder_without_summary_uses_the_hydra_config(run_factory, lines_factory):
    import yaml

    run = run_factory("interrupted", lines_factory(3))
    (run / "summary.json").unlink()
    (run / ".hydra").mkdir()
    (run / ".hydra" / "config.yaml").write_text(yaml.safe_dump({"skills": "none"}))
    folder = load_run(run)
    assert folder.run_config == {"skills": "none"}
    assert any("interrupted" in w for w in folder.warnings)


def test_flatten_keeps_lists_whole():
    assert flatten({"a": {"b": [1, 2], "c": {}}, "d": 1}) == {"a.b": [1, 2], "a.c": {}, "d": 1}
