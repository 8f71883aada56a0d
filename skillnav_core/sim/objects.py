"""Furniture models composed of boxes, cylinders and spheres.

Each builder returns a :class:`Model` in a local frame: the object stands on
``z = 0``, is centred on the origin, and its *front* (the side a person uses:
a chair's seat edge, a sofa's cushions, a TV's screen) faces local ``+x``.
:meth:`Model.place` moves it into the world. Sizes follow ordinary furniture
and colours are plausible, with some per-instance variation from the seed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from skillnav_core.sim.layout import Part, SceneObject, Shape
from skillnav_core.sim.rng import Rng

__all__ = ["BUILDERS", "Model", "build"]

Color = tuple[float, float, float]
LocalPart = tuple[Shape, tuple[float, float, float], tuple[float, float, float], Color]

WOODS: tuple[Color, ...] = (
    (0.55, 0.38, 0.22),
    (0.68, 0.5, 0.32),
    (0.4, 0.26, 0.16),
    (0.8, 0.66, 0.48),
)
FABRICS: tuple[Color, ...] = (
    (0.35, 0.38, 0.45),
    (0.55, 0.2, 0.18),
    (0.3, 0.45, 0.35),
    (0.6, 0.55, 0.48),
    (0.2, 0.28, 0.5),
)
WHITE: Color = (0.93, 0.93, 0.92)
DARK: Color = (0.06, 0.06, 0.07)
GREENS: tuple[Color, ...] = ((0.16, 0.5, 0.18), (0.22, 0.58, 0.2), (0.12, 0.42, 0.22))


def _jitter(rng: Rng, color: Color, amount: float = 0.04) -> Color:
    r, g, b = (min(1.0, max(0.0, c + rng.uniform(-amount, amount))) for c in color)
    return (r, g, b)


@dataclass(frozen=True)
class Model:
    """An object in its local frame; its footprint is centred on the origin."""

    category: str
    parts: tuple[LocalPart, ...]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """Local footprint bounds ``(x0, y0, x1, y1)`` (parts are unrotated locally)."""
        xs0 = [c[0] - s[0] / 2.0 for _, c, s, _ in self.parts]
        xs1 = [c[0] + s[0] / 2.0 for _, c, s, _ in self.parts]
        ys0 = [c[1] - (s[0] if shape != "box" else s[1]) / 2.0 for shape, c, s, _ in self.parts]
        ys1 = [c[1] + (s[0] if shape != "box" else s[1]) / 2.0 for shape, c, s, _ in self.parts]
        return min(xs0), min(ys0), max(xs1), max(ys1)

    @property
    def depth(self) -> float:
        """Extent along the local x axis (front to back)."""
        x0, _, x1, _ = self.bounds
        return x1 - x0

    @property
    def width(self) -> float:
        """Extent along the local y axis (side to side)."""
        _, y0, _, y1 = self.bounds
        return y1 - y0

    @property
    def height(self) -> float:
        """Top of the tallest part."""
        return max(c[2] + s[2] / 2.0 for _, c, s, _ in self.parts)

    @property
    def bottom(self) -> float:
        """Bottom of the lowest part."""
        return min(c[2] - s[2] / 2.0 for _, c, s, _ in self.parts)

    def place(
        self, instance_id: int, room: int, x: float, y: float, yaw: float, z: float = 0.0
    ) -> SceneObject:
        """The model as a world :class:`SceneObject`, rotated by ``yaw`` about its centre."""
        c, s = math.cos(yaw), math.sin(yaw)
        parts = []
        for shape, (lx, ly, lz), size, color in self.parts:
            wx = x + c * lx - s * ly
            wy = y + s * lx + c * ly
            parts.append(Part.make(shape, (wx, wy, z + lz), size, color, yaw))
        return SceneObject(instance_id, self.category, room, tuple(parts))


def _centred(model: Model) -> Model:
    # Builders compose parts where convenient; placement wants the footprint centred.
    x0, y0, x1, y1 = model.bounds
    dx, dy = (x0 + x1) / 2.0, (y0 + y1) / 2.0
    parts = tuple((sh, (c[0] - dx, c[1] - dy, c[2]), sz, col) for sh, c, sz, col in model.parts)
    return Model(model.category, parts)


def _box(
    parts: list[LocalPart],
    cx: float,
    cy: float,
    z0: float,
    sx: float,
    sy: float,
    sz: float,
    col: Color,
) -> None:
    # Boxes are given by their bottom height, which is how furniture is measured.
    parts.append(("box", (cx, cy, z0 + sz / 2.0), (sx, sy, sz), col))


def _cyl(
    parts: list[LocalPart], cx: float, cy: float, z0: float, d: float, h: float, col: Color
) -> None:
    parts.append(("cylinder", (cx, cy, z0 + h / 2.0), (d, d, h), col))


def _legs(parts: list[LocalPart], sx: float, sy: float, h: float, t: float, col: Color) -> None:
    for ix in (-1, 1):
        for iy in (-1, 1):
            _box(parts, ix * (sx / 2 - t / 2), iy * (sy / 2 - t / 2), 0.0, t, t, h, col)


# -- targets ----------------------------------------------------------------
def chair(rng: Rng) -> Model:
    """Four legs, a seat and a backrest at the back (-x)."""
    col = _jitter(rng, rng.choice(WOODS))
    seat = rng.uniform(0.42, 0.5)
    h = rng.uniform(0.43, 0.47)
    p: list[LocalPart] = []
    _legs(p, seat, seat, h, 0.04, col)
    _box(p, 0.0, 0.0, h, seat, seat, 0.05, _jitter(rng, rng.choice(FABRICS + WOODS)))
    _box(p, -seat / 2 + 0.025, 0.0, h + 0.05, 0.05, seat, rng.uniform(0.42, 0.5), col)
    return _centred(Model("chair", tuple(p)))


def bed(rng: Rng) -> Model:
    """Frame, mattress, blanket, pillows and a headboard at the head (-x)."""
    length = rng.uniform(1.95, 2.1)
    width = rng.choice((0.95, 1.4, 1.6, 1.8))
    frame = _jitter(rng, rng.choice(WOODS))
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, length, width, 0.3, frame)
    _box(p, 0.0, 0.0, 0.3, length - 0.06, width - 0.06, 0.2, WHITE)
    blanket = _jitter(rng, rng.choice(FABRICS), 0.08)
    _box(p, 0.2, 0.0, 0.3, length * 0.62, width - 0.02, 0.22, blanket)
    n_pillows = 1 if width < 1.2 else 2
    for i in range(n_pillows):
        py = 0.0 if n_pillows == 1 else (i - 0.5) * width * 0.5
        _box(p, -length / 2 + 0.28, py, 0.5, 0.35, min(0.6, width * 0.42), 0.12, (0.97, 0.97, 0.97))
    _box(p, -length / 2 - 0.03, 0.0, 0.0, 0.06, width + 0.04, rng.uniform(0.9, 1.1), frame)
    return _centred(Model("bed", tuple(p)))


def sofa(rng: Rng) -> Model:
    """Seat base, backrest, two arms and seat cushions."""
    width = rng.uniform(1.7, 2.3)
    depth = rng.uniform(0.85, 0.95)
    col = _jitter(rng, rng.choice(FABRICS), 0.06)
    cushion = _jitter(rng, col, 0.05)
    p: list[LocalPart] = []
    _box(p, 0.05, 0.0, 0.0, depth - 0.1, width - 0.3, 0.28, col)
    n = 2 if width < 2.0 else 3
    cw = (width - 0.36) / n
    for i in range(n):
        _box(
            p,
            0.08,
            -width / 2 + 0.18 + cw * (i + 0.5),
            0.28,
            depth - 0.25,
            cw - 0.02,
            0.14,
            cushion,
        )
    _box(p, -depth / 2 + 0.1, 0.0, 0.0, 0.2, width, rng.uniform(0.82, 0.9), col)
    for iy in (-1, 1):
        _box(p, 0.0, iy * (width / 2 - 0.09), 0.0, depth, 0.18, 0.62, col)
    return _centred(Model("sofa", tuple(p)))


def tv_monitor(rng: Rng, width: float | None = None) -> Model:
    """A dark thin screen on a neck and foot, front = screen side."""
    w = width if width is not None else rng.uniform(0.95, 1.35)
    h = w * 0.58
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, 0.22, min(0.45, w * 0.45), 0.02, DARK)
    _box(p, -0.02, 0.0, 0.02, 0.04, 0.06, 0.08, DARK)
    _box(p, 0.0, 0.0, 0.08, 0.045, w, h, DARK)
    # The glass: barely lighter than the bezel, so a screen reads as a dark panel.
    _box(p, 0.024, 0.0, 0.1, 0.004, w - 0.04, h - 0.04, (0.1, 0.11, 0.13))
    return _centred(Model("tv_monitor", tuple(p)))


def plant(rng: Rng) -> Model:
    """A pot, a stem and a few green foliage blobs."""
    pot_d = rng.uniform(0.26, 0.38)
    pot_h = rng.uniform(0.28, 0.42)
    pot = rng.choice(((0.72, 0.4, 0.25), (0.9, 0.9, 0.88), (0.3, 0.3, 0.32)))
    green = rng.choice(GREENS)
    p: list[LocalPart] = []
    _cyl(p, 0.0, 0.0, 0.0, pot_d, pot_h, pot)
    _cyl(p, 0.0, 0.0, pot_h - 0.02, pot_d * 0.9, 0.02, (0.3, 0.2, 0.12))
    _cyl(p, 0.0, 0.0, pot_h, 0.04, rng.uniform(0.2, 0.4), (0.35, 0.28, 0.15))
    top = pot_h + 0.15
    blob = pot_d * rng.uniform(1.6, 2.0)
    p.append(("sphere", (0.0, 0.0, top + blob / 2), (blob, blob, blob), green))
    for k in range(3):
        a = 2.0 * math.pi * k / 3 + rng.uniform(0.0, 1.0)
        d = blob * 0.65
        c = (
            0.26 * blob * math.cos(a),
            0.26 * blob * math.sin(a),
            top + blob * rng.uniform(0.75, 1.05),
        )
        p.append(("sphere", c, (d, d, d), _jitter(rng, green, 0.05)))
    max(pot_d, blob * 1.2)
    return _centred(Model("plant", tuple(p)))


def toilet(rng: Rng) -> Model:
    """White bowl at the front, seat on it, tank against the wall (-x)."""
    p: list[LocalPart] = []
    _box(p, -0.26, 0.0, 0.0, 0.2, 0.22, 0.38, WHITE)
    _cyl(p, 0.02, 0.0, 0.0, 0.38, 0.4, WHITE)
    _cyl(p, 0.03, 0.0, 0.4, 0.4, 0.03, (0.97, 0.97, 0.97))
    _box(p, -0.28, 0.0, 0.38, 0.18, 0.44, 0.4, WHITE)
    _box(p, -0.28, 0.0, 0.78, 0.2, 0.46, 0.03, (0.88, 0.88, 0.9))
    return _centred(Model("toilet", tuple(p)))


# -- look-alike distractors ---------------------------------------------------
def stool(rng: Rng) -> Model:
    """Like a chair but with no backrest: a round seat on three legs."""
    h = rng.choice((0.45, 0.65))
    d = rng.uniform(0.32, 0.38)
    col = _jitter(rng, rng.choice(WOODS))
    p: list[LocalPart] = []
    for k in range(3):
        a = 2.0 * math.pi * k / 3
        _box(p, 0.11 * math.cos(a), 0.11 * math.sin(a), 0.0, 0.035, 0.035, h, col)
    _cyl(p, 0.0, 0.0, h, d, 0.05, _jitter(rng, rng.choice(FABRICS + WOODS)))
    return _centred(Model("stool", tuple(p)))


def bench(rng: Rng) -> Model:
    """A long padded seat on two slab legs: sofa-like, with no back or arms."""
    w = rng.uniform(1.1, 1.6)
    col = _jitter(rng, rng.choice(WOODS))
    p: list[LocalPart] = []
    for iy in (-1, 1):
        _box(p, 0.0, iy * (w / 2 - 0.04), 0.0, 0.38, 0.06, 0.4, col)
    _box(p, 0.0, 0.0, 0.4, 0.42, w, 0.08, _jitter(rng, rng.choice(FABRICS), 0.06))
    return _centred(Model("bench", tuple(p)))


def ottoman(rng: Rng) -> Model:
    """An upholstered footstool: a soft block in sofa fabric."""
    s = rng.uniform(0.5, 0.75)
    col = _jitter(rng, rng.choice(FABRICS), 0.06)
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, s, s, 0.06, DARK)
    _box(p, 0.0, 0.0, 0.06, s, s, 0.34, col)
    _box(p, 0.0, 0.0, 0.4, s - 0.04, s - 0.04, 0.04, _jitter(rng, col, 0.05))
    return _centred(Model("ottoman", tuple(p)))


def picture_frame(rng: Rng) -> Model:
    """A dark frame with a muted picture, hung flat on a wall (back = wall)."""
    w = rng.uniform(0.6, 1.1)
    h = w * rng.uniform(0.55, 0.8)
    picture = _jitter(
        rng, rng.choice(((0.45, 0.35, 0.3), (0.3, 0.36, 0.42), (0.4, 0.42, 0.3))), 0.1
    )
    z0 = rng.uniform(1.1, 1.4)
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, z0, 0.03, w, h, (0.1, 0.08, 0.07))
    _box(p, 0.016, 0.0, z0 + 0.06, 0.004, w - 0.12, h - 0.12, picture)
    return _centred(Model("picture_frame", tuple(p)))


def mirror(rng: Rng) -> Model:
    """A dark-framed pale glass panel on a wall."""
    w = rng.uniform(0.5, 0.8)
    h = rng.uniform(0.7, 0.9)
    z0 = rng.uniform(1.0, 1.15)
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, z0, 0.03, w, h, (0.12, 0.12, 0.13))
    _box(p, 0.016, 0.0, z0 + 0.04, 0.004, w - 0.08, h - 0.08, (0.72, 0.78, 0.82))
    return _centred(Model("mirror", tuple(p)))


# -- low clutter --------------------------------------------------------------
def box(rng: Rng) -> Model:
    """A cardboard box, low enough to drop out of the camera's view up close."""
    s = rng.uniform(0.3, 0.5)
    h = rng.uniform(0.22, 0.4)
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, s, s * rng.uniform(0.8, 1.2), h, _jitter(rng, (0.66, 0.5, 0.32)))
    _box(p, 0.0, 0.0, h, 0.06, s * 0.9, 0.003, (0.75, 0.68, 0.5))
    return _centred(Model("box", tuple(p)))


