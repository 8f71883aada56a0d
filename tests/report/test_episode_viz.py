"""Episode pictures: valid PNGs drawn over the real top-down plan of the scene."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from skillnav_core.report import render_episode
from skillnav_core.report.episode_viz import (
    PLAN_SCALE,
    load_ground_truth,
    plan_extent,
    short_trace_label,
    trace_label,
)

OVERRIDE = {
    "skill": "anti_stuck",
    "tier": "override",
    "fired": True,
    "directions": [3, 4],
    "before": [4.1, 2.0],
    "proposed": [10.0, 0.0],
    "after": [10.0, 0.0],
    "disks": [],
}


@pytest.fixture(scope="module")
def house0():
    return load_ground_truth("houses", 0)


def test_episode_picture_is_a_sensible_png(run_factory, lines_factory, tmp_path: Path, house0):
    lines = [ln for ln in lines_factory(8, seed=2) if ln["outcome"] != "error"]
    run = run_factory("run", lines)
    out = render_episode(run, lines[0]["id"], tmp_path / "pics" / "ep.png", ground_truth=house0)
    data = out.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    img = cv2.imread(str(out))
    assert img is not None
    h, w = img.shape[:2]
    assert 900 <= w <= 2500 and 500 <= h <= 1800
    assert 30_000 < len(data) < 2_000_000
    # The picture is drawn, not blank: many distinct colours.
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 500


def test_an_episode_without_step_log_still_renders(run_factory, lines_factory, tmp_path, house0):
    lines = lines_factory(3)
    run = run_factory("nosteps", lines, steps=False)
    out = render_episode(run, lines[1]["id"], tmp_path / "e.png", ground_truth=house0)
    assert cv2.imread(str(out)) is not None


def test_unknown_episode_is_a_report_error(run_factory, lines_factory, tmp_path):
    from skillnav_core.report import ReportError

    run = run_factory("r", lines_factory(2))
    with pytest.raises(ReportError, match="no episode 'nope'"):
        render_episode(run, "nope", tmp_path / "x.png")


def test_plan_extent_matches_the_simulator_plan(house0):
    """The overlay's metres line up with `sim.top_down`'s pixels (walls where walls are)."""
    from skillnav_core.sim import top_down

    layout = house0.layout
    img = top_down(layout, scale=PLAN_SCALE)
    bx0, by0, bx1, by1 = layout.bounds
    w = int((bx1 - bx0 + 2 * 0.6) * PLAN_SCALE)
    h = int((by1 - by0 + 2 * 0.6) * PLAN_SCALE)
    left, right, bottom, top = plan_extent(layout, h, w)

    def pixel(x: float, y: float) -> np.ndarray:
        col = int((x - left) / (right - left) * w)
        row = int((top - y) / (top - bottom) * h)
        return img[row, col].astype(int)

    mid_y = (by0 + by1) / 2
    assert pixel(bx0, mid_y).max() < 100  # the outer wall is dark
    assert pixel(bx1, mid_y).max() < 100
    assert (pixel(bx0 - 0.35, mid_y) == 245).all()  # outside the house: background


def test_trace_labels():
    assert trace_label(5, [OVERRIDE]) == ["t5 anti_stuck (override): d3 4.10→10.00, d4 2.00→0.00"]
    assert short_trace_label(5, [OVERRIDE]) == "t5 anti_stuck: d3→10, d4→0"
    soft = dict(
        OVERRIDE,
        skill="revisit_penalty",
        tier="soft",
        directions=[0, 1, 2],
        after=[1.0, 2.0, 3.0],
        before=[1.5, 2.5, 3.5],
    )
    assert short_trace_label(2, [soft, OVERRIDE]).splitlines() == [
        "t2 anti_stuck: d3→10, d4→0",
        "revisit_penalty: d0→1, d1→2, …",
    ]
    assert trace_label(1, [dict(OVERRIDE, fired=False)]) == []
