"""The experience prompt channel: category-level hints from an offline library.

At episode start the agent loads at most ``L_max`` hints for the target
category (:func:`load_hints`) and hands their texts to the VLM backend's
``reset``; the backend puts them into the prompts of its roles. The set is
fixed for the whole episode, so its token cost is O(1) in episode length.

What may enter this channel is deliberately narrow: a hint is static library
text about a *category* (how to tell a chair from a stool). No pose, bearing,
step number or other per-episode fact can enter it, because hints come only
from ``hints.yaml`` and each hint's text is checked to hold no digits (where a
coordinate, an angle or a step count would show up). Spatial memory lives in
the value map and the history, never here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cache
from importlib import resources
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict, Field, field_validator

__all__ = ["Hint", "format_hints", "hint_categories", "load_hints"]

#: Default for ``L_max``: the paper does not give it; three short cues cost
#: about a hundred tokens per prompt.
DEFAULT_L_MAX = 3


class Hint(BaseModel):
    """One disambiguation cue for a target category.

    ``confuses`` names the look-alike category the cue tells apart from the
    target, or is ``None`` for a general cue.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    category: str
    text: str = Field(min_length=1, max_length=240)
    confuses: str | None = None

    @field_validator("text")
    @classmethod
    def _category_level_only(cls, text: str) -> str:
        # Digits are how a position, a bearing or a step would sneak in.
        if any(ch.isdigit() for ch in text):
            raise ValueError(f"hint text must hold no digits (category-level only): {text!r}")
        return " ".join(text.split())


@cache
def _library(path: str | None) -> Mapping[str, tuple[Hint, ...]]:
    """Parse and validate a hint library once; ``None`` is the built-in one."""
    if path is None:
        raw = resources.files(__package__).joinpath("hints.yaml").read_text("utf-8")
    else:
        raw = Path(path).read_text("utf-8")
    data = yaml.safe_load(raw)
    if not isinstance(data, dict):
        raise ValueError(f"hint library {path or 'hints.yaml'} must map categories to lists")
    library: dict[str, tuple[Hint, ...]] = {}
    for category, entries in data.items():
        if not isinstance(entries, list):
            raise ValueError(f"hint library entry {category!r} must be a list of hints")
        library[str(category)] = tuple(Hint(category=str(category), **entry) for entry in entries)
    return library


def hint_categories(path: str | Path | None = None) -> list[str]:
    """Categories that have hints in the library."""
    return sorted(_library(None if path is None else str(path)))


def load_hints(
    category: str, l_max: int = DEFAULT_L_MAX, *, path: str | Path | None = None
) -> list[Hint]:
    """The first ``l_max`` hints of ``category`` (the library lists them by usefulness).

    :param path: another YAML library with the same layout; the built-in
        ``hints.yaml`` when omitted.
    :raises ValueError: for a negative ``l_max`` or a category the library lacks.
    """
    if l_max < 0:
        raise ValueError(f"l_max must be >= 0, got {l_max}")
    library = _library(None if path is None else str(path))
    if category not in library:
        raise ValueError(
            f"no hints for category {category!r}; the library has {', '.join(sorted(library))}"
        )
    return list(library[category][:l_max])


def format_hints(hints: Sequence[str | Hint]) -> str:
    """The text that fills a prompt's ``{hints}`` slot (empty when there are none)."""
    texts = [h.text if isinstance(h, Hint) else " ".join(str(h).split()) for h in hints]
    if not texts:
        return ""
    return "Lessons from earlier searches:\n" + "\n".join(f"- {t}" for t in texts) + "\n"
