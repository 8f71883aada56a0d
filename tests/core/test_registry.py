"""The pluggy registry: entry points, provenance, allowlist, duplicates, bad plugins."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import pytest

from skillnav_core import (
    DuplicateNameError,
    PluginError,
    Skill,
    Tier,
    UnknownNameError,
    hookimpl,
    load_registry,
)
from skillnav_core.errors import ConfigError
from skillnav_core.skill import SkillParams


def fake_distribution(root: Path, dist: str, version: str, module: str, body: str) -> None:
    """Write an importable module plus a ``.dist-info`` with a ``skillnav`` entry point."""
    (root / f"{module}.py").write_text(textwrap.dedent(body))
    info = root / f"{dist.replace('-', '_')}-{version}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: {version}\n")
    (info / "entry_points.txt").write_text(f"[skillnav]\n{module} = {module}\n")


SKILL_MODULE = """
    from skillnav_core import HardOverride, Skill, SkillParams, Tier, hookimpl

    class {cls}(Skill):
        name = "{name}"
        tier = Tier.OVERRIDE

        class Params(SkillParams):
            value: float = 0.0

        def propose(self, context):
            return HardOverride({{0: self.params.value}})

    @hookimpl
    def skillnav_register_skills(register):
        register({cls})

    @hookimpl
    def skillnav_register_scenes(register):
        register("{name}_scene", lambda seed: seed)
