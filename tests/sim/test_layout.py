"""Procedural houses: determinism, validity over many seeds, and the generator registry."""

from __future__ import annotations

import json

import pytest

from skillnav_core.sim import (
    ALL_CATEGORIES,
    ROOM_TYPES,
    TARGET_CATEGORIES,
    check_layout,
    fallback_house,
    generate_house,
    get_generator,
    layout_hash,
)
from skillnav_core.sim.houses import MAX_ATTEMPTS

# Pinned: if one of these changes, every benchmark episode changes with it.
PINNED = {
    0: "538d49e1a547b02a9c1b70763181bdc80da12044ca38c14b93097b537c4c6262",
    7: "2a1cc1c71fbfb9f605462405d06c161c2d8017bd77890c4ce239314cbaa82b8a",
}


@pytest.mark.parametrize("seed", sorted(PINNED))
def test_layout_hash_is_pinned(seed: int) -> None:
    assert layout_hash(generate_house(seed)) == PINNED[seed]


def test_same_seed_same_house() -> None:
    assert generate_house(11).to_dict() == generate_house(11).to_dict()
    assert layout_hash(generate_house(11)) != layout_hash(generate_house(12))


def test_canonical_json_is_stable_text() -> None:
    text = json.dumps(generate_house(3).to_dict(), sort_keys=True)
    assert "-0.0," not in text and "NaN" not in text


@pytest.mark.parametrize("seed", range(61))
def test_every_seed_gives_a_valid_house(seed: int) -> None:
    layout = generate_house(seed)
    assert check_layout(layout) == []
    assert 3 <= len(layout.rooms) <= 8
    assert 40.0 <= layout.area <= 150.0
    assert all(0.9 <= d.width <= 1.1 for d in layout.doors)
    assert {o.category for o in layout.objects} <= set(ALL_CATEGORIES)
    assert {r.type for r in layout.rooms} <= set(ROOM_TYPES)
    assert -1 <= layout.attempt < MAX_ATTEMPTS


@pytest.mark.parametrize("seed", [-5, 2**31, 10**12])
def test_odd_seeds_are_never_rejected(seed: int) -> None:
    assert check_layout(generate_house(seed)) == []


def test_fallback_is_valid() -> None:
    layout = fallback_house(123)
    assert layout.attempt == -1 and layout.seed == 123
    assert check_layout(layout) == []


def test_room_priors() -> None:
    """Toilets sit in bathrooms, beds in bedrooms, sofas and TVs in living rooms."""
    expected = {"toilet": {"bathroom"}, "bed": {"bedroom"}, "sofa": {"living_room"}}
    for seed in range(10):
        layout = generate_house(seed)
        for obj in layout.objects:
            if obj.category in expected:
                assert layout.rooms[obj.room].type in expected[obj.category]


def test_targets_and_lookalikes_appear() -> None:
    seen: set[str] = set()
    for seed in range(15):
        seen |= {o.category for o in generate_house(seed).objects}
    assert set(TARGET_CATEGORIES) <= seen
    assert {"stool", "bench", "ottoman", "picture_frame", "mirror", "box", "low_table"} <= seen


def test_floor_colour_is_a_room_cue() -> None:
    layout = generate_house(2)
    by_type = {r.type: r.floor_color for r in layout.rooms}
    assert len(set(by_type.values())) == len(by_type)


def test_chair_has_legs_seat_and_backrest(house0) -> None:  # type: ignore[no-untyped-def]
    chair = next(o for o in house0.objects if o.category == "chair")
    assert len(chair.parts) == 6  # four legs, a seat, a backrest
    tallest = max(p.z_range[1] for p in chair.parts)
    assert 0.8 < tallest < 1.05


def test_unknown_generator_lists_known_names() -> None:
    with pytest.raises(ValueError, match="houses"):
        get_generator("castles")


def test_plugin_registers_houses() -> None:
    from skillnav_core.sim import plugin

    got: dict[str, object] = {}
    plugin.skillnav_register_scenes(register=lambda name, gen: got.setdefault(name, gen))
    assert got == {"houses": generate_house}
