"""A top-down picture of one episode, drawn after the run from its logs and the scene.

What is drawn, and where it comes from:

* the house plan (rooms, walls, doorways, furniture): ground truth, rebuilt
  from ``scene``/``scene_seed`` and drawn by :func:`skillnav_core.sim.top_down`;
* the target's instances and their success region (where STOP would have
  succeeded): ground truth, from :class:`skillnav_core.sim.GroundTruth`;
* the trajectory, the anchors, the chosen heading and the refined direction
  scores of each step (ticks, length proportional to the score): the step log;
* directions a skill set to 0 (blocked/failed) and the refinement trace of
  the steps where a skill fired: the step log's ``trace``.

The agent's own occupancy and value maps are *not* drawn: they are built
from the views, which the logs do not keep, so they cannot be replayed
honestly. The per-step score ticks stand in for the value map.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from skillnav_core.report.merge import EPISODES_FILE, STEPS_DIR, ReportError, read_jsonl
from skillnav_core.report.plots import png_bytes, pyplot
from skillnav_core.state import direction_bearings

__all__ = [
    "PLAN_MARGIN",
    "PLAN_SCALE",
    "episode_picture",
    "load_ground_truth",
    "plan_extent",
    "render_episode",
    "short_trace_label",
    "trace_label",
]

#: ``skillnav_core.sim.top_down`` draws the plan with this margin (m) around the rooms.
PLAN_MARGIN = 0.6
#: Pixels per metre asked of ``top_down``.
PLAN_SCALE = 60.0
_TICK = 0.42  # m: the length of a direction tick at the episode's highest score
_NEAR_POSE_LABELS = 5  # trace labels drawn on the map; the side panel lists all of them
_PANEL_LINES = 34
_TIER_RANK = {"override": 0, "boost": 1, "soft": 2}


def load_ground_truth(
    scene: str, scene_seed: int, generators: Mapping[str, Callable[[int], Any]] | None = None
) -> Any:
    """The :class:`~skillnav_core.sim.GroundTruth` of a scene, built from its generator.

    Built-in generators are found directly; a plugin's generator is looked up
    in the plugin registry.
    """
    from skillnav_core.sim import BUILTIN_GENERATORS, GroundTruth

    known = dict(BUILTIN_GENERATORS if generators is None else generators)
    if scene not in known and generators is None:
        from skillnav_core.registry import get_registry

        registry = get_registry()
        if scene in registry.names("scene"):
            known[scene] = registry.scene(scene)
    if scene not in known:
        raise ReportError(f"cannot rebuild scene {scene!r}: no such scene generator installed")
    return GroundTruth(known[scene](int(scene_seed)))


def plan_extent(layout: Any, height_px: int, width_px: int) -> tuple[float, float, float, float]:
    """World ``(left, right, bottom, top)`` of the plan part of a ``top_down`` image.

    Mirrors the pixel mapping of :func:`skillnav_core.sim.top_down` (x to the
    right from ``x0 - margin``, y up from ``y0 - margin`` over ``height_px``
    rows), so the overlay can be drawn in metres.
    """
    bx0, by0, _, _ = layout.bounds
    left, bottom = bx0 - PLAN_MARGIN, by0 - PLAN_MARGIN
    return left, left + width_px / PLAN_SCALE, bottom, bottom + height_px / PLAN_SCALE


def _plan_images(layout: Any) -> tuple[np.ndarray, np.ndarray, tuple[float, float, float, float]]:
    """The plan (RGB) with its world extent, and the category legend panel beside it."""
    from skillnav_core.sim import top_down

    img = top_down(layout, scale=PLAN_SCALE)[:, :, ::-1]  # OpenCV draws BGR
    bx0, by0, bx1, by1 = layout.bounds
    w = int((bx1 - bx0 + 2 * PLAN_MARGIN) * PLAN_SCALE)
    h = int((by1 - by0 + 2 * PLAN_MARGIN) * PLAN_SCALE)
    plan, legend = img[:h, :w], img[:, w:]
    ink = np.where((legend < 235).any(axis=(1, 2)))[0]
    if ink.size:  # crop the legend's empty bottom
        legend = legend[: min(legend.shape[0], int(ink.max()) + 8)]
    return np.ascontiguousarray(plan), np.ascontiguousarray(legend), plan_extent(layout, h, w)


def trace_label(step: int, trace: Sequence[Mapping[str, Any]]) -> list[str]:
    """One line per fired skill: ``'t3 anti_stuck (override): d3 4.10→10.00, d4 …'``."""
    lines = []
    for tr in trace:
        if not tr.get("fired"):
            continue
        dirs = list(tr.get("directions") or [])
        before, after = list(tr.get("before") or []), list(tr.get("after") or [])
        parts = [
            f"d{d} {float(before[i]):.2f}→{float(after[i]):.2f}"
            if i < len(before) and i < len(after)
            else f"d{d}"
            for i, d in enumerate(dirs)
        ]
        disks = tr.get("disks") or []
        if disks:
            parts.append(f"{len(disks)} disk{'s' if len(disks) > 1 else ''}")
        lines.append(f"t{step} {tr.get('skill')} ({tr.get('tier')}): {', '.join(parts) or '-'}")
    return lines


def short_trace_label(step: int, trace: Sequence[Mapping[str, Any]], width: int = 2) -> str:
    """A compact label for the map: ``'t5 anti_stuck: d2→10, d3→0'``, strongest tier first."""
    fired = sorted(
        (tr for tr in trace if tr.get("fired")),
        key=lambda tr: _TIER_RANK.get(str(tr.get("tier")), 3),
    )
    lines = []
    for tr in fired[:2]:
        pairs = list(zip(tr.get("directions") or [], tr.get("after") or []))
        moves = ", ".join(f"d{d}→{float(a):.3g}" for d, a in pairs[:width])
        if len(pairs) > width:
            moves += ", …"
        if tr.get("disks"):
            moves = (moves + ", " if moves else "") + "disk"
        lines.append(f"{tr.get('skill')}: {moves or '-'}")
    if len(fired) > 2:
        lines.append(f"+{len(fired) - 2} more")
    return f"t{step} " + "\n".join(lines)


def _final_point(records: Sequence[Mapping[str, Any]]) -> tuple[float, float] | None:
    """Where the last move ended: the log keeps each step's start pose and the distance moved."""
    if not records:
        return None
    last = records[-1]
    action, moved = last.get("action"), last.get("moved")
    x, y = float(last["pose"][0]), float(last["pose"][1])
    if not isinstance(action, Mapping) or moved is None:
        return x, y
    b = float(action["bearing"])
    return x + float(moved) * math.cos(b), y + float(moved) * math.sin(b)


