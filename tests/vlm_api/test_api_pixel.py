"""The pixel-only VLM: cues on synthetic images, the four prompts, and its honesty."""

from __future__ import annotations

import ast
from pathlib import Path

import cv2
import numpy as np
import pytest
from api_views import (
    candidates,
    dark_screen,
    episode,
    green_blob,
    make_panorama,
    make_view,
    room_image,
    white_bowl,
)

from skillnav_core.vlm.candidates import draw_candidates
from skillnav_core.vlm.chat import user_message
from skillnav_core.vlm.imaging import (
    data_url,
    decode_data_url,
    decode_image,
    encode_image,
    grid_shape,
    panorama_grid,
    split_grid,
)
from skillnav_core.vlm.pixel import (
    ROLE_PHRASES,
    PixelEngine,
    PixelVLM,
    find_discs,
    make_pixel_vlm,
    recognise_role,
)
from skillnav_core.vlm.prompting import ROLES, prompt_template, render_prompt

VLM_DIR = Path(__file__).resolve().parents[2] / "skillnav_core" / "vlm"


def test_each_role_phrase_is_in_exactly_one_template() -> None:
    for role, phrase in ROLE_PHRASES.items():
        assert [r for r in ROLES if phrase in prompt_template(r)] == [role]
    assert recognise_role("hello") is None


def test_grid_layout_and_split_round_trip() -> None:
    assert grid_shape(6) == (2, 3) and grid_shape(3) == (1, 3) and grid_shape(12) == (3, 4)
    views = [room_image(green_blob()) if k == 4 else room_image() for k in range(6)]
    grid = panorama_grid(views, 256)
    assert grid.shape == (384, 768, 3)
    tiles = split_grid(grid, 6)
    assert np.array_equal(tiles[4][100:, :], views[4][100:, :])  # below the label box


@pytest.mark.parametrize(
    ("target", "paint", "where"),
    [
        ("plant", green_blob(128, 80), (128, 80)),
        ("tv_monitor", dark_screen(80, 50, 90, 52), (125, 76)),
        ("toilet", white_bowl(110, 80, 34, 60), (127, 110)),
    ],
)
def test_cues_find_the_target_and_nothing_on_a_bare_room(
    target: str, paint: object, where: tuple[int, int]
) -> None:
    engine = PixelEngine()
    seen = engine.sight(room_image(paint), target)  # type: ignore[arg-type]
    assert seen is not None
    assert abs(seen.pixel[0] - where[0]) <= 4 and abs(seen.pixel[1] - where[1]) <= 4
    assert engine.sight(room_image(), target) is None


def test_a_picture_frame_is_not_a_tv() -> None:
    def frame(rgb: np.ndarray) -> None:
        cv2.rectangle(rgb, (80, 40), (170, 95), (25, 20, 18), -1)
        cv2.rectangle(rgb, (88, 48), (162, 87), (115, 90, 76), -1)

    assert PixelEngine().sight(room_image(frame), "tv_monitor") is None


def test_green_blob_scores_its_direction_highest() -> None:
    grid = panorama_grid([room_image(green_blob()) if k == 3 else room_image() for k in range(6)])
    scores = PixelEngine().predict(grid, "plant", 6)
    assert max(scores, key=lambda k: scores[k]) == "3"
    assert scores["3"] >= 8.0 and all(scores[str(k)] < 5.0 for k in (0, 1, 2, 4, 5))


def test_discs_are_found_left_to_right() -> None:
    view = make_view()
    cands = candidates(4)
    for fmt in ("png", "jpeg"):
        image = decode_image(encode_image(draw_candidates(view, cands), fmt))
        found = sorted(find_discs(image))
        assert len(found) == 4, fmt
        for (u, v), c in zip(found, cands):
            assert abs(u - c.pixel[0]) <= 2 and abs(v - c.pixel[1]) <= 2


def test_act_heads_for_the_target_or_the_farthest_disc() -> None:
    engine = PixelEngine()
    cands = candidates(4)  # discs at u = 30, 95, 161, 226; the middle two are highest
    plain = draw_candidates(make_view(), cands)
    assert engine.act(plain, "plant", 4, "explore") == {"choice": 2}
    with_plant = draw_candidates(make_view(paint=green_blob(215, 60, 18)), cands)
    assert engine.act(with_plant, "plant", 4, "the plant") == {"choice": 4}
    big = draw_candidates(make_view(paint=green_blob(128, 70, 60)), cands)
    assert engine.act(big, "plant", 4, "the plant") == {"choice": "STOP"}
    assert engine.act(room_image(), "plant", 5, "explore") == {"choice": 3}  # no disc


def test_engine_answers_the_real_prompts() -> None:
    engine = PixelEngine()
    image = room_image(green_blob())
    url = data_url(encode_image(image, "png"), "png")
    plan = render_prompt("plan", target="plant", previous="none", hints="")
    assert '"detected": true' in engine.answer([user_message(plan, url)])
    goal = render_prompt("goal", target="tv monitor", width=256, height=192, hints="")
    assert engine.answer([user_message(goal, url)]) == '{"pixel": null}'
    assert engine.answer([{"role": "user", "content": "Reply OK"}]) == "OK"
    assert decode_data_url(url)[:4] == b"\x89PNG"
    with pytest.raises(ValueError, match="data: URLs"):
        decode_data_url("https://example.com/cat.png")


def test_pixel_backend_end_to_end() -> None:
    vlm = make_pixel_vlm()
    assert isinstance(vlm, PixelVLM)
    pano = make_panorama({1: green_blob()})
    vlm.reset(episode(), "plant", [])
    predict = vlm.predict(pano, "plant")
    assert max(range(6), key=lambda k: predict.scores[k]) == 1
    plan = vlm.plan(pano[1], "plant", None)
    goal = vlm.goal(pano[1], "plant")
    act = vlm.act(pano[1], candidates(4), plan.subgoal)
    assert plan.detected and goal.pixel is not None and act.choice in (2, 3)
    for r in (predict, plan, goal, act):
        assert not r.usage.fallback and r.usage.prompt_tokens > 0


class Watched:
    """A view proxy that records which attributes are read."""

    def __init__(self, view: object) -> None:
        self._view = view
        self.read: set[str] = set()

    def __getattr__(self, name: str) -> object:
        self.read.add(name)
        return getattr(self._view, name)


def test_pixel_backend_reads_only_rgb_and_size() -> None:
    vlm = make_pixel_vlm()
    vlm.reset(episode(), "plant", [])
    view = Watched(make_view(paint=green_blob()))
    vlm.plan(view, "plant", None)  # type: ignore[arg-type]
    vlm.goal(view, "plant")  # type: ignore[arg-type]
    assert view.read <= {"rgb", "intrinsics"}


def test_vlm_layer_does_not_import_sim_or_mapping() -> None:
    for name in ("pixel", "server", "openai_backend", "chat", "parsing", "cache", "imaging"):
        tree = ast.parse((VLM_DIR / f"{name}.py").read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module:
                assert not node.module.startswith(("skillnav_core.sim", "skillnav_core.mapping"))
            if isinstance(node, ast.Import):
                for alias in node.names:
                    assert not alias.name.startswith(("skillnav_core.sim", "skillnav_core.mapping"))
