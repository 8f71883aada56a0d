"""Executors give equal results, and a dying worker loses at most its in-flight episode."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

SMALL = [
    "benchmark.scene_seeds=[0,1]",
    "benchmark.episodes_per_scene=2",
    "benchmark.max_steps=6",
    "eval.progress=false",
    "eval.workers=2",
]


def run(out: Path, *args: str, env_extra: dict | None = None) -> subprocess.CompletedProcess:
    env = {**os.environ, "SKILLNAV_LOAD_PLUGINS": "", **(env_extra or {})}
    return subprocess.run(
        [sys.executable, "-m", "skillnav_core.cli", "eval", *SMALL, *args, f"hydra.run.dir={out}"],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


def lines(out: Path) -> list[dict]:
    rows = [json.loads(x) for x in (out / "episodes.jsonl").read_text().splitlines()]
    return sorted(
        ({k: v for k, v in r.items() if k != "timing"} for r in rows), key=lambda r: r["id"]
    )


@pytest.mark.parametrize("executor", ["process", "ray"])
def test_parallel_executors_equal_serial(tmp_path: Path, executor: str) -> None:
    serial = run(tmp_path / "serial", "eval.executor=serial")
    parallel = run(tmp_path / executor, f"eval.executor={executor}")
    assert serial.returncode == 0, serial.stderr
    assert parallel.returncode == 0, parallel.stderr
    assert lines(tmp_path / "serial") == lines(tmp_path / executor)
    assert len(lines(tmp_path / "serial")) == 4
    pids = {
        json.loads(x)["timing"]["pid"]
        for x in (tmp_path / executor / "episodes.jsonl").read_text().splitlines()
    }
    assert len(pids) == 2, "two scenes should run in two worker processes"


CRASHER = '''
    import os
    from pathlib import Path

    from skillnav_core import Skill, SkillParams, Tier, hookimpl


    class Crasher(Skill):
        """Kills its worker process on one episode: once, or every time."""

        name = "crasher"
        tier = Tier.SOFT

        class Params(SkillParams):
            episode: str = "houses-0001-00"
            marker: str = ""
            always: bool = False

        def reset(self, episode):
            if episode is None or episode.id != self.params.episode:
                return
            marker = Path(self.params.marker)
            if self.params.always or not marker.exists():
                marker.write_text("died")
                os._exit(13)

        def propose(self, context):
            return None


    @hookimpl
    def skillnav_register_skills(register):
        register(Crasher)
'''


def _crasher_site(root: Path) -> Path:
    site = root / "site"
    site.mkdir()
    (site / "crasher_plugin.py").write_text(textwrap.dedent(CRASHER))
    info = site / "skillnav_crasher-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: skillnav-crasher\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[skillnav]\ncrasher = crasher_plugin\n")
    return site


@pytest.mark.parametrize("executor", ["process", "ray"])
@pytest.mark.parametrize("always", [False, True])
def test_dead_worker_is_retried_once_then_recorded(
    tmp_path: Path, always: bool, executor: str
) -> None:
    site = _crasher_site(tmp_path)
    marker = tmp_path / "marker"
    env = {
        "PYTHONPATH": os.pathsep.join([str(site), os.environ.get("PYTHONPATH", "")]),
        "SKILLNAV_LOAD_PLUGINS": "skillnav-crasher",
    }
    out = tmp_path / "run"
    done = run(
        out,
        f"eval.executor={executor}",
        "skills=[crasher]",
        f"skill_params.crasher.marker={marker}",
        f"skill_params.crasher.always={always}",
        env_extra=env,
    )
    assert done.returncode == 0, done.stderr
    rows = {r["id"]: r for r in lines(out)}
    assert len(rows) == 4, "no episode may be lost"
    crashed = rows["houses-0001-00"]
    if always:
        assert crashed["outcome"] == "error" and "died twice" in crashed["error"]
    else:
        assert crashed["outcome"] != "error"
    others = [r for i, r in rows.items() if i != "houses-0001-00"]
    assert all(r["outcome"] != "error" for r in others)


def test_concurrent_episodes_equal_one_at_a_time(tmp_path: Path) -> None:
    """eval.concurrency keeps several episodes of a scene in flight; results do not change."""
    one = run(tmp_path / "one", "eval.executor=serial", "eval.concurrency=1")
    many = run(tmp_path / "many", "eval.executor=serial", "eval.concurrency=2")
    assert one.returncode == 0, one.stderr
    assert many.returncode == 0, many.stderr
    assert lines(tmp_path / "one") == lines(tmp_path / "many")