"""


@pytest.fixture
def site(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


def test_third_party_plugin_is_loaded_with_its_distribution(site) -> None:
    fake_distribution(
        site, "skillnav-fake", "1.2.3", "fake_plugin", SKILL_MODULE.format(cls="Fake", name="fake")
    )
    reg = load_registry(env={})
    entry = reg.get("skill", "fake")
    assert (entry.distribution, entry.version) == ("skillnav-fake", "1.2.3")
    assert entry.as_dict() == {
        "name": "fake",
        "kind": "skill",
        "tier": "override",
        "distribution": "skillnav-fake",
        "version": "1.2.3",
    }
    assert reg.get("scene", "fake_scene").distribution == "skillnav-fake"
    skill = reg.create_skills(["fake"], {"fake": {"value": 2.5}})[0]
    assert skill.params.value == 2.5


def test_allowlist_limits_third_party_plugins(site) -> None:
    fake_distribution(
        site, "skillnav-fake", "1.0", "fake_plugin", SKILL_MODULE.format(cls="Fake", name="fake")
    )
    assert "fake" not in load_registry(env={"SKILLNAV_LOAD_PLUGINS": ""}).names("skill")
    assert "fake" not in load_registry(env={"SKILLNAV_LOAD_PLUGINS": "other"}).names("skill")
    assert "fake" in load_registry(env={"SKILLNAV_LOAD_PLUGINS": "skillnav_fake"}).names("skill")


def test_duplicate_name_names_both_distributions(site) -> None:
    fake_distribution(
        site, "skillnav-one", "1.0", "one_plugin", SKILL_MODULE.format(cls="A", name="same")
    )
    fake_distribution(
        site, "skillnav-two", "1.0", "two_plugin", SKILL_MODULE.format(cls="B", name="same")
    )
    with pytest.raises(DuplicateNameError, match="'skillnav-one'.*'skillnav-two'"):
        load_registry(env={})


def test_broken_plugin_import_is_reported(site) -> None:
    fake_distribution(site, "skillnav-broken", "1.0", "broken_plugin", "import does_not_exist\n")
    with pytest.raises(
        PluginError, match="from distribution 'skillnav-broken'.*SKILLNAV_LOAD_PLUGINS"
    ):
        load_registry(env={})


def test_unknown_hook_fails_check_pending(site) -> None:
    fake_distribution(
        site,
        "skillnav-typo",
        "1.0",
        "typo_plugin",
        """
        from skillnav_core import hookimpl

        @hookimpl
        def skillnav_register_skils(register):
            pass
    """,
    )
    with pytest.raises(PluginError, match="unknown hook"):
        load_registry(env={})


class Good(Skill):
    name = "good"
    tier = Tier.SOFT

    def propose(self, context):
        return None


class Plugin:
    def __init__(self, *classes):
        self.classes = classes

    @hookimpl
    def skillnav_register_skills(self, register):
        for cls in self.classes:
            register(cls)


def _registry(*classes):
    return load_registry(entry_points=False, extra_plugins=[(Plugin(*classes), "test-dist", "0")])


def test_unknown_name_lists_the_known_ones() -> None:
    reg = _registry(Good)
    with pytest.raises(
        UnknownNameError, match=r"skills\[0\]: unknown skill 'nope'. Known skills: good"
    ):
        reg.resolve_skills(["nope"])
    with pytest.raises(UnknownNameError, match="unknown VLM backend 'x'"):
        reg.vlm_backend("x")


def test_resolve_all_none_and_lists() -> None:
    reg = _registry(Good)
    assert reg.resolve_skills("all") == ["good"]
    assert reg.resolve_skills("none") == []
    assert reg.resolve_skills(["good"]) == ["good"]
    with pytest.raises(ConfigError, match="listed more than once"):
        reg.resolve_skills(["good", "good"])


def test_skill_params_errors_have_dotted_paths() -> None:
    class WithParams(Skill):
        name = "tuned"
        tier = Tier.SOFT

        class Params(SkillParams):
            strength: float = 1.0

        def propose(self, context):
            return None

    reg = _registry(WithParams)
    with pytest.raises(ConfigError, match=r"skill_params\.tuned\.strength: .*number"):
        reg.create_skills(["tuned"], {"tuned": {"strength": "strong"}})
    with pytest.raises(ConfigError, match=r"skill_params\.tuned\.colour: Extra inputs"):
        reg.create_skills(["tuned"], {"tuned": {"colour": 1}})
    with pytest.raises(UnknownNameError, match=r"skill_params\.ghost: unknown skill"):
        reg.create_skills([], {"ghost": {}})


@pytest.mark.parametrize(
    ("attrs", "message"),
    [
        ({"name": "Bad Name", "tier": Tier.SOFT}, "lower_snake_case"),
        ({"name": "no_tier", "tier": "soft"}, "must declare `tier`"),
        ({"name": "abstract", "tier": Tier.SOFT, "propose": None}, "does not implement propose"),
    ],
)
def test_invalid_skill_classes_are_rejected(attrs, message) -> None:
    body = {"propose": lambda self, c: None, **attrs}
    if body["propose"] is None:
        del body["propose"]
    cls = type("Bad", (Skill,), body)
    with pytest.raises(PluginError, match=message):
        _registry(cls)


def test_non_skill_is_rejected() -> None:
    with pytest.raises(PluginError, match="not a subclass of skillnav_core.Skill"):
        _registry(object)


def test_trace_switch_prints_hook_calls(capsys) -> None:
    load_registry(
        entry_points=False, extra_plugins=[(Plugin(Good), "t", "0")], env={"SKILLNAV_TRACE": "1"}
    )
    assert "[skillnav trace] hook skillnav_register_skills" in capsys.readouterr().err


def test_plugins_command_json_comes_from_metadata(site, capsys) -> None:
    from skillnav_core.cli import main
    from skillnav_core.registry import _cached

    fake_distribution(
        site, "skillnav-fake", "4.5", "fake_plugin", SKILL_MODULE.format(cls="Fake", name="fake")
    )
    _cached.cache_clear()
    import os

    old = os.environ.get("SKILLNAV_LOAD_PLUGINS")
    os.environ["SKILLNAV_LOAD_PLUGINS"] = "skillnav-fake"
    try:
        assert main(["plugins", "--json"]) == 0
    finally:
        os.environ["SKILLNAV_LOAD_PLUGINS"] = old or ""
        _cached.cache_clear()
    rows = json.loads(capsys.readouterr().out)
    assert {
        "name": "fake",
        "kind": "skill",
        "tier": "override",
        "distribution": "skillnav-fake",
        "version": "4.5",
    } in rows
    assert all(set(r) >= {"name", "kind", "distribution", "version"} for r in rows)