def episode_picture(
    line: Mapping[str, Any],
    records: Sequence[Mapping[str, Any]],
    ground_truth: Any,
    *,
    title: str | None = None,
) -> bytes:
    """The episode picture as PNG bytes (see the module docstring for its layers)."""
    plt = pyplot()
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    layout = ground_truth.layout
    category = str(line["category"])
    plan, legend_img, extent = _plan_images(layout)
    left, right, bottom, top = extent
    plan_w, plan_h = right - left, top - bottom
    fig_w = 15.0
    plan_in = fig_w * 0.64
    fig_h = max(6.0, plan_in * plan_h / plan_w + 1.6)
    fig = plt.figure(figsize=(fig_w, fig_h))
    grid = fig.add_gridspec(
        2, 2, width_ratios=[0.64, 0.36], height_ratios=[1, 1.4], wspace=0.04, hspace=0.05
    )
    ax = fig.add_subplot(grid[:, 0])
    ax.imshow(plan, extent=extent, interpolation="bilinear", zorder=0)

    # Ground truth: where STOP succeeds, and the target instances themselves.
    spec = ground_truth.spec
    mask = ground_truth.success_mask(category)
    overlay = np.zeros((*mask.shape, 4))
    overlay[mask] = (0.1, 0.75, 0.2, 0.33)
    ax.imshow(
        overlay,
        origin="lower",
        zorder=1,
        interpolation="nearest",
        extent=(spec.x0, spec.x0 + spec.cols * spec.res, spec.y0, spec.y0 + spec.rows * spec.res),
    )
    for obj in layout.instances(category):
        x0, y0, x1, y1 = obj.bounds_xy
        ax.add_patch(
            Rectangle(
                (x0 - 0.05, y0 - 0.05),
                x1 - x0 + 0.1,
                y1 - y0 + 0.1,
                fill=False,
                ec="#d0008c",
                lw=2.4,
                zorder=3,
            )
        )

    pts = np.array([[float(r["pose"][0]), float(r["pose"][1])] for r in records])
    end = _final_point(records)
    path = np.vstack([pts, [end]]) if end is not None and len(pts) else pts
    k = len(records[0]["refined"]) if records else 6
    bearings = direction_bearings(k)
    peak = max([max(r["refined"]) for r in records] + [1e-9])

    # Per-step refined scores as ticks (the value map is not in the logs); the heading in black.
    for r in records:
        x, y = float(r["pose"][0]), float(r["pose"][1])
        for d, score in enumerate(r["refined"]):
            length = _TICK * max(float(score), 0.0) / peak
            dx, dy = math.cos(bearings[d]), math.sin(bearings[d])
            chosen = d == r.get("heading")
            ax.plot(
                [x, x + length * dx],
                [y, y + length * dy],
                lw=2.2 if chosen else 1.1,
                color="#111" if chosen else "#3a7bd5",
                alpha=0.9,
                zorder=4,
                solid_capstyle="round",
            )
        for tr in r.get("trace") or []:
            for d, after in zip(tr.get("directions") or [], tr.get("after") or []):
                if abs(float(after)) < 1e-9:
                    # A bar across the direction reads as "blocked" (a red x is the plan's gap).
                    cx, cy = x + _TICK * math.cos(bearings[d]), y + _TICK * math.sin(bearings[d])
                    px, py = -math.sin(bearings[d]) * 0.12, math.cos(bearings[d]) * 0.12
                    ax.plot(
                        [cx - px, cx + px],
                        [cy - py, cy + py],
                        color="#e00000",
                        lw=3.2,
                        solid_capstyle="butt",
                        zorder=6,
                    )

    if len(path) > 1:
        segs = np.stack([path[:-1], path[1:]], axis=1)
        lc = LineCollection(list(segs), cmap="plasma", lw=2.6, zorder=5)
        lc.set_array(np.arange(len(segs), dtype=float))
        ax.add_collection(lc)
    if len(pts):
        ax.scatter(pts[:, 0], pts[:, 1], s=12, c="#222", zorder=6)
        every = 1 if len(pts) <= 20 else 5
        for r in records[::every]:
            ax.annotate(
                str(r["step"]),
                (r["pose"][0], r["pose"][1]),
                xytext=(3, -9),
                textcoords="offset points",
                fontsize=7,
                color="#222",
                zorder=7,
            )
        ax.plot(*pts[0], marker="o", ms=12, color="#00a000", mec="white", mew=1.5, zorder=8)
    if end is not None:
        stopped = any(r.get("action") == "STOP" for r in records)
        ax.plot(
            *end,
            marker="8" if stopped else "s",
            ms=12,
            color="#e00000" if stopped else "#555",
            mec="white",
            mew=1.5,
            zorder=8,
        )

    disks = {
        (round(float(dk["center"][0]), 2), round(float(dk["center"][1]), 2), float(dk["radius"]))
        for r in records
        for tr in r.get("trace") or []
        for dk in tr.get("disks") or []
    }
    for cx, cy, radius in disks:
        ax.add_patch(Circle((cx, cy), radius, fill=False, ec="#ff8c00", ls="--", lw=1.5, zorder=4))

    anchors = {
        tuple(round(float(v), 2) for v in r["anchor"][:2]) for r in records if r.get("anchor")
    }
    for a in anchors:
        ax.plot(*a, marker="*", ms=18, color="#ffc400", mec="#333", zorder=9)

    # Trace labels near their pose: the strongest tiers first, a few only, so the map stays legible.
    fired = [(r, trace_label(int(r["step"]), r.get("trace") or [])) for r in records]
    fired = [(r, lab) for r, lab in fired if lab]
    ranked = sorted(
        fired,
        key=lambda item: (
            min(_TIER_RANK.get(str(t.get("tier")), 3) for t in item[0]["trace"]),
            item[0]["step"],
        ),
    )[:_NEAR_POSE_LABELS]
    placed = sorted(ranked, key=lambda item: -float(item[0]["pose"][1]))
    for i, (r, _) in enumerate(placed):
        # Labels go towards the middle of the plan (so they stay inside it), stacked from the
        # top pose down, so their leader lines do not cross the path much.
        toward = -1.0 if float(r["pose"][0]) > (left + right) / 2 else 1.0
        dx = toward * (70 + 25 * (i % 2))
        dy = 80 - 160 * i / max(len(placed) - 1, 1) if len(placed) > 1 else 40
        ax.annotate(
            short_trace_label(int(r["step"]), r["trace"]),
            (r["pose"][0], r["pose"][1]),
            xytext=(dx, dy),
            textcoords="offset points",
            fontsize=7.5,
            zorder=10,
            ha="left" if dx >= 0 else "right",
            va="center",
            bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": "#777", "alpha": 0.92},
            arrowprops={"arrowstyle": "-", "color": "#444", "lw": 0.8},
        )

    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    outcome = str(line.get("outcome"))
    spl = float(line.get("spl") or 0.0)
    head = title or (
        f"{line['id']}: find {category} ({line['scene']} seed {line['scene_seed']}) — "
        f"{outcome.replace('_', ' ')}, SPL {spl:.2f}, {line.get('steps', len(records))} steps"
    )
    ax.set_title(head, fontsize=11, loc="left")
    handles = [
        Line2D([], [], marker="o", ls="", color="#00a000", ms=9, label="start"),
        Line2D([], [], marker="8", ls="", color="#e00000", ms=9, label="STOP"),
        Line2D([], [], marker="s", ls="", color="#555", ms=9, label="end (no STOP)"),
        Line2D([], [], color="#b5367a", lw=2.6, label="trajectory (dark → bright: step)"),
        Line2D([], [], color="#3a7bd5", lw=1.2, label="refined score per direction"),
        Line2D([], [], color="#111", lw=2.2, label="chosen heading"),
        Line2D([], [], color="#e00000", lw=3.2, label="direction set to 0 by a skill"),
        Circle((0, 0), 1, fill=False, ec="#ff8c00", ls="--", lw=1.5, label="boost disk"),
        Line2D([], [], marker="*", ls="", color="#ffc400", mec="#333", ms=13, label="anchor p*"),
        Rectangle((0, 0), 1, 1, fill=False, ec="#d0008c", lw=2.4, label=f"target: {category}"),
        Rectangle((0, 0), 1, 1, fc=(0.1, 0.75, 0.2, 0.33), label="success region (d_succ)"),
    ]
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.07),
        ncols=4,
        fontsize=8,
        frameon=False,
    )

    lax = fig.add_subplot(grid[0, 1])
    lax.imshow(legend_img, interpolation="bilinear")
    lax.set_axis_off()
    lax.set_anchor("NW")
    tax = fig.add_subplot(grid[1, 1])
    tax.set_axis_off()
    panel = _panel_text(line, records, [s for _, lab in fired for s in lab])
    tax.text(
        0.0,
        1.0,
        panel,
        va="top",
        ha="left",
        family="monospace",
        fontsize=7.2,
        transform=tax.transAxes,
    )
    return png_bytes(fig)


