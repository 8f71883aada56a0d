"""Honesty: the simulated VLM reads only the views it is handed, and never the simulator."""

from __future__ import annotations

import ast
import subprocess
import sys
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from vlm_synthetic import Patch, episode, make_panorama

from skillnav_core.state import Panorama, View
from skillnav_core.vlm import SimulatedVLM, SimVLMConfig, candidates_from_view, load_hints

ROOT = Path(__file__).resolve().parents[2]
VLM_DIR = ROOT / "skillnav_core" / "vlm"

#: What a view may offer the simulated VLM: its buffers, its camera, and the
#: helpers computed from those two alone.
VIEW_FIELDS = {
    "rgb", "depth", "segmentation", "labels", "intrinsics", "camera_to_world", "bearing",
    "max_depth", "position", "back_project", "points",
}  # fmt: skip


class RecordingLabels(Mapping[int, str]):
    """A labels mapping that records which ids were looked up."""

    def __init__(self, labels: Mapping[int, str]) -> None:
        self._labels = dict(labels)
        self.read: set[int] = set()

    def __getitem__(self, key: int) -> str:
        self.read.add(key)
        return self._labels[key]

    def __contains__(self, key: object) -> bool:
        if isinstance(key, int):
            self.read.add(key)
        return key in self._labels

    def __iter__(self) -> Iterator[int]:
        raise AssertionError("the VLM listed every label instead of reading the pixels' ids")

    def __len__(self) -> int:
        return len(self._labels)


class RecordingView:
    """Wraps a View and records every attribute read."""

    def __init__(self, view: View) -> None:
        object.__setattr__(self, "_view", view)
        object.__setattr__(self, "read", set())
        object.__setattr__(self, "labels_proxy", RecordingLabels(view.labels))

    def __getattr__(self, name: str) -> Any:
        self.read.add(name)
        if name == "labels":
            return self.labels_proxy
        return getattr(self._view, name)


class RecordingEpisode:
    """Wraps an EpisodeSpec and records every attribute read."""

    def __init__(self, spec: Any) -> None:
        self._spec = spec
        self.read: set[str] = set()

    def __getattr__(self, name: str) -> Any:
        self.read.add(name)
        return getattr(self._spec, name)


def test_simulated_vlm_reads_only_the_views_it_is_handed() -> None:
    pano = make_panorama(
        {
            0: [Patch("chair", 40, 100, 50, 110)],
            1: [Patch("stool", 40, 100, 50, 110)],
            2: [Patch("table", 60, 110, 0, 160), Patch("mystery", 10, 30, 10, 30)],
        },
        depth=6.0,
    )
    views = [RecordingView(v) for v in pano.views]
    spec = RecordingEpisode(episode(5))
    vlm = SimulatedVLM(SimVLMConfig(plan_recall=1.0, goal_recall=1.0))
    vlm.reset(spec, "chair", [h.text for h in load_hints("chair")])  # type: ignore[arg-type]
    for _ in range(2):
        vlm.predict(Panorama(tuple(views)), "chair")  # type: ignore[arg-type]
        for view in views:
            plan = vlm.plan(view, "chair", None)  # type: ignore[arg-type]
            vlm.goal(view, "chair")  # type: ignore[arg-type]
            vlm.act(view, candidates_from_view(view._view), plan.subgoal)  # type: ignore[arg-type]

    assert spec.read <= {"seed"}, spec.read
    for raw, view in zip(pano.views, views, strict=True):
        assert view.read <= VIEW_FIELDS, view.read - VIEW_FIELDS
        # Only the ids that occur in the view's own segmentation were looked up.
        present = set(raw.segmentation.ravel().tolist()) if raw.segmentation is not None else set()
        assert view.labels_proxy.read <= present


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_vlm_package_imports_no_simulator_or_map() -> None:
    forbidden = ("skillnav_core.sim", "skillnav_core.mapping", "skillnav_core.agent",
                 "skillnav_core.eval", "pybullet")  # fmt: skip
    for path in VLM_DIR.rglob("*.py"):
        for module in _imported_modules(path):
            assert not module.startswith(forbidden), f"{path.name} imports {module}"


def test_importing_vlm_loads_no_simulator_module() -> None:
    code = (
        "import sys, skillnav_core.vlm, skillnav_core.vlm.plugin\n"
        "bad = [m for m in sys.modules if m.startswith(('skillnav_core.sim', "
        "'skillnav_core.mapping', 'pybullet'))]\n"
        "print(bad)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True,
        env={"PYTHONPATH": str(ROOT), "PATH": ""},
    )  # fmt: skip
    assert out.stdout.strip() == "[]", out.stdout + out.stderr