def low_table(rng: Rng) -> Model:
    """A small side table about 0.3 m high."""
    s = rng.uniform(0.4, 0.6)
    col = _jitter(rng, rng.choice(WOODS))
    p: list[LocalPart] = []
    _legs(p, s, s, 0.27, 0.04, col)
    _box(p, 0.0, 0.0, 0.27, s, s, 0.04, col)
    return _centred(Model("low_table", tuple(p)))


# -- context ------------------------------------------------------------------
def sink(rng: Rng) -> Model:
    """A vanity cabinet with a white basin and a tap."""
    w = rng.uniform(0.5, 0.7)
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, 0.48, w, 0.8, _jitter(rng, rng.choice((*WOODS, WHITE))))
    _box(p, 0.02, 0.0, 0.8, 0.42, w - 0.08, 0.1, WHITE)
    _box(p, 0.04, 0.0, 0.87, 0.3, w - 0.2, 0.031, (0.75, 0.78, 0.8))
    _cyl(p, -0.18, 0.0, 0.9, 0.03, 0.14, (0.75, 0.75, 0.78))
    _box(p, -0.12, 0.0, 1.0, 0.12, 0.025, 0.025, (0.75, 0.75, 0.78))
    return _centred(Model("sink", tuple(p)))


def bathtub(rng: Rng) -> Model:
    """A long white tub with a pale interior."""
    length = rng.uniform(1.5, 1.7)
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, 0.75, length, 0.55, WHITE)
    _box(p, 0.0, 0.0, 0.55, 0.6, length - 0.15, 0.005, (0.7, 0.82, 0.88))
    return _centred(Model("bathtub", tuple(p)))


