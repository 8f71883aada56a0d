"""``vlm=pixel``: a VLM that sees only RGB pixels and answers with colour and shape cues.

This is an honest, weak stand-in for a real model. It is what
``skillnav serve-vlm`` answers with, and the ``pixel`` backend runs the very
same engine in-process on the very same images. It receives only what a
chat VLM receives: the prompt text and the encoded image(s). It gets no
segmentation, no labels, no depth and no camera. From the prompt it reads the
role, the target, K, the image size and the number of arrows. From the
image it reads colours.

Category cues (OpenCV HSV: hue 0-179, saturation and value 0-255). They
follow the colours the pybullet houses give their furniture
(``skillnav_core/sim/objects.py``), under ambient plus diffuse light:

============  ==============================================================
plant         saturated green (hue 45-78, S >= 120): the foliage spheres;
              a blob about as wide as high
tv_monitor    near-black (V <= 50, S <= 90), a filled rectangle (extent >=
              0.65) 1.1 to 3 times as wide as high: the screen and bezel. A
              picture frame is a dark ring around a lighter picture, so it
              fails the extent test
toilet        neutral white (S <= 8, V >= 150; the walls are warm off-white
              with S near 17), a compact blob 0.7 to 2.8 times as high as
              wide, whose top is below the upper fifth of the image (a
              toilet is lower than the camera)
bed           the same neutral white, in a wide (>= 1.5) large (>= 2 %) blob:
              mattress and pillows
sofa          a saturated non-wood colour (S >= 45, hue outside 8-26), in a
              wide (>= 1.4) blob of at least 1.5 % of the image
chair         wood colours (hue 8-26, S >= 90), a blob that does not touch
              the bottom edge (that would be a wooden floor), 0.5 to 3 times
              as high as wide, under 12 % of the image
============  ==============================================================

Any other category has no cue: it is never detected, and Predict rates only
how open each view looks. Known failures: a beige sofa, a chair on a
wooden floor, a sink cabinet taken for a toilet, green books taken for a
plant.

The roles:

* **Predict**: the grid is cut into its K tiles (the label box is masked).
  Each tile scores ``2 + 7 * evidence + 1.5 * openness``, clipped to
  ``[0, 10]``. ``evidence = min(1, sqrt(blob share / 0.01))`` for the largest
  blob that passes the target's cue. ``openness`` is how far up the image the
  colour at the bottom centre (the floor underfoot) continues, relative to
  70 % of the height.
* **Plan**: ``detected`` when a cue blob covers at least ``min_share`` of the
  image. The sub-goal is ``"the <target>"``, or ``"the open space ahead"``.
* **Goal**: the blob's pixel nearest its centroid, or ``null``.
* **Act**: the numbered arrows end in white discs ringed in red. They are
  found as round white blobs with a red rim and numbered 1..n from left to
  right, as ``candidates.py`` numbers them. Act picks the disc horizontally
  nearest the target's blob when the target is visible. Otherwise it picks the
  highest disc in the image, which is the farthest move. It answers STOP when
  the target blob covers at least ``stop_share`` of the image and the sub-goal
  names the target. When it finds no disc it answers the middle number.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field

from skillnav_core.vlm.chat import ChatVLM, Completion, Message
from skillnav_core.vlm.imaging import Image, decode_data_url, decode_image, label_box, split_grid
from skillnav_core.vlm.prompting import Role

__all__ = [
    "CUE_CATEGORIES",
    "PixelEngine",
    "PixelEngineConfig",
    "PixelVLM",
    "PixelVLMConfig",
    "Sighting",
    "conversation_contents",
    "find_discs",
    "make_pixel_vlm",
    "recognise_role",
]

Mask = NDArray[np.bool_]
#: A blob's bounding box ``(x, y, width, height)``.
Box = tuple[int, int, int, int]

#: Phrases that identify each prompt file (a test checks each is in exactly one template).
ROLE_PHRASES: dict[Role, str] = {
    "predict": "rate from 0 to",
    "plan": "name one short sub-goal",
    "goal": "You check a possible sighting",
    "act": "You choose the next move",
}


class PixelEngineConfig(BaseModel):
    """Knobs of the pixel engine (defaults set once, from the house colours, before any run)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    min_share: float = Field(0.002, gt=0.0, lt=1.0)
    evidence_saturation: float = Field(0.01, gt=0.0, lt=1.0)
    stop_share: float = Field(0.12, gt=0.0, le=1.0)
    base_score: float = Field(2.0, ge=0.0, le=10.0)
    target_weight: float = Field(7.0, ge=0.0, le=10.0)
    open_weight: float = Field(1.5, ge=0.0, le=10.0)


