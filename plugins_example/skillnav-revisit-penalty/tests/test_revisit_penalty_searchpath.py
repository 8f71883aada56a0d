"""The Hydra search-path plugin makes the package's own configs selectable."""

from __future__ import annotations

from hydra import compose, initialize, initialize_config_dir
from hydra.core.plugins import Plugins
from hydra.plugins.search_path_plugin import SearchPathPlugin

from hydra_plugins.skillnav_revisit_penalty_searchpath import (
    CONFIGS,
    RevisitPenaltySearchPathPlugin,
)

EXPECTED_SKILLS = ["revisit_penalty", "anti_stuck", "abab"]


def test_hydra_discovers_the_plugin() -> None:
    # Hydra imports the module itself, so compare by name rather than identity
    found = {(c.__module__, c.__qualname__) for c in Plugins.instance().discover(SearchPathPlugin)}
    ours = RevisitPenaltySearchPathPlugin
    assert (ours.__module__, ours.__qualname__) in found


def test_plugin_appends_the_package_configs() -> None:
    from hydra._internal.config_search_path_impl import ConfigSearchPathImpl

    search_path = ConfigSearchPathImpl()
    search_path.append("hydra", "pkg://hydra.conf")
    RevisitPenaltySearchPathPlugin().manipulate_search_path(search_path)
    last = search_path.get_path()[-1]
    assert (last.provider, last.path) == ("skillnav-revisit-penalty", CONFIGS)


def test_experiment_composes_without_any_project_config() -> None:
    with initialize(version_base=None, config_path=None):
        cfg = compose(overrides=["+experiment=revisit_penalty"])
    assert list(cfg.skills) == EXPECTED_SKILLS
    assert cfg.skill_params.revisit_penalty.strength == 0.5


def test_experiment_composes_over_skillnav_eval_config() -> None:
    from skillnav_core.resources import config_dir

    with initialize_config_dir(version_base=None, config_dir=str(config_dir())):
        cfg = compose("eval", overrides=["experiment=revisit_penalty"])
    assert list(cfg.skills) == EXPECTED_SKILLS
    assert cfg.skill_params.revisit_penalty.strength == 0.5