def nightstand(rng: Rng) -> Model:
    """A small cabinet with a drawer front."""
    col = _jitter(rng, rng.choice(WOODS))
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, 0.4, 0.45, 0.55, col)
    _box(p, 0.205, 0.0, 0.36, 0.01, 0.38, 0.14, _jitter(rng, col, 0.08))
    return _centred(Model("nightstand", tuple(p)))


def wardrobe(rng: Rng) -> Model:
    """A tall cabinet with two doors."""
    w = rng.uniform(1.0, 1.6)
    col = _jitter(rng, rng.choice((*WOODS, WHITE)))
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, 0.6, w, 2.0, col)
    _box(p, 0.305, 0.0, 0.1, 0.01, 0.02, 1.8, (0.2, 0.2, 0.2))
    return _centred(Model("wardrobe", tuple(p)))


def table(rng: Rng) -> Model:
    """A dining table on four legs."""
    d = rng.uniform(0.8, 1.0)
    w = rng.uniform(1.2, 1.6)
    col = _jitter(rng, rng.choice(WOODS))
    p: list[LocalPart] = []
    _legs(p, d, w, 0.72, 0.06, col)
    _box(p, 0.0, 0.0, 0.72, d, w, 0.04, col)
    return _centred(Model("table", tuple(p)))


