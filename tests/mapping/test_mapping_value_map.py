"""The curiosity value map: round trip, the fusion rule, read-back floors, validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from skillnav_core.mapping.grid import Window
from skillnav_core.mapping.scan import scan_panorama
from skillnav_core.mapping.value_map import ValueMap
from skillnav_core.state import Pose


@pytest.mark.parametrize("score", [0.0, 3.5, 10.0])
def test_uniform_score_reads_back_as_itself(room_pano, center_pose, score: float) -> None:
    vm = ValueMap()
    scan = vm.update(center_pose, room_pano, [score] * 6)
    assert np.allclose(vm.read(center_pose, scan), score, atol=1e-4)


def test_read_back_keeps_each_direction_its_own_score(room_pano, center_pose) -> None:
    scores = np.array([1.0, 9.0, 3.0, 7.0, 0.0, 5.0])
    vm = ValueMap()
    read = vm.read(center_pose, vm.update(center_pose, room_pano, scores))
    assert np.array_equal(np.argsort(read), np.argsort(scores))
    # Neighbouring views overlap (HFOV 79 > 60 degrees), so a little leaks across.
    assert np.all(np.abs(read - scores) < 2.0)


def test_fusion_is_capped_confidence_weighted_average(room_pano, center_pose) -> None:
    vm = ValueMap(confidence_cap=2.0)
    scan = scan_panorama(room_pano, center_pose)
    on_axis = np.array([1.0, 0.0])  # 1 m along direction 0's optical axis
    vm.update(center_pose, scan, [2.0] * 6)
    c = float(vm.grid.sample("confidence", on_axis))
    assert 0.99 < c <= 1.0  # cos^2 confidence is ~1 on the axis
    assert vm.value_at(on_axis) == pytest.approx(2.0)
    vm.update(center_pose, scan, [6.0] * 6)
    # Same confidence twice: the plain mean.
    assert vm.value_at(on_axis) == pytest.approx(4.0, abs=1e-5)
    assert float(vm.grid.sample("confidence", on_axis)) == pytest.approx(2 * c, abs=1e-5)
    vm.update(center_pose, scan, [10.0] * 6)
    big = min(2 * c, 2.0)
    expected = (big * 4.0 + c * 10.0) / (big + c)
    assert vm.value_at(on_axis) == pytest.approx(expected, abs=1e-4)
    assert float(vm.grid.sample("confidence", on_axis)) == pytest.approx(2.0)


def test_overlapping_views_of_one_step_combine_symmetrically(room_pano, center_pose) -> None:
    # A cell on the 30 degree line is equally far off views 0 and 1's axes.
    cell = np.array([math.cos(math.pi / 6), math.sin(math.pi / 6)]) * 1.2
    a = ValueMap()
    a.update(center_pose, room_pano, [2.0, 8.0, 5.0, 5.0, 5.0, 5.0])
    b = ValueMap()
    b.update(center_pose, room_pano, [8.0, 2.0, 5.0, 5.0, 5.0, 5.0])
    assert a.value_at(cell) == pytest.approx(5.0, abs=0.3)
    assert a.value_at(cell) + b.value_at(cell) == pytest.approx(10.0, abs=1e-4)


def test_unobserved_cells_read_as_prior(room_pano, center_pose) -> None:
    vm = ValueMap(prior=5.0)
    assert np.allclose(vm.read(center_pose, room_pano), 5.0)
    assert math.isnan(float(vm.value_at(np.array([50.0, 50.0]))))


def test_disk_floor_applies_at_read_back_only(room_pano, center_pose) -> None:
    vm = ValueMap()
    scan = vm.update(center_pose, room_pano, [2.0] * 6)
    stored = {name: vm.grid.layer(name).copy() for name in ("value", "confidence")}
    disk = ((1.2, 0.0), 0.5, 10.0)  # on direction 0's rays
    boosted = vm.read(center_pose, scan, disks=[disk])
    assert boosted[0] > 2.5
    assert np.allclose(boosted[2:5], 2.0)  # directions whose rays miss the disk
    for name, before in stored.items():
        assert np.array_equal(vm.grid.layer(name), before), f"read() changed layer {name}"
    assert np.allclose(vm.read(center_pose, scan), 2.0)  # no disk, no floor


def test_disk_floor_is_max_not_overwrite(room_pano, center_pose) -> None:
    vm = ValueMap()
    scan = vm.update(center_pose, room_pano, [8.0] * 6)
    window = Window.around(center_pose.xy, 3.0)
    cells = vm.cells(window, disks=[((1.0, 0.0), 0.5, 3.0)])
    assert np.all(cells[window.disk((1.0, 0.0), 0.5) & (cells > 0)] >= 3.0)
    assert np.allclose(vm.read(center_pose, scan, disks=[((1.0, 0.0), 0.5, 3.0)]), 8.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, -0.1, 10.5])
def test_bad_scores_are_rejected_naming_the_direction(room_pano, center_pose, bad) -> None:
    vm = ValueMap()
    scores = [5.0] * 6
    scores[3] = bad
    with pytest.raises(ValueError, match="direction 3"):
        vm.update(center_pose, room_pano, scores)
    assert vm.grid.nbytes == 0  # nothing was written


def test_wrong_number_of_scores_is_rejected(room_pano, center_pose) -> None:
    with pytest.raises(ValueError, match="expected 6 scores"):
        ValueMap().update(center_pose, room_pano, [5.0] * 5)


@pytest.mark.parametrize(
    "disk", [((0.0, 0.0), 0.5, 11.0), ((0.0, 0.0), -1.0, 5.0), ((math.nan, 0.0), 0.5, 5.0)]
)
def test_bad_disks_are_rejected(room_pano, center_pose, disk) -> None:
    vm = ValueMap()
    scan = vm.update(center_pose, room_pano, [5.0] * 6)
    with pytest.raises(ValueError, match="disk 0"):
        vm.read(center_pose, scan, disks=[disk])


def test_values_persist_after_moving_away(room_pano, room, center_pose) -> None:
    from skillnav_core.mapping.synthetic import render_panorama

    vm = ValueMap()
    vm.update(center_pose, room_pano, [9.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    elsewhere = Pose(-1.0, 2.0)
    vm.update(elsewhere, render_panorama(room, elsewhere), [1.0] * 6)
    # East of the origin was only ever seen as direction 0 from the origin.
    assert vm.value_at(np.array([1.5, -0.2])) == pytest.approx(9.0, abs=0.5)


def score_sequences() -> st.SearchStrategy[list[float]]:
    """One to four uniform Predict scores in [0, 10], one per step."""
    return st.lists(st.floats(min_value=0.0, max_value=10.0), min_size=1, max_size=4)


@settings(max_examples=25, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(score_sequences())
def test_fusion_stays_within_the_scores_seen(room_pano, center_pose, seq: list[float]) -> None:
    # A weighted average never leaves the hull of what was averaged.
    scan = scan_panorama(room_pano, center_pose)
    vm = ValueMap()
    for s in seq:
        vm.update(center_pose, scan, [s] * 6)
    read = vm.read(center_pose, scan)
    assert np.all(read >= min(seq) - 1e-4) and np.all(read <= max(seq) + 1e-4)


def test_scan_from_another_pose_is_rejected(room_pano, center_pose) -> None:
    scan = scan_panorama(room_pano, center_pose)
    with pytest.raises(ValueError, match="scan was taken at"):
        ValueMap().update(Pose(1.0, 0.0), scan, [5.0] * 6)
