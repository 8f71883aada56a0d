"""Benchmarks and episodes: sampling, configs, bad input, export and load."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from skillnav_core.sim import (
    TARGET_CATEGORIES,
    BenchmarkConfig,
    GroundTruth,
    World,
    episodes_hash,
    export_episodes,
    generate_house,
    load_episodes,
    resolve_episodes,
    sample_episodes,
)
from skillnav_core.state import EpisodeSpec

CONFIGS = Path(__file__).resolve().parents[2] / "configs" / "benchmark"


@pytest.fixture(scope="module")
def default_episodes() -> list[EpisodeSpec]:
    return sample_episodes(BenchmarkConfig(name="t", scene_seeds=[0, 1], episodes_per_scene=5))


def test_episodes_honour_the_distance_range(default_episodes: list[EpisodeSpec]) -> None:
    assert len(default_episodes) == 10
    gts = {s: GroundTruth(generate_house(s)) for s in (0, 1)}
    for ep in default_episodes:
        gt = gts[ep.scene_seed]
        assert ep.target in gt.targets_present
        assert 2.0 <= gt.geodesic(ep.start.xy, ep.target) <= 15.0
        assert not gt.is_success(ep.start.xy, ep.target)
        assert ep.max_steps == 40


def test_narrow_range_is_honoured() -> None:
    cfg = BenchmarkConfig(
        name="t", scene_seeds=[4], episodes_per_scene=6, distance_range=(3.0, 4.0)
    )
    gt = GroundTruth(generate_house(4))
    for ep in sample_episodes(cfg):
        assert 3.0 <= gt.geodesic(ep.start.xy, ep.target) <= 4.0


def test_sampling_is_deterministic_with_readable_ids(default_episodes: list[EpisodeSpec]) -> None:
    again = sample_episodes(BenchmarkConfig(name="other", scene_seeds=[0, 1], episodes_per_scene=5))
    assert again == default_episodes
    assert [e.id for e in default_episodes[:2]] == ["houses-0000-00", "houses-0000-01"]
    assert len({e.id for e in default_episodes}) == len(default_episodes)
    assert len({e.seed for e in default_episodes}) == len(default_episodes)
    # A scene's episodes ask for different targets before any repeats.
    first = [e.target for e in default_episodes if e.scene_seed == 0]
    assert len(set(first)) == min(5, len(GroundTruth(generate_house(0)).targets_present))


def test_starts_are_free_in_the_world(default_episodes: list[EpisodeSpec]) -> None:
    with World() as world:
        for ep in default_episodes:
            obs = world.reset(ep)
            assert obs.pose == ep.start and obs.step == 0


@pytest.mark.parametrize(
    ("name", "seeds", "count"),
    [
        ("houses_val", list(range(20)), 100),
        ("houses_test", list(range(1000, 1040)), 200),
        ("default", [0, 1], 10),
    ],
)
def test_benchmark_configs(name: str, seeds: list[int], count: int) -> None:
    data = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())
    cfg = BenchmarkConfig.model_validate(data)
    assert cfg.name == name and cfg.scene_seeds == seeds
    assert len(cfg.scene_seeds) * cfg.episodes_per_scene == count
    assert cfg.distance_range == (2.0, 15.0) and cfg.max_steps == 40 and cfg.generator == "houses"


def test_default_is_a_slice_of_val(default_episodes: list[EpisodeSpec]) -> None:
    val = BenchmarkConfig.model_validate(yaml.safe_load((CONFIGS / "houses_val.yaml").read_text()))
    sliced = BenchmarkConfig(**{**val.model_dump(), "scene_seeds": val.scene_seeds[:2]})
    assert sample_episodes(sliced) == default_episodes


def test_unknown_generator() -> None:
    with pytest.raises(ValueError, match="unknown scene generator 'castles'.*houses"):
        sample_episodes(BenchmarkConfig(generator="castles", scene_seeds=[0]))


def test_unknown_category() -> None:
    with pytest.raises(ValueError, match="couch"):
        BenchmarkConfig(scene_seeds=[0], categories=["couch"])


def test_impossible_distance_range() -> None:
    with pytest.raises(ValueError, match=r"distance_range \[60.0, 70.0\].*houses/0"):
        sample_episodes(BenchmarkConfig(scene_seeds=[0], distance_range=(60.0, 70.0)))
    with pytest.raises(ValueError, match="distance_range"):
        BenchmarkConfig(scene_seeds=[0], distance_range=(5.0, 2.0))


def test_category_restriction() -> None:
    eps = sample_episodes(
        BenchmarkConfig(scene_seeds=[0, 1], episodes_per_scene=3, categories=["toilet"])
    )
    assert {e.target for e in eps} == {"toilet"}
    assert set(TARGET_CATEGORIES) >= {e.target for e in eps}


def test_export_load_round_trip(tmp_path: Path, default_episodes: list[EpisodeSpec]) -> None:
    cfg = BenchmarkConfig(name="t", scene_seeds=[0, 1], episodes_per_scene=5)
    path = tmp_path / "eps.json"
    digest = export_episodes(cfg, path, default_episodes)
    payload = json.loads(path.read_text())
    assert payload["version"] == 1 and payload["sha256"] == digest == episodes_hash(
        default_episodes
    )
    assert load_episodes(path) == default_episodes
    from_file = BenchmarkConfig(name="t", scene_seeds=[0], episodes_file=str(path))
    assert resolve_episodes(from_file) == default_episodes


def test_load_rejects_tampering_and_other_versions(
    tmp_path: Path, default_episodes: list[EpisodeSpec]
) -> None:
    cfg = BenchmarkConfig(name="t", scene_seeds=[0, 1], episodes_per_scene=5)
    path = tmp_path / "eps.json"
    export_episodes(cfg, path, default_episodes)
    payload = json.loads(path.read_text())
    payload["episodes"][0]["start"]["x"] += 0.5
    path.write_text(json.dumps(payload))
    with pytest.raises(ValueError, match="was modified"):
        load_episodes(path)
    payload["version"] = 99
    path.write_text(json.dumps(payload))
    with pytest.raises(ValueError, match="version 99"):
        load_episodes(path)
    path.write_text("not json")
    with pytest.raises(ValueError, match="JSON"):
        load_episodes(path)