def desk(rng: Rng) -> Model:
    """A desk top on two side panels."""
    w = rng.uniform(1.1, 1.5)
    col = _jitter(rng, rng.choice((*WOODS, WHITE)))
    p: list[LocalPart] = []
    for iy in (-1, 1):
        _box(p, 0.0, iy * (w / 2 - 0.02), 0.0, 0.6, 0.04, 0.72, col)
    _box(p, 0.0, 0.0, 0.72, 0.65, w, 0.035, col)
    return _centred(Model("desk", tuple(p)))


def counter(rng: Rng) -> Model:
    """Kitchen base cabinets with a stone top."""
    w = rng.uniform(1.6, 2.4)
    p: list[LocalPart] = []
    _box(p, -0.02, 0.0, 0.0, 0.58, w, 0.87, _jitter(rng, rng.choice((*WOODS, WHITE))))
    _box(p, 0.0, 0.0, 0.87, 0.62, w, 0.04, _jitter(rng, (0.3, 0.3, 0.32), 0.1))
    return _centred(Model("counter", tuple(p)))


def fridge(rng: Rng) -> Model:
    """A tall white or steel box with a handle."""
    col = rng.choice((WHITE, (0.75, 0.76, 0.78)))
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, 0.7, 0.7, 1.8, col)
    _box(p, 0.36, 0.0, 1.15, 0.02, 0.69, 0.01, (0.5, 0.5, 0.5))
    _box(p, 0.37, 0.28, 0.6, 0.03, 0.03, 0.5, (0.4, 0.4, 0.42))
    return _centred(Model("fridge", tuple(p)))