@dataclass(frozen=True)
class Sighting:
    """A blob that passed a category's cue: its share of the image, box and a pixel on it."""

    share: float
    bbox: tuple[int, int, int, int]  # x, y, w, h
    pixel: tuple[int, int]  # (u, v) on the blob, nearest its centroid


@dataclass(frozen=True)
class _Rule:
    mask: Callable[[NDArray[np.int32], NDArray[np.int32], NDArray[np.int32]], Mask]
    accept: Callable[[Box, float, float, int, int], bool]


def _wood(h: NDArray[np.int32]) -> Mask:
    return (h >= 8) & (h <= 26)


def _plant_mask(h: NDArray[np.int32], s: NDArray[np.int32], v: NDArray[np.int32]) -> Mask:
    return (h >= 45) & (h <= 78) & (s >= 120) & (v >= 40)


def _neutral_white(h: NDArray[np.int32], s: NDArray[np.int32], v: NDArray[np.int32]) -> Mask:
    return (s <= 8) & (v >= 150)


def _accept_plant(b: Box, share: float, extent: float, w: int, h: int) -> bool:
    return 0.4 <= b[2] / max(b[3], 1) <= 2.5


def _accept_tv(b: Box, share: float, extent: float, w: int, h: int) -> bool:
    return 1.1 <= b[2] / max(b[3], 1) <= 3.0 and extent >= 0.65 and b[1] + b[3] < h


def _accept_toilet(b: Box, share: float, extent: float, w: int, h: int) -> bool:
    return b[1] >= 0.2 * h and 0.7 <= b[3] / max(b[2], 1) <= 2.8 and share <= 0.25


def _accept_bed(b: Box, share: float, extent: float, w: int, h: int) -> bool:
    return b[2] / max(b[3], 1) >= 1.5 and share >= 0.02 and b[1] >= 0.15 * h


def _accept_sofa(b: Box, share: float, extent: float, w: int, h: int) -> bool:
    return b[2] / max(b[3], 1) >= 1.4 and share >= 0.015 and b[1] >= 0.15 * h


def _accept_chair(b: Box, share: float, extent: float, w: int, h: int) -> bool:
    return b[1] + b[3] < h - 1 and 0.5 <= b[3] / max(b[2], 1) <= 3.0 and share <= 0.12


RULES: dict[str, _Rule] = {
    "plant": _Rule(_plant_mask, _accept_plant),
    "tv_monitor": _Rule(lambda h, s, v: (v <= 50) & (s <= 90), _accept_tv),
    "toilet": _Rule(_neutral_white, _accept_toilet),
    "bed": _Rule(_neutral_white, _accept_bed),
    "sofa": _Rule(
        lambda h, s, v: (s >= 45) & (v >= 35) & ~_wood(h) & ~_plant_mask(h, s, v), _accept_sofa
    ),
    "chair": _Rule(lambda h, s, v: _wood(h) & (s >= 90) & (v >= 40), _accept_chair),
}

#: The categories the engine has a cue for.
CUE_CATEGORIES: tuple[str, ...] = tuple(sorted(RULES))


def recognise_role(text: str) -> Role | None:
    """Which of the four prompts ``text`` is, from its identifying phrase."""
    for role, phrase in ROLE_PHRASES.items():
        if phrase in text:
            return role
    return None


def _category(label: str) -> str:
    return "_".join(label.strip().lower().split())


