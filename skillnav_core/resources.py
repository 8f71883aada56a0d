"""Where the shipped Hydra configs live, from a checkout and from a wheel.

A wheel carries the top-level ``configs/`` folder inside the package as
``skillnav_core/configs`` (see ``pyproject.toml``); an editable install or a
plain checkout uses the folder at the top of the repository.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["config_dir"]


def config_dir() -> Path:
    """Absolute path of the folder holding ``eval.yaml`` and the config groups."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "configs", here.parent / "configs"):
        if (candidate / "eval.yaml").is_file():
            return candidate
    raise FileNotFoundError(
        f"SkillNav's configs were not found next to {here} (looked for configs/eval.yaml in the "
        "package and in the checkout). Reinstall the package: pip install skillnav"
    )