def bookshelf(rng: Rng) -> Model:
    """A tall open shelf holding rows of coloured books."""
    w = rng.uniform(0.8, 1.1)
    col = _jitter(rng, rng.choice(WOODS))
    p: list[LocalPart] = []
    _box(p, -0.15, 0.0, 0.0, 0.05, w, 1.8, col)
    for iy in (-1, 1):
        _box(p, 0.0, iy * (w / 2 - 0.02), 0.0, 0.35, 0.04, 1.8, col)
    for k in range(4):
        z = 0.05 + k * 0.44
        _box(p, 0.0, 0.0, z, 0.35, w, 0.03, col)
        book = rng.choice(
            ((0.6, 0.15, 0.12), (0.15, 0.3, 0.55), (0.75, 0.65, 0.3), (0.2, 0.45, 0.3))
        )
        _box(p, 0.0, 0.0, z + 0.03, 0.25, w * 0.8, 0.28, book)
    return _centred(Model("bookshelf", tuple(p)))


def coffee_table(rng: Rng) -> Model:
    """A low table in front of a sofa."""
    d = rng.uniform(0.5, 0.65)
    w = rng.uniform(0.9, 1.2)
    col = _jitter(rng, rng.choice(WOODS))
    p: list[LocalPart] = []
    _legs(p, d, w, 0.38, 0.05, col)
    _box(p, 0.0, 0.0, 0.38, d, w, 0.04, col)
    return _centred(Model("coffee_table", tuple(p)))


def cabinet(rng: Rng, width: float | None = None) -> Model:
    """A low media cabinet (the TV stands on it)."""
    w = width if width is not None else rng.uniform(1.2, 1.7)
    p: list[LocalPart] = []
    _box(p, 0.0, 0.0, 0.0, 0.42, w, 0.5, _jitter(rng, rng.choice((*WOODS, (0.25, 0.25, 0.27)))))
    return _centred(Model("cabinet", tuple(p)))


BUILDERS: dict[str, Callable[[Rng], Model]] = {
    f.__name__: f
    for f in (
        chair, bed, sofa, tv_monitor, plant, toilet, stool, bench, ottoman, picture_frame,
        mirror, box, low_table, sink, bathtub, nightstand, wardrobe, table, desk, counter,
        fridge, bookshelf, coffee_table, cabinet,
    )
}  # fmt: skip


def build(category: str, rng: Rng) -> Model:
    """Build a fresh model of ``category``."""
    try:
        return BUILDERS[category](rng)
    except KeyError:
        raise ValueError(
            f"no furniture model for category {category!r}; known: {', '.join(sorted(BUILDERS))}"
        ) from None