class PixelEngine:
    """Answers the four prompts from images and prompt text alone (see the module docstring)."""

    def __init__(self, config: PixelEngineConfig | None = None) -> None:
        self.config = config or PixelEngineConfig()

    # -- cues -----------------------------------------------------------------
    def sight(self, rgb: Image, category: str, ignore: Mask | None = None) -> Sighting | None:
        """The largest blob of ``rgb`` that passes ``category``'s cue, or ``None``."""
        rule = RULES.get(category)
        if rule is None:
            return None
        hsv = cv2.cvtColor(np.ascontiguousarray(rgb, dtype=np.uint8), cv2.COLOR_RGB2HSV)
        hh, ss, vv = (hsv[..., i].astype(np.int32) for i in range(3))
        mask = rule.mask(hh, ss, vv)
        if ignore is not None:
            mask &= ~ignore
        m8 = mask.astype(np.uint8)
        # Closing joins a blob split by anti-aliased edges or JPEG ringing.
        m8 = np.asarray(cv2.morphologyEx(m8, cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8)), np.uint8)
        n, labels, stats, _ = cv2.connectedComponentsWithStats(m8, connectivity=8)
        h, w = mask.shape
        best: tuple[int, int] | None = None  # (area, label)
        for i in range(1, n):
            x, y, bw, bh, area = (int(a) for a in stats[i])
            share = area / float(h * w)
            if share < self.config.min_share:
                continue
            extent = area / float(max(bw * bh, 1))
            if not rule.accept((x, y, bw, bh), share, extent, w, h):
                continue
            if best is None or area > best[0]:
                best = (area, i)
        if best is None:
            return None
        area, i = best
        ys, xs = np.nonzero(labels == i)
        cu, cv = xs.mean(), ys.mean()
        j = int(np.argmin((xs - cu) ** 2 + (ys - cv) ** 2))
        x, y, bw, bh, _ = (int(a) for a in stats[i])
        return Sighting(area / float(h * w), (x, y, bw, bh), (int(xs[j]), int(ys[j])))

    def evidence(self, sighting: Sighting | None) -> float:
        """Target evidence in ``[0, 1]`` from a sighting's share of the image."""
        if sighting is None:
            return 0.0
        return min(1.0, math.sqrt(sighting.share / self.config.evidence_saturation))

    @staticmethod
    def openness(rgb: Image) -> float:
        """How far up the floor colour underfoot continues, in ``[0, 1]``."""
        h, w = rgb.shape[:2]
        band = rgb[:, w // 3 : max(w // 3 + 1, 2 * w // 3)].astype(np.int32)
        bottom = band[max(0, h - max(2, h // 16)) :]
        ref = np.median(bottom.reshape(-1, 3), axis=0)
        rows = np.median(np.abs(band - ref).max(axis=2), axis=1)
        run = 0
        for r in range(h - 1, -1, -1):
            if rows[r] > 25:
                break
            run += 1
        return float(min(1.0, run / (0.7 * h)))

    # -- roles ----------------------------------------------------------------
    def predict(self, grid: Image, target: str, k: int) -> dict[str, float]:
        """Scores per direction of a labelled grid."""
        cfg = self.config
        out: dict[str, float] = {}
        for n, tile in enumerate(split_grid(grid, k)):
            th, tw = tile.shape[:2]
            ignore = np.zeros((th, tw), dtype=bool)
            x0, y0, x1, y1 = label_box(tw, th)
            ignore[y0:y1, x0:x1] = True
            ev = self.evidence(self.sight(tile, target, ignore))
            raw = cfg.base_score + cfg.target_weight * ev + cfg.open_weight * self.openness(tile)
            out[str(n)] = round(float(np.clip(raw, 0.0, 10.0)), 1)
        return out

    def plan(self, image: Image, target: str) -> dict[str, Any]:
        """Detection flag and sub-goal for one view."""
        seen = self.sight(image, target)
        if seen is not None:
            return {"subgoal": f"the {target.replace('_', ' ')}", "detected": True}
        return {"subgoal": "the open space ahead", "detected": False}

    def goal(self, image: Image, target: str) -> dict[str, Any]:
        """The target's pixel in ``image``, or ``None``."""
        seen = self.sight(image, target)
        return {"pixel": None if seen is None else list(seen.pixel)}

    def act(self, image: Image, target: str, n: int, subgoal: str) -> dict[str, Any]:
        """The arrow to follow (1..n) or STOP."""
        seen = self.sight(image, target)
        label = target.replace("_", " ")
        if seen is not None and seen.share >= self.config.stop_share and label in subgoal.lower():
            return {"choice": "STOP"}
        discs = find_discs(image)[:n] if n > 0 else []
        if not discs:
            return {"choice": max(1, (n + 1) // 2)}
        discs.sort(key=lambda d: d[0])  # numbered left to right
        if seen is not None:
            u = seen.pixel[0]
            best = min(range(len(discs)), key=lambda i: (abs(discs[i][0] - u), i))
        else:
            best = min(range(len(discs)), key=lambda i: (discs[i][1], i))
        return {"choice": best + 1}

    # -- the chat interface ---------------------------------------------------
    def answer(self, messages: Sequence[Mapping[str, Any]]) -> str:
        """The reply text to an OpenAI-style conversation holding one of the four prompts.

        The prompt is the first user text that :func:`recognise_role` knows,
        and the image is the first image of the conversation. A repair
        follow-up is answered by answering the original prompt again. Any
        other conversation gets ``"OK"``.
        """
        texts, images = conversation_contents(messages)
        prompt = next((t for t in texts if recognise_role(t)), None)
        if prompt is None or not images:
            return "OK"
        role = recognise_role(prompt)
        image = decode_image(decode_data_url(images[0]))
        target = _category(_match(r"(?:home|searches) for an? ([a-z][a-z ]*?)\.", prompt) or "")
        if role == "predict":
            k = int(_match(r"shows (\d+) views", prompt) or 6)
            reply: dict[str, Any] = dict(self.predict(image, target, k))
        elif role == "plan":
            reply = self.plan(image, target)
        elif role == "goal":
            reply = self.goal(image, target)
        else:
            n = int(_match(r"shows (\d+) red arrows", prompt) or 0)
            subgoal = _match(r"sub-goal is: (.*)", prompt) or ""
            reply = self.act(image, target, n, subgoal)
        return json.dumps(reply)


def _match(pattern: str, text: str) -> str | None:
    m = re.search(pattern, text)
    return m.group(1) if m else None


def conversation_contents(messages: Sequence[Mapping[str, Any]]) -> tuple[list[str], list[str]]:
    """User texts and image URLs of a conversation, in order."""
    texts: list[str] = []
    images: list[str] = []
    for m in messages:
        if m.get("role") != "user":
            continue
        content = m.get("content")
        if isinstance(content, str):
            texts.append(content)
            continue
        for part in content or []:
            if part.get("type") == "text":
                texts.append(str(part.get("text", "")))
            elif part.get("type") == "image_url":
                url = part.get("image_url")
                images.append(str(url.get("url", "") if isinstance(url, dict) else url))
    return texts, images


def find_discs(image: Image) -> list[tuple[int, int]]:
    """Centres ``(u, v)`` of white discs with a red rim (the candidate numbers)."""
    rgb = image.astype(np.int32)
    white = (rgb.min(axis=2) >= 215).astype(np.uint8)
    contours, _ = cv2.findContours(white, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    h, w = white.shape
    out: list[tuple[int, int]] = []
    for contour in contours:
        area = cv2.contourArea(contour)
        perimeter = cv2.arcLength(contour, True)
        if area < 12 or area > 0.02 * h * w or perimeter <= 0:
            continue
        if 4.0 * math.pi * area / perimeter**2 < 0.6:  # not round enough
            continue
        (cx, cy), _ = cv2.minEnclosingCircle(contour)
        radius = math.sqrt(area / math.pi)
        red = 0
        for a in np.linspace(0.0, 2.0 * math.pi, 16, endpoint=False):
            for dr in (0.8, 1.6, 2.4):
                x = round(cx + (radius + dr) * math.cos(a))
                y = round(cy + (radius + dr) * math.sin(a))
                if 0 <= x < w and 0 <= y < h:
                    r, g, b = rgb[y, x]
                    if r > g + 50 and r > b + 50:
                        red += 1
                        break
        if red >= 6:
            out.append((round(cx), round(cy)))
    return out


class PixelVLMConfig(BaseModel):
    """Settings of ``vlm=pixel`` (``configs/vlm/pixel.yaml``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    backend: Literal["pixel"] = "pixel"
    image_format: Literal["jpeg", "png"] = "png"
    jpeg_quality: int = Field(90, ge=1, le=100)
    image_width: int | None = Field(None, ge=32, le=4096)
    engine: PixelEngineConfig = PixelEngineConfig()


class PixelVLM(ChatVLM):
    """The ``vlm=pixel`` backend: the pixel engine, in-process, on the images a chat VLM gets.

    It builds exactly the messages the ``openai`` backend would send and has
    the engine answer them, so ``vlm=pixel`` and ``vlm=openai`` against
    ``skillnav serve-vlm`` give the same answers (up to the server's faults).
    """

    def __init__(self, config: PixelVLMConfig | None = None) -> None:
        cfg = config or PixelVLMConfig()
        super().__init__(
            image_format=cfg.image_format,
            image_width=cfg.image_width,
            jpeg_quality=cfg.jpeg_quality,
        )
        self.config = cfg
        self.engine = PixelEngine(cfg.engine)

    def __repr__(self) -> str:
        return f"PixelVLM(image_format={self.config.image_format!r})"

    def _complete(self, role: Role, messages: list[Message]) -> Completion:
        return Completion(self.engine.answer(messages))


def make_pixel_vlm(**config: Any) -> PixelVLM:
    """Factory registered as ``pixel``: validate ``config`` and build the backend."""
    return PixelVLM(PixelVLMConfig(**config))
