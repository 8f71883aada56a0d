"""docs/mapping.md cannot drift: its example runs and its public names exist."""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import skillnav_core.mapping as mapping

DOC = Path(__file__).resolve().parents[2] / "docs" / "mapping.md"


def test_the_example_in_the_docs_runs(capsys) -> None:
    block = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)[0]
    exec(compile(block, str(DOC), "exec"), {})
    assert capsys.readouterr().out


def test_every_public_name_has_a_docstring() -> None:
    for name in mapping.__all__:
        obj = getattr(mapping, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            assert obj.__doc__, f"skillnav_core.mapping.{name} has no docstring"


def test_the_docs_state_the_read_back_rule() -> None:
    text = DOC.read_text()
    assert "at read-back only" in text.replace("**", "")
    assert "never written back" in text