def _panel_text(
    line: Mapping[str, Any], records: Sequence[Mapping[str, Any]], trace_lines: Sequence[str]
) -> str:
    out = [
        f"outcome {line.get('outcome')}  success {line.get('success')}",
        f"geodesic start {line.get('geodesic_start', '-')} m, "
        f"end {line.get('geodesic_end', '-')} m",
        f"path {line.get('path_length', '-')} m, stuck {line.get('stuck_events', 0)}, "
        f"loops {line.get('loop_events', 0)}",
    ]
    if line.get("error"):
        out.append(f"error: {str(line['error'])[:60]}")
    if not records:
        out.append("(no step log for this episode)")
    out += ["", "refinement trace (steps where a skill fired):"]
    if not trace_lines:
        out.append("  none")
    shown = list(trace_lines[:_PANEL_LINES])
    out += [f"  {s if len(s) <= 58 else s[:57] + '…'}" for s in shown]
    if len(trace_lines) > len(shown):
        out.append(f"  … {len(trace_lines) - len(shown)} more in the step log")
    return "\n".join(out)


def render_episode(
    run_dir: str | Path,
    episode_id: str,
    out_png: str | Path,
    *,
    ground_truth: Any = None,
    generators: Mapping[str, Callable[[int], Any]] | None = None,
) -> Path:
    """Draw one episode of a run folder as a top-down PNG and return its path.

    ``ground_truth`` (a :class:`~skillnav_core.sim.GroundTruth` of the
    episode's scene) saves rebuilding the scene when many episodes of one
    house are drawn; without it the scene is regenerated from the episode's
    ``scene`` and ``scene_seed`` (``generators`` overrides the lookup).
    """
    run_dir = Path(run_dir)
    lines = [ln for ln in read_jsonl(run_dir / EPISODES_FILE) if str(ln["id"]) == episode_id]
    if not lines:
        raise ReportError(f"{run_dir}: no episode {episode_id!r} in {EPISODES_FILE}")
    line = lines[-1]
    steps = run_dir / STEPS_DIR / f"{episode_id}.jsonl"
    records = read_jsonl(steps) if steps.is_file() else []
    gt = ground_truth or load_ground_truth(str(line["scene"]), int(line["scene_seed"]), generators)
    out = Path(out_png)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(episode_picture(line, records, gt))
    return out
