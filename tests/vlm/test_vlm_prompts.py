"""Prompt files, their loader and the token estimate."""

from __future__ import annotations

import pytest

from skillnav_core.vlm import ROLES, TOKENS_PER_IMAGE, estimate_tokens, render_prompt
from skillnav_core.vlm.prompting import prompt_fields

FIELDS = {
    "predict": {"target": "chair", "k": 6, "last": 5, "max_score": 10},
    "plan": {"target": "chair", "previous": "none"},
    "goal": {"target": "chair", "width": 640, "height": 480},
    "act": {"target": "chair", "subgoal": "the table", "n_candidates": 4},
}


@pytest.mark.parametrize("role", ROLES)
def test_every_prompt_has_a_hints_slot_and_renders(role: str) -> None:
    assert "hints" in prompt_fields(role)
    text = render_prompt(role, hints="- HINT\n", **FIELDS[role])  # type: ignore[arg-type]
    assert "- HINT" in text and "chair" in text and "{" in text  # JSON braces survive
    assert "{target}" not in text


def test_missing_and_unknown_fields_are_named() -> None:
    with pytest.raises(ValueError, match=r"missing \['hints'\]"):
        render_prompt("plan", target="bed", previous="none")
    with pytest.raises(ValueError, match=r"unknown \['step'\]"):
        render_prompt("plan", target="bed", previous="none", hints="", step=3)
    with pytest.raises(ValueError, match="unknown VLM role"):
        render_prompt("detect")  # type: ignore[arg-type]


def test_token_estimate() -> None:
    assert TOKENS_PER_IMAGE == 258
    assert estimate_tokens("") == 0
    assert estimate_tokens("abcd") == 1
    assert estimate_tokens("abcde") == 2
    assert estimate_tokens("abcd", images=6) == 1 + 6 * 258
    with pytest.raises(ValueError):
        estimate_tokens("x", images=-1)
