"""Category vocabulary of the simulated houses.

Every body in a scene maps to exactly one of these lower_snake_case strings.
Targets are what episodes ask for; distractors look like a target from some
angle (the reason they exist is to make a look-alike confusion possible);
clutter is low enough to be missed from camera height yet blocks the body.
"""

from __future__ import annotations

__all__ = [
    "ALL_CATEGORIES",
    "CLUTTER_CATEGORIES",
    "CONTEXT_CATEGORIES",
    "DISTRACTOR_CATEGORIES",
    "OBJECT_CATEGORIES",
    "ROOM_TYPES",
    "STRUCTURE_CATEGORIES",
    "TARGET_CATEGORIES",
    "check_category",
]

TARGET_CATEGORIES: tuple[str, ...] = ("chair", "bed", "plant", "toilet", "tv_monitor", "sofa")
DISTRACTOR_CATEGORIES: tuple[str, ...] = ("stool", "bench", "ottoman", "picture_frame", "mirror")
CLUTTER_CATEGORIES: tuple[str, ...] = ("box", "low_table")
CONTEXT_CATEGORIES: tuple[str, ...] = (
    "sink",
    "bathtub",
    "nightstand",
    "wardrobe",
    "table",
    "desk",
    "counter",
    "fridge",
    "bookshelf",
    "coffee_table",
    "cabinet",
)
STRUCTURE_CATEGORIES: tuple[str, ...] = ("wall", "floor", "door")
OBJECT_CATEGORIES: tuple[str, ...] = (
    TARGET_CATEGORIES + DISTRACTOR_CATEGORIES + CLUTTER_CATEGORIES + CONTEXT_CATEGORIES
)
ALL_CATEGORIES: tuple[str, ...] = OBJECT_CATEGORIES + STRUCTURE_CATEGORIES

ROOM_TYPES: tuple[str, ...] = ("bedroom", "bathroom", "living_room", "kitchen", "office", "hallway")


def check_category(category: str, allowed: tuple[str, ...] = OBJECT_CATEGORIES) -> str:
    """Return ``category`` if it is one of ``allowed``, else raise a ValueError listing them."""
    if category not in allowed:
        raise ValueError(
            f"unknown object category {category!r}; known categories: {', '.join(allowed)}"
        )
    return category
