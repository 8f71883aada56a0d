"""The experience hint library and its loader."""

from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import ValidationError

from skillnav_core.vlm import (
    DEFAULT_LOOKALIKES,
    Hint,
    format_hints,
    hint_categories,
    hinted_lookalikes,
    load_hints,
)
from skillnav_core.vlm.sim_config import TARGETS


def test_library_covers_every_target() -> None:
    assert set(TARGETS) <= set(hint_categories())
    for target in TARGETS:
        hints = load_hints(target)
        assert 1 <= len(hints) <= 3
        assert all(isinstance(h, Hint) and h.category == target for h in hints)


def test_l_max_bounds_the_count() -> None:
    assert load_hints("sofa", l_max=0) == []
    assert len(load_hints("sofa", l_max=1)) == 1
    assert len(load_hints("sofa", l_max=2)) == 2
    assert load_hints("sofa", l_max=1)[0] == load_hints("sofa", l_max=3)[0]
    assert len(load_hints("sofa", l_max=100)) == len(load_hints("sofa", l_max=50))
    with pytest.raises(ValueError, match="l_max"):
        load_hints("sofa", l_max=-1)


def test_unknown_category_lists_the_known_ones() -> None:
    with pytest.raises(ValueError, match="no hints for category 'lamp'.*chair"):
        load_hints("lamp")


def test_hints_name_their_lookalike_in_words() -> None:
    """The simulated VLM reads hints as text; a tagged pair must be recoverable from it."""
    for target in TARGETS:
        alikes = DEFAULT_LOOKALIKES[target]
        for hint in load_hints(target, l_max=99):
            found = hinted_lookalikes(target, [hint.text], DEFAULT_LOOKALIKES)
            expected = {hint.confuses} & set(alikes)
            assert found == expected, (target, hint.text)


def test_hints_hold_no_per_step_fact() -> None:
    with pytest.raises(ValidationError, match="no digits"):
        Hint(category="chair", text="The chair was at bearing 60 degrees")
    for target in hint_categories():
        assert all(not any(ch.isdigit() for ch in h.text) for h in load_hints(target, 99))


def test_other_library_file(tmp_path: Path) -> None:
    lib = tmp_path / "hints.yaml"
    lib.write_text("chair:\n  - text: A chair has legs.\n    confuses: null\n")
    assert [h.text for h in load_hints("chair", path=lib)] == ["A chair has legs."]


def test_format_hints() -> None:
    assert format_hints([]) == ""
    text = format_hints(load_hints("chair", 2))
    assert text.count("\n- ") == 2 and "backrest" in text
    assert format_hints(["  a   cue "]).endswith("- a cue\n")
