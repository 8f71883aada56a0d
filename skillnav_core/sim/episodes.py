"""Benchmarks: which scenes, how many episodes, and the episodes themselves.

:func:`sample_episodes` draws, for each scene seed, ``episodes_per_scene``
episodes whose start is a navigable cell (with a little extra clearance)
at a geodesic distance within ``distance_range`` from the target category's
success cells. Targets cycle through the categories present in a shuffled
order, so a scene's episodes ask for different things. Draws depend only on
``(generator, scene seed, distance range)``, not on the benchmark's name,
so a short benchmark over the first seeds of another holds the same
episodes.

:func:`export_episodes` writes them to versioned JSON with a sha256 of the
episode list; :func:`load_episodes` verifies format, version and hash.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from skillnav_core.sim.categories import TARGET_CATEGORIES, check_category
from skillnav_core.sim.generators import get_generator
from skillnav_core.sim.geodesic import AGENT_RADIUS, GroundTruth
from skillnav_core.sim.layout import Layout
from skillnav_core.sim.rng import Rng
from skillnav_core.state import EpisodeSpec, Pose

__all__ = [
    "EPISODES_FORMAT",
    "EPISODES_VERSION",
    "BenchmarkConfig",
    "episode_from_dict",
    "episode_to_dict",
    "episodes_hash",
    "export_episodes",
    "load_episodes",
    "resolve_episodes",
    "sample_episodes",
]

EPISODES_FORMAT = "skillnav-episodes"
EPISODES_VERSION = 1
START_MARGIN = 0.05  # extra clearance (m) beyond the body radius at a start


class BenchmarkConfig(BaseModel):
    """One benchmark (a Hydra ``benchmark`` config group entry).

    ``categories`` optionally restricts the targets (default: all six).
    With ``episodes_file`` the episodes are read from that file instead of
    being sampled (see :func:`resolve_episodes`).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str = "houses"
    generator: str = "houses"
    scene_seeds: list[int] = Field(min_length=1)
    episodes_per_scene: int = Field(5, ge=1)
    distance_range: tuple[float, float] = (2.0, 15.0)
    max_steps: int = Field(40, ge=1)
    episodes_file: str | None = None
    categories: list[str] | None = None

    @field_validator("distance_range")
    @classmethod
    def _ordered(cls, value: tuple[float, float]) -> tuple[float, float]:
        lo, hi = value
        if not (0.0 <= lo < hi and math.isfinite(hi)):
            raise ValueError(f"distance_range must satisfy 0 <= low < high < inf, got [{lo}, {hi}]")
        return value

    @field_validator("categories")
    @classmethod
    def _known(cls, value: list[str] | None) -> list[str] | None:
        if value is not None:
            if not value:
                raise ValueError("categories, when given, must name at least one target")
            for c in value:
                check_category(c, TARGET_CATEGORIES)
        return value

    @model_validator(mode="after")
    def _unique_seeds(self) -> BenchmarkConfig:
        if len(set(self.scene_seeds)) != len(self.scene_seeds):
            raise ValueError("scene_seeds contains duplicates (episode ids would collide)")
        return self

    @property
    def targets(self) -> tuple[str, ...]:
        """The target categories episodes may ask for."""
        return tuple(self.categories) if self.categories else TARGET_CATEGORIES


def _episode_seed(episode_id: str) -> int:
    return int(hashlib.sha256(episode_id.encode()).hexdigest()[:8], 16) & 0x7FFFFFFF


def _scene_episodes(cfg: BenchmarkConfig, layout: Layout, seed: int) -> list[EpisodeSpec]:
    gt = GroundTruth(layout)
    lo, hi = cfg.distance_range
    present = [c for c in cfg.targets if c in gt.targets_present]
    if not present:
        raise ValueError(
            f"categories: none of {list(cfg.targets)} is present in scene {cfg.generator}/{seed} "
            f"(it has {list(gt.targets_present)})"
        )
    roomy = gt.clearance >= AGENT_RADIUS + START_MARGIN
    candidates: dict[str, np.ndarray] = {}
    farthest = 0.0
    for cat in present:
        field = gt.field(cat)
        finite = field[np.isfinite(field) & roomy]
        farthest = max(farthest, float(finite.max()) if finite.size else 0.0)
        ok = roomy & (field >= lo) & (field <= hi) & ~gt.success_mask(cat)
        if ok.any():
            candidates[cat] = np.flatnonzero(ok)
    if not candidates:
        raise ValueError(
            f"distance_range [{lo}, {hi}] m: no start in scene {cfg.generator}/{seed} lies within "
            f"it for any of {present} (geodesic distances there reach {farthest:.2f} m at most)"
        )
    rng = Rng(f"episodes/{cfg.generator}/{seed}/{lo:g}/{hi:g}")
    cats = [c for c in present if c in candidates]
    order: list[str] = []
    out = []
    for i in range(cfg.episodes_per_scene):
        if not order:
            order = rng.shuffled(cats)
        cat = order.pop(0)
        cells = candidates[cat]
        flat = int(cells[rng.integer(0, len(cells) - 1)])
        x, y = gt.spec.cell_center(*divmod(flat, gt.spec.cols))
        yaw = rng.uniform(-math.pi, math.pi)
        eid = f"{cfg.generator}-{seed:04d}-{i:02d}"
        start = Pose(round(x, 4), round(y, 4), round(yaw, 4))
        out.append(
            EpisodeSpec(eid, cfg.generator, seed, cat, start, _episode_seed(eid), cfg.max_steps)
        )
    return out


