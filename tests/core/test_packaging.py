"""The wheel carries the configs, and an installed copy finds them."""

from __future__ import annotations

import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_configs_found_from_the_checkout() -> None:
    from skillnav_core.resources import config_dir

    assert (config_dir() / "eval.yaml").is_file()


@pytest.mark.slow
def test_wheel_in_a_fresh_venv_finds_its_configs(tmp_path: Path) -> None:
    wheels = tmp_path / "wheels"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(wheels),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    (wheel,) = wheels.glob("skillnav-*.whl")
    env_dir = tmp_path / "venv"
    venv.create(env_dir, system_site_packages=True, with_pip=True)
    python = env_dir / "bin" / "python"
    subprocess.run(
        [python, "-m", "pip", "install", "--no-deps", "-q", str(wheel)],
        check=True,
        capture_output=True,
        timeout=300,
    )
    probe = (
        "import skillnav_core, skillnav_core.resources as r;"
        "print(skillnav_core.__file__); print(r.config_dir())"
    )
    out = subprocess.run(
        [python, "-c", probe], check=True, capture_output=True, text=True, cwd=tmp_path, timeout=120
    ).stdout.split()
    module_file, configs = Path(out[0]), Path(out[1])
    assert env_dir in module_file.parents, "the venv must import the wheel, not the checkout"
    assert env_dir in configs.parents and (configs / "eval.yaml").is_file()
    for group in ("agent", "eval", "experiment", "vlm", "benchmark"):
        assert (configs / group).is_dir(), group
