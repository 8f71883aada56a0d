"""The scene picture: a top-down plan above the six views."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from skillnav_core.sim import render_scene, top_down


def test_render_scene_writes_a_png(tmp_path: Path) -> None:
    out = render_scene(2, tmp_path / "house.png")
    img = cv2.imread(str(out))
    assert img is not None and img.shape[0] > 400 and img.shape[1] >= 6 * 224
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50  # a picture, not a blank page


def test_top_down_colours_targets(house0) -> None:  # type: ignore[no-untyped-def]
    from skillnav_core.sim.render import CATEGORY_COLORS

    img = top_down(house0)
    for cat in ("bed", "sofa", "toilet"):
        assert (img == np.array(CATEGORY_COLORS[cat], np.uint8)).all(axis=2).any(), cat
