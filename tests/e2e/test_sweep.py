"""A Hydra multirun with the joblib launcher, reported side by side."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow


def test_joblib_sweep_runs_each_job_and_reports_them_side_by_side(tmp_path: Path) -> None:
    env = {**os.environ, "SKILLNAV_LOAD_PLUGINS": ""}
    sweep = tmp_path / "sweep"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "skillnav_core.cli",
            "eval",
            "-m",
            "hydra/launcher=joblib",
            "hydra.launcher.n_jobs=2",
            "skills=none,all",
            "benchmark.scene_seeds=[0]",
            "benchmark.episodes_per_scene=1",
            "benchmark.max_steps=3",
            "eval.progress=false",
            f"hydra.sweep.dir={sweep}",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    runs = sorted(p for p in sweep.iterdir() if p.is_dir())
    assert [p.name for p in runs] == ["0", "1"]
    skills = [json.loads((p / "summary.json").read_text())["config"]["run"]["skills"] for p in runs]
    assert skills == ["none", "all"]
    report = subprocess.run(
        [
            sys.executable,
            "-m",
            "skillnav_core.cli",
            "report",
            str(sweep),
            "--out",
            str(tmp_path / "report"),
            "--no-plots",
            "--episodes",
            "none",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert report.returncode == 0, report.stderr
    text = (tmp_path / "report" / "report.md").read_text()
    assert "skills=none" in text and "skills=all" in text
