"""Each built-in skill module is a plugin: its hook registers its class, and nothing else."""

from __future__ import annotations

import importlib

import pytest

from skillnav_core import RefinementLayer, Tier, load_registry
from skillnav_core.testing import run_script, scripted_episode
from skillnav_skills import AbabOscillation, AntiStuck, RoomExhaustion, TargetAnchor

BUILTINS = {
    "room_exhaustion": (RoomExhaustion, Tier.SOFT),
    "target_anchor": (TargetAnchor, Tier.BOOST),
    "anti_stuck": (AntiStuck, Tier.OVERRIDE),
    "abab": (AbabOscillation, Tier.OVERRIDE),
}


@pytest.mark.parametrize("name", BUILTINS)
def test_module_hook_skillnav_register_skills_registers_its_skill(name: str) -> None:
    # the module name is the skill name: the entry point is skillnav_skills.<name>
    module = importlib.import_module(f"skillnav_skills.{name}")
    registry = load_registry(entry_points=False, extra_plugins=[(module, "skillnav", "0.1.0")])
    assert registry.names("skill") == [name]
    entry = registry.get("skill", name)
    cls, tier = BUILTINS[name]
    assert entry.obj is cls and cls.name == name and cls.tier is tier
    assert entry.distribution == "skillnav"


def test_all_four_register_together_and_resolve_by_name() -> None:
    modules = [importlib.import_module(f"skillnav_skills.{n}") for n in BUILTINS]
    registry = load_registry(
        entry_points=False, extra_plugins=[(m, "skillnav", "0.1.0") for m in modules]
    )
    assert registry.resolve_skills("all") == sorted(BUILTINS)
    skills = registry.create_skills(
        ["abab", "anti_stuck"], {"anti_stuck": {"tau_move": 0.2}, "abab": {"block_steps": 2}}
    )
    assert [type(s) for s in skills] == [AbabOscillation, AntiStuck]
    assert skills[1].params.tau_move == 0.2


def test_all_four_together_run_the_conformance_scripts() -> None:
    layer = RefinementLayer([cls() for cls, _ in BUILTINS.values()], on_skill_error="raise")
    fired: set[str] = set()
    for mode in ("walk", "stuck", "oscillate", "explored", "target"):
        for refinement in run_script(layer, scripted_episode(3, 6, 16, mode)):
            fired |= set(refinement.fired)
            assert refinement.scores.min() >= 0.0 and refinement.scores.max() <= 10.0
    assert fired == set(BUILTINS)
