"""Prompt templates of the four VLM roles, and the token estimate.

The templates live in ``prompts/{role}.txt`` next to this module, so they can
be read and reviewed as prose. Each has ``{name}`` slots (literal braces are
doubled); every template has a ``{hints}`` slot for the experience prompt
channel. :func:`render_prompt` insists on exactly the slots a template has, so
a misspelt field fails loudly instead of leaving ``{target}`` in a prompt.

Token estimate
--------------
``estimate_tokens(text, images) = ceil(len(text) / 4) + images * TOKENS_PER_IMAGE``.
Four characters per token is the usual rule of thumb for English text.
``TOKENS_PER_IMAGE = 258`` is what Gemini bills for one image tile (up to
768x768 pixels); a 640x480 view is one tile. The Predict call counts K
images, which is also what a stitched 2x3 grid of K=6 views costs when tiled.
"""

from __future__ import annotations

import math
import string
from functools import cache
from importlib import resources
from typing import Literal, get_args

__all__ = [
    "ROLES",
    "TOKENS_PER_IMAGE",
    "Role",
    "estimate_tokens",
    "prompt_fields",
    "prompt_template",
    "render_prompt",
]

Role = Literal["predict", "plan", "goal", "act"]
#: The four VLM roles, in pipeline order.
ROLES: tuple[Role, ...] = get_args(Role)

#: Tokens billed per image (Gemini's figure for one tile of up to 768x768 pixels).
TOKENS_PER_IMAGE = 258
#: Characters per text token (rule of thumb for English).
CHARS_PER_TOKEN = 4


@cache
def prompt_template(role: Role) -> str:
    """The raw template of ``role``, read once from ``prompts/{role}.txt``."""
    if role not in ROLES:
        raise ValueError(f"unknown VLM role {role!r}; the roles are {', '.join(ROLES)}")
    return resources.files(__package__).joinpath("prompts", f"{role}.txt").read_text("utf-8")


@cache
def prompt_fields(role: Role) -> frozenset[str]:
    """The slot names of ``role``'s template."""
    names = {name for _, name, _, _ in string.Formatter().parse(prompt_template(role)) if name}
    return frozenset(names)


def render_prompt(role: Role, **fields: object) -> str:
    """Fill ``role``'s template; every slot must be given and no other field.

    >>> "chair" in render_prompt("goal", target="chair", hints="", width=640, height=480)
    True
    """
    expected = prompt_fields(role)
    missing = sorted(expected - fields.keys())
    unknown = sorted(fields.keys() - expected)
    if missing or unknown:
        raise ValueError(
            f"prompt {role!r} needs the fields {sorted(expected)}; "
            f"missing {missing}, unknown {unknown}"
        )
    return prompt_template(role).format(**fields)


def estimate_tokens(text: str, images: int = 0) -> int:
    """Estimated prompt tokens: ``ceil(chars / 4) + images * TOKENS_PER_IMAGE``."""
    if images < 0:
        raise ValueError(f"images must be >= 0, got {images}")
    return math.ceil(len(text) / CHARS_PER_TOKEN) + images * TOKENS_PER_IMAGE
