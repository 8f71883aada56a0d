"""Docs cannot drift: every hook is documented and tested, and the skill example runs."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from skillnav_core import hookspecs

ROOT = Path(__file__).resolve().parents[2]
HOOKS = sorted(n for n in dir(hookspecs) if n.startswith("skillnav_"))


@pytest.mark.parametrize("hook", HOOKS)
def test_every_hook_is_documented(hook: str) -> None:
    assert getattr(hookspecs, hook).__doc__, f"{hook} has no docstring"
    assert hook in (ROOT / "docs" / "architecture.md").read_text(), f"{hook} missing in docs"


@pytest.mark.parametrize("hook", HOOKS)
def test_every_hook_has_a_test(hook: str) -> None:
    own = Path(__file__).name
    texts = [p.read_text() for p in (ROOT / "tests").rglob("test_*.py") if p.name != own]
    assert any(hook in t for t in texts), f"no test mentions {hook}"


def _python_blocks(path: Path) -> list[str]:
    return re.findall(r"```python\n(.*?)```", path.read_text(), flags=re.S)


def test_writing_a_skill_example_passes_the_conformance_kit() -> None:
    from skillnav_core import load_registry
    from skillnav_core.testing import SkillConformance

    blocks = _python_blocks(ROOT / "docs" / "writing-a-skill.md")
    namespace: dict = {}
    exec(compile(blocks[0], "writing-a-skill.md", "exec"), namespace)
    cls = namespace["PreferOpenSpace"]

    class Plugin:
        skillnav_register_skills = staticmethod(namespace["skillnav_register_skills"])

    reg = load_registry(entry_points=False, extra_plugins=[(Plugin, "docs-example", "0")])
    assert reg.get("skill", "prefer_open_space").obj is cls

    class Kit(SkillConformance):
        skill_class = cls
        invalid_params = [{"damping": 0.0}, {"min_free": -1}]

    kit = Kit()
    for name in dir(kit):
        if name.startswith("test_"):
            getattr(kit, name)()


def test_readme_skill_example_passes_the_conformance_kit() -> None:
    from skillnav_core.testing import SkillConformance

    namespace: dict = {}
    exec(compile(_python_blocks(ROOT / "README.md")[0], "README.md", "exec"), namespace)

    class Kit(SkillConformance):
        skill_class = namespace["AvoidCollisions"]

    kit = Kit()
    for name in dir(kit):
        if name.startswith("test_"):
            getattr(kit, name)()


def test_readme_opens_with_the_two_commands() -> None:
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```bash\n(.*?)```", text, flags=re.S)
    assert blocks[0].strip() == "python3 -m pip install -e . && skillnav eval"
    test_command = blocks[1].strip()
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert test_command in ci, ".ci/run must run exactly the README's test command"
