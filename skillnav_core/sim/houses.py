"""The built-in ``houses`` generator: a furnished house from an integer seed.

A house is 3 to 8 rectangular rooms (40 to 150 m^2 in all), either a row of
rooms on each side of a hallway or a recursive split of one rectangle.
Doorways (0.9 to 1.1 m) follow a random spanning tree of the rooms that share
enough wall, plus a few extra doors that close loops, so every room is
reachable. Each room type then gets furniture by simple priors (see
``_FURNISH``), placed against walls or in the open without blocking the
doorways, plus a low "trap": clutter left a body-width-too-narrow gap from a
wall.

Every attempt draws from ``Rng(f"houses/{seed}/{attempt}")``. An attempt whose
layout fails :func:`~skillnav_core.sim.validate.check_layout` is retried, at
most :data:`MAX_ATTEMPTS` times, and then :func:`fallback_house` (a fixed plan
that always passes) is used, so no seed is ever rejected.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from skillnav_core.sim import objects
from skillnav_core.sim.grid import GridSpec, navigable_mask, rasterize_parts
from skillnav_core.sim.layout import AGENT_BODY_Z, Door, Layout, Part, Room, SceneObject
from skillnav_core.sim.objects import Model
from skillnav_core.sim.rng import Rng

__all__ = ["MAX_ATTEMPTS", "fallback_house", "generate_house"]

MAX_ATTEMPTS = 12
WALL_HEIGHT = 2.5
WALL_T = 0.1
DOOR_TOP = 2.05
MIN_SIDE = 2.2
SNAP = 0.05
_AGENT_RADIUS = 0.18
_RES = 0.05

FLOOR_COLORS: dict[str, tuple[float, float, float]] = {
    "bedroom": (0.78, 0.7, 0.6),
    "bathroom": (0.72, 0.8, 0.84),
    "living_room": (0.6, 0.45, 0.3),
    "kitchen": (0.82, 0.82, 0.78),
    "office": (0.48, 0.38, 0.3),
    "hallway": (0.62, 0.6, 0.56),
}
Rect = tuple[float, float, float, float]


def _snap(v: float) -> float:
    return round(round(v / SNAP) * SNAP, 3)


# --------------------------------------------------------------------------
# Floor plan
# --------------------------------------------------------------------------
def _split(total: float, n: int, rng: Rng) -> list[float] | None:
    """``n`` widths summing to ``total``, each at least MIN_SIDE (snapped)."""
    if total < n * MIN_SIDE:
        return None
    weights = [rng.uniform(0.8, 1.25) for _ in range(n)]
    spare = total - n * MIN_SIDE
    widths = [MIN_SIDE + spare * w / sum(weights) for w in weights]
    cuts = [_snap(sum(widths[: k + 1])) for k in range(n - 1)]
    edges = [0.0, *cuts, total]
    out = [round(b - a, 3) for a, b in itertools.pairwise(edges)]
    return out if min(out) >= MIN_SIDE - 1e-6 else None


def _hallway_plan(n: int, rng: Rng) -> list[tuple[Rect, str | None]] | None:
    top = (n - 1 + 1) // 2
    bottom = n - 1 - top
    width = _snap(sum(rng.uniform(2.5, 4.0) for _ in range(top)))
    d_bot, d_top, hall = (
        _snap(rng.uniform(2.6, 4.0)),
        _snap(rng.uniform(2.6, 4.0)),
        _snap(rng.uniform(1.3, 1.7)),
    )
    if not 40.0 <= width * (d_bot + d_top + hall) <= 150.0:
        return None
    rooms: list[tuple[Rect, str | None]] = [((0.0, d_bot, width, d_bot + hall), "hallway")]
    for count, y0, y1 in ((bottom, 0.0, d_bot), (top, d_bot + hall, d_bot + hall + d_top)):
        widths = _split(width, count, rng)
        if widths is None:
            return None
        x = 0.0
        for w in widths:
            rooms.append(((round(x, 3), round(y0, 3), round(x + w, 3), round(y1, 3)), None))
            x += w
    return rooms


def _split_plan(n: int, rng: Rng) -> list[tuple[Rect, str | None]] | None:
    area = min(150.0, max(40.0, n * rng.uniform(11.0, 17.0)))
    aspect = rng.uniform(1.0, 1.6)
    w = _snap(math.sqrt(area * aspect))
    h = _snap(area / w)
    if not 40.0 <= w * h <= 150.0:
        return None
    rects: list[Rect] = [(0.0, 0.0, w, h)]
    while len(rects) < n:
        options = [r for r in rects if max(r[2] - r[0], r[3] - r[1]) >= 2 * MIN_SIDE]
        if not options:
            return None
        r = max(options, key=lambda q: ((q[2] - q[0]) * (q[3] - q[1]), q))
        rects.remove(r)
        x0, y0, x1, y1 = r
        along_x = (x1 - x0) >= (y1 - y0)
        lo, hi = (x0, x1) if along_x else (y0, y1)
        cut = min(
            max(_snap(lo + rng.uniform(0.36, 0.64) * (hi - lo)), lo + MIN_SIDE), hi - MIN_SIDE
        )
        if along_x:
            rects += [(x0, y0, cut, y1), (cut, y0, x1, y1)]
        else:
            rects += [(x0, y0, x1, cut), (x0, cut, x1, y1)]
    return [(r, None) for r in sorted(rects)]


def _assign_types(plan: list[tuple[Rect, str | None]], rng: Rng) -> list[str]:
    """Largest free room: living room; smallest: bathroom; then bedroom, kitchen, ..."""
    types: list[str] = [t or "" for _, t in plan]
    free = sorted(
        (i for i, t in enumerate(types) if not t),
        key=lambda i: (-(plan[i][0][2] - plan[i][0][0]) * (plan[i][0][3] - plan[i][0][1]), i),
    )
    order = ["living_room", "bedroom", "kitchen"]
    types[free[-1]] = "bathroom"
    for rank, i in enumerate(free[:-1]):
        types[i] = order[rank] if rank < len(order) else rng.choice(("bedroom", "office"))
    return types


def _shared_edge(a: Room, b: Room) -> tuple[str, float, float, float] | None:
    """The wall two rooms share, as (axis, line, lo, hi), or None."""
    for ax0, ax1, bx0, bx1, lo_a, hi_a, lo_b, hi_b, axis in (
        (a.x0, a.x1, b.x0, b.x1, a.y0, a.y1, b.y0, b.y1, "y"),
        (a.y0, a.y1, b.y0, b.y1, a.x0, a.x1, b.x0, b.x1, "x"),
    ):
        for line in (ax1,) if abs(ax1 - bx0) < 1e-6 else (ax0,) if abs(ax0 - bx1) < 1e-6 else ():
            lo, hi = max(lo_a, lo_b), min(hi_a, hi_b)
            if hi - lo >= 1.7:
                return axis, line, lo, hi
    return None


def _doors(rooms: list[Room], rng: Rng) -> list[Door] | None:
    edges = {}
    for a in rooms:
        for b in rooms:
            if a.index < b.index and (edge := _shared_edge(a, b)) is not None:
                edges[(a.index, b.index)] = edge
    hub = next((r.index for r in rooms if r.type == "hallway"), None)
    if hub is None:
        hub = next(r.index for r in rooms if r.type == "living_room")
    seen, chosen = {hub}, []
    while len(seen) < len(rooms):
        frontier = [k for k in sorted(edges) if (k[0] in seen) != (k[1] in seen)]
        if not frontier:
            return None
        # A bathroom should be a leaf: never walk through one if anything else works.
        through_ok = [
            k for k in frontier if rooms[k[0] if k[0] in seen else k[1]].type != "bathroom"
        ]
        key = rng.choice(through_ok or frontier)
        chosen.append(key)
        seen |= set(key)
    for key in sorted(edges):
        is_bath = "bathroom" in (rooms[key[0]].type, rooms[key[1]].type)
        if key not in chosen and not is_bath and rng.chance(0.3):
            chosen.append(key)
    doors = []
    for ia, ib in chosen:
        axis, line, lo, hi = edges[(ia, ib)]
        width = round(rng.uniform(0.9, 1.1), 2)
        c = _snap(rng.uniform(lo + 0.3 + width / 2, hi - 0.3 - width / 2))
        x, y = (line, c) if axis == "y" else (c, line)
        doors.append(Door(ia, ib, x, y, "y" if axis == "y" else "x", width))
    return doors


def _union(intervals: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    for lo, hi in sorted(intervals):
        if out and lo <= out[-1][1] + 1e-6:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, hi))
    return out


def wall_parts(
    rooms: Sequence[Room], doors: Sequence[Door], color: tuple[float, float, float]
) -> list[Part]:
    """Wall boxes along every room edge of axis-aligned rooms, with the doorways cut out."""
    lines: dict[tuple[str, float], list[tuple[float, float]]] = {}
    for r in rooms:
        lines.setdefault(("x", r.y0), []).append((r.x0, r.x1))
        lines.setdefault(("x", r.y1), []).append((r.x0, r.x1))
        lines.setdefault(("y", r.x0), []).append((r.y0, r.y1))
        lines.setdefault(("y", r.x1), []).append((r.y0, r.y1))
    parts = []
    for (axis, line), spans in sorted(lines.items()):
        cuts = sorted(
            (d.x if axis == "x" else d.y, d.width)
            for d in doors
            if d.axis == axis and abs((d.y if axis == "x" else d.x) - line) < 1e-6
        )
        for lo, hi in _union(spans):
            # Corner ends reach half a thickness further so that walls close; door edges do not.
            pieces: list[tuple[float, float]] = []
            start = lo - WALL_T / 2
            for c, w in cuts:
                if lo < c < hi:
                    pieces.append((start, c - w / 2))
                    start = c + w / 2
            pieces.append((start, hi + WALL_T / 2))
            for a, b in pieces:
                if b - a < 0.02:
                    continue
                mid = (a + b) / 2
                center = (
                    (mid, line, WALL_HEIGHT / 2) if axis == "x" else (line, mid, WALL_HEIGHT / 2)
                )
                size = (b - a, WALL_T, WALL_HEIGHT) if axis == "x" else (WALL_T, b - a, WALL_HEIGHT)
                parts.append(Part.make("box", center, size, color))
    return parts


# --------------------------------------------------------------------------
# Furniture
# --------------------------------------------------------------------------
Box3 = tuple[float, float, float, float, float, float]


@dataclass
class _Furnisher:
    """Places models in one room without overlap, blocking doorways, or cutting it in two."""

    room: Room
    rng: Rng
    keepout: list[Box3]
    door_points: list[tuple[float, float]]
    next_id: Callable[[], int]
    placed: list[tuple[Box3, SceneObject]] = field(default_factory=list)

    def __post_init__(self) -> None:
        r = self.room
        self.inner = (r.x0 + WALL_T / 2, r.y0 + WALL_T / 2, r.x1 - WALL_T / 2, r.y1 - WALL_T / 2)
        self.spec = GridSpec(
            r.x0 - 0.2,
            r.y0 - 0.2,
            _RES,
            int((r.y1 - r.y0 + 0.4) / _RES) + 1,
            int((r.x1 - r.x0 + 0.4) / _RES) + 1,
        )
        gx, gy = self.spec.centers()
        ix0, iy0, ix1, iy1 = self.inner
        inside = (gx > ix0) & (gx < ix1) & (gy > iy0) & (gy < iy1)
        # Doorway cells count as floor so the room's door points see each other.
        for x, y in self.door_points:
            inside |= (np.abs(gx - x) < 0.45) & (np.abs(gy - y) < 0.45) & ~inside
        self.blocked: NDArray[np.bool_] = ~inside
        self.base_area = int(navigable_mask(self.blocked, _RES, _AGENT_RADIUS).sum())

    # -- geometry ------------------------------------------------------------
    def _box3(self, model: Model, x: float, y: float, yaw: float, z: float) -> Box3:
        quarter = round(yaw / (math.pi / 2)) % 2 == 1
        hx, hy = (
            (model.width / 2, model.depth / 2) if quarter else (model.depth / 2, model.width / 2)
        )
        return (x - hx, y - hy, z + model.bottom, x + hx, y + hy, z + model.height)

    def _free(self, b: Box3, gap: float) -> bool:
        ix0, iy0, ix1, iy1 = self.inner
        if b[0] < ix0 - 1e-6 or b[1] < iy0 - 1e-6 or b[3] > ix1 + 1e-6 or b[4] > iy1 + 1e-6:
            return False
        others = [k for k in self.keepout] + [p for p, _ in self.placed]
        for o in others:
            if (
                b[0] < o[3] + gap
                and o[0] < b[3] + gap
                and b[1] < o[4] + gap
                and o[1] < b[4] + gap
                and b[2] < o[5]
                and o[2] < b[5]
            ):
                return False
        return True

    def _connected(self, blocked: NDArray[np.bool_]) -> bool:
        import cv2

        nav = navigable_mask(blocked, _RES, _AGENT_RADIUS)
        _, labels = cv2.connectedComponents(nav.astype(np.uint8), connectivity=8)
        ids = set()
        for x, y in self.door_points:
            i, j = self.spec.to_cell(x, y)
            window = labels[max(i - 2, 0) : i + 3, max(j - 2, 0) : j + 3]
            hit = window[window > 0]
            if hit.size == 0:
                return False
            ids.add(int(np.bincount(hit).argmax()))
        if len(ids) != 1:
            return False
        main = ids.pop()
        # Keep most of the room usable: a pocket behind furniture is fine, a walled-off half is not.
        return bool((labels == main).sum() >= 0.55 * self.base_area)

    def put(
        self, model: Model, x: float, y: float, yaw: float, z: float = 0.0, gap: float = 0.08
    ) -> SceneObject | None:
        """Place ``model`` if it fits here and keeps the room connected."""
        b = self._box3(model, x, y, yaw, z)
        if not self._free(b, gap):
            return None
        obj = model.place(-1, self.room.index, x, y, yaw, z)
        z0, z1 = AGENT_BODY_Z
        low = [p for p in obj.parts if p.z_range[0] < z1 and p.z_range[1] > z0]
        blocked = self.blocked | rasterize_parts(self.spec, low).astype(bool)
        if not self._connected(blocked):
            return None
        self.blocked = blocked
        obj = SceneObject(self.next_id(), obj.category, obj.room, obj.parts)
        self.placed.append((b, obj))
        return obj

    # -- placement strategies -------------------------------------------------
    def side(self, s: int) -> tuple[float, float, float, float, float]:
        """Wall ``s`` (0 south, 1 east, 2 north, 3 west): line, lo, hi, inward yaw, sign."""
        ix0, iy0, ix1, iy1 = self.inner
        return [
            (iy0, ix0, ix1, math.pi / 2, 1.0),
            (ix1, iy0, iy1, math.pi, -1.0),
            (iy1, ix0, ix1, -math.pi / 2, -1.0),
            (ix0, iy0, iy1, 0.0, 1.0),
        ][s]

    def wall_pose(
        self, model: Model, s: int, along: float, gap: float = 0.0
    ) -> tuple[float, float, float]:
        """Centre and yaw of ``model`` with its back to wall ``s`` at ``along``."""
        line, _, _, yaw, sign = self.side(s)
        off = line + sign * (model.depth / 2 + gap)
        return (along, off, yaw) if s in (0, 2) else (off, along, yaw)

    def against_wall(
        self,
        model: Model,
        tries: int = 30,
        sides: tuple[int, ...] = (0, 1, 2, 3),
        gap: float = 0.0,
        z: float = 0.0,
        clearance: float = 0.08,
    ) -> SceneObject | None:
        """Back to a random wall, at a random spot among those still free along it."""
        for _ in range(tries):
            s = self.rng.choice(sides)
            spans = self._free_spans(model, s, gap, z, clearance)
            total = sum(b - a for a, b in spans)
            if total <= 0.0:
                continue
            # Uniform over the union of free spans: pick a length, then walk to it.
            u = self.rng.uniform(0.0, total)
            along = spans[-1][1]
            for a, b in spans:
                if u <= b - a:
                    along = a + u
                    break
                u -= b - a
            x, y, yaw = self.wall_pose(model, s, along, gap)
            if (obj := self.put(model, x, y, yaw, z, clearance)) is not None:
                return obj
        return None

    def _free_spans(
        self, model: Model, s: int, gap: float, z: float, clearance: float
    ) -> list[tuple[float, float]]:
        """Centre positions along wall ``s`` where ``model`` overlaps nothing placed."""
        _, lo, hi, _, _ = self.side(s)
        half = model.width / 2
        spans = [(lo + half, hi - half)] if hi - lo >= 2 * half else []
        # The band the model would occupy, as a box far along the wall.
        x, y, yaw = self.wall_pose(model, s, (lo + hi) / 2, gap)
        band = self._box3(model, x, y, yaw, z)
        along_x = s in (0, 2)
        for o in self.keepout + [p for p, _ in self.placed]:
            across = (band[1], band[4], o[1], o[4]) if along_x else (band[0], band[3], o[0], o[3])
            if not (across[0] < across[3] + clearance and across[2] < across[1] + clearance):
                continue
            if not (band[2] < o[5] and o[2] < band[5]):
                continue
            a0, a1 = (o[0], o[3]) if along_x else (o[1], o[4])
            cut = (a0 - half - clearance, a1 + half + clearance)
            spans = [
                piece
                for a, b in spans
                for piece in ((a, min(b, cut[0])), (max(a, cut[1]), b))
                if piece[1] - piece[0] > 1e-6
            ]
        return spans

    def in_corner(self, model: Model, tries: int = 8) -> SceneObject | None:
        """Tucked into a random corner."""
        for _ in range(tries):
            s = self.rng.integer(0, 3)
            _, lo, hi, _, _ = self.side(s)
            along = lo + model.width / 2 if self.rng.chance(0.5) else hi - model.width / 2
            x, y, yaw = self.wall_pose(model, s, along, 0.02)
            if (obj := self.put(model, x, y, yaw)) is not None:
                return obj
        return None

    def anywhere(
        self, model: Model, tries: int = 30, clearance: float = 0.15
    ) -> SceneObject | None:
        """Free-standing, at a random spot and quarter-turn."""
        ix0, iy0, ix1, iy1 = self.inner
        r = max(model.depth, model.width) / 2
        if ix1 - ix0 < 2 * r or iy1 - iy0 < 2 * r:
            return None
        for _ in range(tries):
            x, y = self.rng.uniform(ix0 + r, ix1 - r), self.rng.uniform(iy0 + r, iy1 - r)
            yaw = self.rng.integer(0, 3) * math.pi / 2
            if (obj := self.put(model, x, y, yaw, 0.0, clearance)) is not None:
                return obj
        return None

    def facing(
        self, model: Model, target: tuple[float, float], x: float, y: float
    ) -> SceneObject | None:
        """At ``(x, y)``, turned (to a quarter-turn) to face ``target``."""
        a = math.atan2(target[1] - y, target[0] - x)
        yaw = round(a / (math.pi / 2)) * math.pi / 2
        return self.put(model, x, y, yaw, 0.0, 0.02)

    def trap(self) -> SceneObject | None:
        """Low clutter left 0.2-0.34 m from a wall: a gap that looks passable but is not."""
        model = objects.build(self.rng.choice(("box", "low_table")), self.rng)
        return self.against_wall(model, tries=20, gap=self.rng.uniform(0.2, 0.34), clearance=0.3)


def _b(name: str, f: _Furnisher) -> Model:
    return objects.build(name, f.rng)


def _maybe(f: _Furnisher, p: float, name: str, how: str = "wall") -> SceneObject | None:
    if not f.rng.chance(p):
        return None
    m = _b(name, f)
    return {"wall": f.against_wall, "corner": f.in_corner, "free": f.anywhere}[how](m)


def _on_same_wall(
    f: _Furnisher, base: SceneObject, model: Model, offset: float, z: float = 0.0, gap: float = 0.0
) -> SceneObject | None:
    """``model`` against the wall ``base`` stands on, shifted ``offset`` along it."""
    yaw = base.parts[0].yaw
    s = {0: 3, 1: 0, 2: 1, -1: 2, -2: 1}[round(yaw / (math.pi / 2))]
    bx, by, _ = base.center
    along = (bx if s in (0, 2) else by) + offset
    x, y, yaw = f.wall_pose(model, s, along, gap)
    return f.put(model, x, y, yaw, z, 0.02)


def _ahead(obj: SceneObject, dist: float) -> tuple[float, float]:
    yaw = obj.parts[0].yaw
    cx, cy, _ = obj.center
    return cx + dist * math.cos(yaw), cy + dist * math.sin(yaw)


def _chairs_around(f: _Furnisher, tbl: SceneObject, n: int) -> None:
    x0, y0, x1, y1 = tbl.bounds_xy
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    spots = [(x0 - 0.3, cy), (x1 + 0.3, cy), (cx, y0 - 0.3), (cx, y1 + 0.3)]
    for x, y in f.rng.shuffled(spots)[:n]:
        f.facing(_b("chair", f), (cx, cy), x, y)


def _bathroom(f: _Furnisher) -> None:
    f.against_wall(_b("toilet", f), tries=60)
    sink = f.against_wall(_b("sink", f))
    if sink is not None:
        _on_same_wall(f, sink, _b("mirror", f), 0.0, z=0.1)
    if f.room.area >= 5.0:
        _maybe(f, 0.8, "bathtub", "corner")
    _maybe(f, 0.3, "plant", "corner")
    _maybe(f, 0.3, "box", "corner")


def _bedroom(f: _Furnisher) -> None:
    bed = f.against_wall(_b("bed", f), tries=60)
    if bed is not None:
        width = min(bed.bounds_xy[2] - bed.bounds_xy[0], bed.bounds_xy[3] - bed.bounds_xy[1])
        for sign in (-1.0, 1.0):
            if f.rng.chance(0.75):
                _on_same_wall(f, bed, _b("nightstand", f), sign * (width / 2 + 0.3), gap=0.02)
        if f.rng.chance(0.5):
            _on_same_wall(f, bed, _b("picture_frame", f), 0.0, z=0.15)
        if f.rng.chance(0.3):
            x, y = _ahead(bed, 1.35)
            f.facing(_b("ottoman", f), (x, y), x, y)
    _maybe(f, 0.8, "wardrobe")
    if f.rng.chance(0.35) and (desk := f.against_wall(_b("desk", f))) is not None:
        x, y = _ahead(desk, 0.62)
        f.facing(_b("chair", f), desk.center[:2], x, y)
    _maybe(f, 0.5, "plant", "corner")
    _maybe(f, 0.3, "chair", "free")
    _maybe(f, 0.4, "picture_frame")
    _maybe(f, 0.4, "box", "corner")


def _living_room(f: _Furnisher) -> None:
    stand = None
    for _ in range(4):
        stand = f.against_wall(_b("cabinet", f))
        if stand is not None:
            break
    if stand is not None:
        tv = objects.tv_monitor(f.rng, width=None)
        _on_same_wall(f, stand, tv, 0.0, z=0.5, gap=0.08)
        dist = f.rng.uniform(2.2, 3.2)
        x, y = _ahead(stand, dist)
        sofa = f.facing(_b("sofa", f), stand.center[:2], x, y)
        if sofa is None:
            sofa = f.against_wall(_b("sofa", f))
        if sofa is not None and f.rng.chance(0.8):
            x, y = _ahead(sofa, 0.9)
            f.facing(_b("coffee_table", f), _ahead(sofa, 2.0), x, y)
    else:
        f.against_wall(_b("sofa", f))
    for _ in range(f.rng.integer(1, 2)):
        _maybe(f, 0.8, "chair", "free")
    _maybe(f, 0.6, "bookshelf")
    for _ in range(f.rng.integer(1, 2)):
        _maybe(f, 0.9, "plant", "corner")
    _maybe(f, 0.7, "picture_frame")
    _maybe(f, 0.4, "bench")
    _maybe(f, 0.4, "ottoman", "free")
    _maybe(f, 0.5, "low_table", "free")
    _maybe(f, 0.3, "box", "corner")
    _maybe(f, 0.2, "stool", "free")


def _kitchen(f: _Furnisher) -> None:
    counter = f.against_wall(_b("counter", f), tries=60)
    if counter is not None and f.rng.chance(0.7):
        span = max(
            counter.bounds_xy[2] - counter.bounds_xy[0], counter.bounds_xy[3] - counter.bounds_xy[1]
        )
        _on_same_wall(f, counter, _b("sink", f), f.rng.choice((-1.0, 1.0)) * (span / 2 + 0.32))
    _maybe(f, 0.9, "fridge")
    tbl = f.anywhere(_b("table", f), tries=40, clearance=0.35)
    if tbl is not None:
        _chairs_around(f, tbl, f.rng.integer(2, 4))
    for _ in range(f.rng.integer(0, 2)):
        _maybe(f, 0.6, "stool", "free")
    _maybe(f, 0.4, "plant", "corner")
    _maybe(f, 0.3, "box", "corner")
    _maybe(f, 0.3, "picture_frame")


def _office(f: _Furnisher) -> None:
    desk = f.against_wall(_b("desk", f), tries=60)
    if desk is not None:
        x, y = _ahead(desk, 0.62)
        f.facing(_b("chair", f), desk.center[:2], x, y)
        if f.rng.chance(0.7):
            monitor = objects.tv_monitor(f.rng, width=f.rng.uniform(0.5, 0.7))
            dx, dy = _ahead(desk, -0.12)
            f.put(monitor, dx, dy, desk.parts[0].yaw, 0.755, gap=-0.01)
    _maybe(f, 0.8, "bookshelf")
    _maybe(f, 0.6, "plant", "corner")
    _maybe(f, 0.3, "stool", "free")
    _maybe(f, 0.5, "box", "corner")
    _maybe(f, 0.4, "picture_frame")
    _maybe(f, 0.3, "low_table", "corner")
    _maybe(f, 0.3, "chair", "free")


def _hallway(f: _Furnisher) -> None:
    _maybe(f, 0.6, "bench")
    _maybe(f, 0.6, "plant", "corner")
    for _ in range(f.rng.integer(1, 2)):
        _maybe(f, 0.8, "picture_frame")
    _maybe(f, 0.5, "mirror")
    _maybe(f, 0.4, "box", "corner")


_FURNISH: dict[str, Callable[[_Furnisher], None]] = {
    "bathroom": _bathroom,
    "bedroom": _bedroom,
    "living_room": _living_room,
    "kitchen": _kitchen,
    "office": _office,
    "hallway": _hallway,
}


# --------------------------------------------------------------------------
# Assembly
# --------------------------------------------------------------------------
def _assemble(
    seed: int,
    attempt: int,
    rng: Rng,
    rooms: list[Room],
    doors: list[Door],
    furnish: Callable[[_Furnisher], None] | None = None,
) -> Layout:
    tint = rng.uniform(-0.03, 0.03)
    wall_color = (0.9 + tint, 0.88 + tint, 0.84 + tint)
    objs: list[SceneObject] = [
        SceneObject(0, "wall", -1, tuple(wall_parts(rooms, doors, wall_color)))
    ]
    floor = tuple(
        Part.make("box", (*r.center, -0.01), (r.x1 - r.x0, r.y1 - r.y0, 0.02), r.floor_color)
        for r in rooms
    )
    objs.append(SceneObject(1, "floor", -1, floor))
    frame = (0.5, 0.36, 0.24)
    for d in doors:
        size = (d.width, WALL_T + 0.02, WALL_HEIGHT - DOOR_TOP)
        if d.axis == "y":
            size = (size[1], size[0], size[2])
        lintel = Part.make("box", (d.x, d.y, (DOOR_TOP + WALL_HEIGHT) / 2), size, frame)
        objs.append(SceneObject(len(objs), "door", d.room_a, (lintel,)))

    keepout: list[Box3] = []
    for d in doors:
        hx, hy = (d.width / 2 + 0.1, 0.9) if d.axis == "x" else (0.9, d.width / 2 + 0.1)
        keepout.append((d.x - hx, d.y - hy, -1.0, d.x + hx, d.y + hy, 9.0))

    counter = [len(objs)]

    def next_id() -> int:
        counter[0] += 1
        return counter[0] - 1

    traps: list[tuple[float, float]] = []
    trap_rooms = {r.index for r in rng.shuffled([r for r in rooms if r.type != "hallway"])[:2]}
    for room in rooms:
        points = []
        for d in doors:
            if room.index in (d.room_a, d.room_b):
                # A point just inside the room in front of the doorway.
                cx, cy = room.center
                if d.axis == "x":
                    points.append((d.x, d.y + (0.35 if cy > d.y else -0.35)))
                else:
                    points.append((d.x + (0.35 if cx > d.x else -0.35), d.y))
        f = _Furnisher(room, rng, keepout, points, next_id)
        (furnish or _FURNISH[room.type])(f)
        if room.index in trap_rooms and (t := f.trap()) is not None:
            traps.append(t.center[:2])
        for _, obj in f.placed:
            objs.append(obj)
    return Layout(
        generator="houses",
        seed=seed,
        rooms=tuple(rooms),
        doors=tuple(doors),
        objects=tuple(objs),
        wall_height=WALL_HEIGHT,
        wall_thickness=WALL_T,
        attempt=attempt,
        meta={"traps": traps},
    )


def _rooms(plan: list[tuple[Rect, str | None]], types: list[str], rng: Rng) -> list[Room]:
    rooms = []
    for i, ((x0, y0, x1, y1), kind) in enumerate(zip((p[0] for p in plan), types, strict=True)):
        base = FLOOR_COLORS[kind]
        color = tuple(min(1.0, max(0.0, c + rng.uniform(-0.04, 0.04))) for c in base)
        rooms.append(Room(i, kind, x0, y0, x1, y1, (color[0], color[1], color[2])))
    return rooms


def _attempt(seed: int, attempt: int) -> Layout | None:
    rng = Rng(f"houses/{seed}/{attempt}")
    n = rng.integer(3, 8)
    plan = _hallway_plan(n, rng) if n >= 5 and rng.chance(0.6) else _split_plan(n, rng)
    if plan is None:
        return None
    rooms = _rooms(plan, _assign_types(plan, rng), rng)
    doors = _doors(rooms, rng)
    if doors is None:
        return None
    return _assemble(seed, attempt, rng, rooms, doors)


def generate_house(seed: int) -> Layout:
    """The house for ``seed``: deterministic, valid for every integer seed."""
    from skillnav_core.sim.validate import check_layout

    seed = int(seed)
    for attempt in range(MAX_ATTEMPTS):
        layout = _attempt(seed, attempt)
        if layout is not None and not check_layout(layout):
            return layout
    return fallback_house(seed)


def _fallback_furnish(f: _Furnisher) -> None:
    kind = f.room.type
    ix0, iy0, ix1, iy1 = f.inner
    if kind == "living_room":
        f.put(_b("sofa", f), (ix0 + ix1) / 2, iy1 - 0.5, -math.pi / 2)
        f.put(_b("cabinet", f), (ix0 + ix1) / 2, iy0 + 0.25, math.pi / 2)
        f.put(
            objects.tv_monitor(f.rng, width=1.0),
            (ix0 + ix1) / 2,
            iy0 + 0.2,
            math.pi / 2,
            0.5,
            -0.01,
        )
        f.put(_b("plant", f), ix0 + 0.5, iy1 - 0.5, 0.0)
        f.put(_b("chair", f), ix0 + 0.5, (iy0 + iy1) / 2, 0.0)
    elif kind == "bedroom":
        f.put(_b("bed", f), (ix0 + ix1) / 2, iy1 - 1.12, -math.pi / 2)
        f.put(_b("plant", f), ix1 - 0.5, iy0 + 0.5, 0.0)
    else:
        f.put(_b("toilet", f), (ix0 + ix1) / 2, iy1 - 0.4, -math.pi / 2)
        f.put(_b("sink", f), (ix0 + ix1) / 2, iy0 + 0.3, math.pi / 2)


def fallback_house(seed: int) -> Layout:
    """A fixed three-room row (living room, bedroom, bathroom) that always validates."""
    rng = Rng("houses/fallback")
    plan: list[tuple[Rect, str | None]] = [
        ((0.0, 0.0, 5.0, 4.5), "living_room"),
        ((5.0, 0.0, 9.0, 4.5), "bedroom"),
        ((9.0, 0.0, 11.2, 4.5), "bathroom"),
    ]
    rooms = _rooms(plan, [str(t) for _, t in plan], rng)
    doors = [Door(0, 1, 5.0, 2.25, "y", 1.0), Door(1, 2, 9.0, 2.25, "y", 0.95)]
    return _assemble(int(seed), -1, rng, rooms, doors, _fallback_furnish)
