"""The growing grid: world<->cell conversions, growth without loss, small windows."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skillnav_core.mapping.grid import Grid, Window, cell_to_world, world_to_cell


def coordinates() -> st.SearchStrategy[float]:
    """World coordinates in metres within a 200 m house."""
    return st.floats(min_value=-100.0, max_value=100.0, allow_nan=False)


@settings(max_examples=50)
@given(coordinates(), coordinates())
def test_world_to_cell_round_trip(x: float, y: float) -> None:
    cell = world_to_cell([x, y])
    centre = cell_to_world(cell)
    assert np.all(np.abs(centre - [x, y]) <= 0.025 + 1e-9)
    assert np.array_equal(world_to_cell(centre), cell)


def test_grid_grows_without_losing_values() -> None:
    grid = Grid({"v": (np.float32, 0.0)})
    a = Window.around([0.3, 0.3], 0.5)
    grid.view("v", a)[:] = 7.0
    before_shape = grid.shape
    far = Window.around([-9.0, 13.0], 1.0)
    grid.view("v", far)[:] = 3.0
    assert grid.shape != before_shape
    assert np.all(grid.peek("v", a) == 7.0)
    assert np.all(grid.peek("v", far) == 3.0)
    assert grid.sample("v", np.array([0.3, 0.3])) == pytest.approx(7.0)


def test_grid_grows_in_whole_chunks() -> None:
    grid = Grid({"v": (np.uint8, 0)}, chunk=4.0)
    grid.ensure(Window.around([1.0, 1.0], 0.2))
    rows, cols = grid.shape
    assert rows % grid.chunk_cells == 0 and cols % grid.chunk_cells == 0
    assert grid.shape == (80, 80)  # one 4 m chunk, never a 50 m array
    grid.ensure(Window.around([4.5, 1.0], 0.2))
    assert grid.shape == (80, 160)


def test_peek_outside_reads_fill_and_does_not_grow() -> None:
    grid = Grid({"v": (np.uint16, 0)})
    grid.view("v", Window.around([0.0, 0.0], 0.3))[:] = 5
    nbytes = grid.nbytes
    out = grid.peek("v", Window.around([30.0, 30.0], 1.0))
    assert np.all(out == 0)
    assert grid.nbytes == nbytes


def test_window_pixels_put_cell_centres_on_integers() -> None:
    w = Window(10, 20, 5, 5)
    centre = cell_to_world([12, 23])
    assert np.allclose(w.pixels(centre), [3.0, 2.0])


def test_bad_chunk_is_rejected() -> None:
    with pytest.raises(ValueError, match="multiple of the resolution"):
        Grid({"v": (np.uint8, 0)}, resolution=0.05, chunk=0.07)


def test_window_resolution_must_match() -> None:
    grid = Grid({"v": (np.uint8, 0)})
    with pytest.raises(ValueError, match="resolution"):
        grid.ensure(Window(0, 0, 3, 3, resolution=0.1))