def sample_episodes(
    cfg: BenchmarkConfig, generators: Mapping[str, Callable[[int], Layout]] | None = None
) -> list[EpisodeSpec]:
    """The benchmark's episodes, deterministic in the config (ids like ``houses-0003-02``)."""
    generate = get_generator(cfg.generator, generators)
    episodes: list[EpisodeSpec] = []
    for seed in cfg.scene_seeds:
        episodes += _scene_episodes(cfg, generate(int(seed)), int(seed))
    return episodes


def episode_to_dict(ep: EpisodeSpec) -> dict[str, Any]:
    """JSON form of one episode."""
    return {
        "id": ep.id,
        "scene": ep.scene,
        "scene_seed": ep.scene_seed,
        "target": ep.target,
        "start": {"x": ep.start.x, "y": ep.start.y, "yaw": ep.start.yaw},
        "seed": ep.seed,
        "max_steps": ep.max_steps,
    }


def episode_from_dict(data: Mapping[str, Any]) -> EpisodeSpec:
    """Inverse of :func:`episode_to_dict`."""
    s = data["start"]
    return EpisodeSpec(
        id=str(data["id"]),
        scene=str(data["scene"]),
        scene_seed=int(data["scene_seed"]),
        target=check_category(str(data["target"]), TARGET_CATEGORIES),
        start=Pose(float(s["x"]), float(s["y"]), float(s["yaw"])),
        seed=int(data["seed"]),
        max_steps=int(data["max_steps"]),
    )


def episodes_hash(episodes: Sequence[EpisodeSpec]) -> str:
    """sha256 of the canonical JSON of an episode list (what results record)."""
    text = json.dumps([episode_to_dict(e) for e in episodes], sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def export_episodes(
    cfg: BenchmarkConfig,
    path: str | Path,
    episodes: Sequence[EpisodeSpec] | None = None,
    generators: Mapping[str, Callable[[int], Layout]] | None = None,
) -> str:
    """Write the benchmark's episodes as versioned JSON; returns their sha256."""
    eps = list(sample_episodes(cfg, generators) if episodes is None else episodes)
    digest = episodes_hash(eps)
    payload = {
        "format": EPISODES_FORMAT,
        "version": EPISODES_VERSION,
        "benchmark": cfg.name,
        "config": cfg.model_dump(mode="json"),
        "count": len(eps),
        "sha256": digest,
        "episodes": [episode_to_dict(e) for e in eps],
    }
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(json.dumps(payload, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    return digest


def load_episodes(path: str | Path) -> list[EpisodeSpec]:
    """Read an episodes file, checking its format, version and content hash."""
    source = Path(path)
    try:
        payload = json.loads(source.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"episodes file {source}: cannot be read as JSON ({exc})") from exc
    if not isinstance(payload, dict) or payload.get("format") != EPISODES_FORMAT:
        raise ValueError(f"episodes file {source}: not a {EPISODES_FORMAT!r} file")
    if payload.get("version") != EPISODES_VERSION:
        raise ValueError(
            f"episodes file {source}: format version {payload.get('version')!r} is not supported "
            f"(this code reads version {EPISODES_VERSION})"
        )
    try:
        episodes = [episode_from_dict(e) for e in payload["episodes"]]
    except (KeyError, TypeError, ValueError) as exc:
        raise ValueError(f"episodes file {source}: malformed episode ({exc})") from exc
    digest = episodes_hash(episodes)
    if digest != payload.get("sha256"):
        raise ValueError(
            f"episodes file {source}: content hash {digest} does not match the recorded "
            f"{payload.get('sha256')}; the file was modified"
        )
    return episodes


def resolve_episodes(
    cfg: BenchmarkConfig, generators: Mapping[str, Callable[[int], Layout]] | None = None
) -> list[EpisodeSpec]:
    """The episodes from ``cfg.episodes_file`` if set, else freshly sampled."""
    if cfg.episodes_file:
        return load_episodes(cfg.episodes_file)
    return sample_episodes(cfg, generators)
