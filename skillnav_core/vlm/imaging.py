"""Images as a chat VLM receives them: the labelled panorama grid, resizing, data URLs.

The real backends (``vlm=openai``) and the pixel-only VLM (``vlm=pixel`` and
``skillnav serve-vlm``) must agree on how a panorama becomes one picture, so
both use this module:

* :func:`grid_shape` fixes the layout: one row up to three views, two rows up
  to eight (``2x3`` for K = 6), then rows of four.
* :func:`panorama_grid` resizes every view to one tile width, pastes them row
  by row in direction order and writes ``"Direction N"`` in a black box at the
  top-left corner of each tile (:func:`label_box` says where, so a reader of
  the grid can mask it).
* :func:`split_grid` cuts a grid back into its tiles.

Images are RGB ``uint8`` arrays everywhere in SkillNav; OpenCV wants BGR, so
the encoders and decoders here convert at the boundary and nowhere else.
"""

from __future__ import annotations

import base64
import binascii
import math
from collections.abc import Sequence
from typing import Literal

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = [
    "Image",
    "ImageFormat",
    "data_url",
    "decode_data_url",
    "decode_image",
    "encode_image",
    "grid_shape",
    "image_tiles",
    "label_box",
    "panorama_grid",
    "resize_to_width",
    "split_grid",
]

Image = NDArray[np.uint8]
ImageFormat = Literal["jpeg", "png"]

#: Side of one billing tile (Gemini's 768 px figure, as in ``prompting.TOKENS_PER_IMAGE``).
TILE_SIDE = 768

_MIME: dict[str, str] = {"jpeg": "image/jpeg", "png": "image/png"}


def grid_shape(k: int) -> tuple[int, int]:
    """``(rows, cols)`` of the grid for ``k`` views: 1 row up to 3, 2 rows up to 8, else 4 a row."""
    if k < 1:
        raise ValueError(f"a grid needs at least one view, got k={k}")
    rows = 1 if k <= 3 else 2 if k <= 8 else math.ceil(k / 4)
    return rows, math.ceil(k / rows)


def label_box(tile_width: int, tile_height: int) -> tuple[int, int, int, int]:
    """``(x0, y0, x1, y1)`` of the label box at the top-left of a tile."""
    unit = max(tile_height / 480.0, 0.25)
    return 0, 0, min(tile_width, round(190 * unit)), min(tile_height, round(34 * unit))


def resize_to_width(image: Image, width: int) -> Image:
    """``image`` scaled to ``width`` pixels wide, keeping its aspect ratio (a copy if equal)."""
    h, w = image.shape[:2]
    if width == w:
        return np.ascontiguousarray(image.copy())
    height = max(1, round(h * width / w))
    # INTER_AREA is the right filter for shrinking; INTER_LINEAR for enlarging.
    interp = cv2.INTER_AREA if width < w else cv2.INTER_LINEAR
    return np.asarray(cv2.resize(image, (width, height), interpolation=interp), dtype=np.uint8)


def panorama_grid(images: Sequence[Image], tile_width: int = 640) -> Image:
    """One RGB image holding ``images`` in a labelled grid (see the module docstring).

    Every view is resized to ``tile_width`` (all views share one size, so the
    first view's aspect ratio fixes the tile height). Empty cells stay black.
    """
    if not images:
        raise ValueError("panorama_grid needs at least one image")
    rows, cols = grid_shape(len(images))
    tiles = [resize_to_width(np.asarray(img, dtype=np.uint8), tile_width) for img in images]
    th = tiles[0].shape[0]
    grid = np.zeros((rows * th, cols * tile_width, 3), dtype=np.uint8)
    unit = max(th / 480.0, 0.25)
    x0, y0, x1, y1 = label_box(tile_width, th)
    for n, tile in enumerate(tiles):
        if tile.shape[0] != th:
            tile = np.asarray(
                cv2.resize(tile, (tile_width, th), interpolation=cv2.INTER_AREA), dtype=np.uint8
            )
        r, c = divmod(n, cols)
        cell = grid[r * th : (r + 1) * th, c * tile_width : (c + 1) * tile_width]
        cell[:] = tile
        cv2.rectangle(cell, (x0, y0), (x1 - 1, y1 - 1), (0, 0, 0), -1)
        cv2.putText(
            cell,
            f"Direction {n}",
            (round(8 * unit), round(25 * unit)),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.8 * unit,
            (255, 255, 255),
            max(1, round(2 * unit)),
            cv2.LINE_AA,
        )
    return grid


def split_grid(grid: Image, k: int) -> list[Image]:
    """The ``k`` tiles of a grid made by :func:`panorama_grid`, in direction order."""
    rows, cols = grid_shape(k)
    h, w = grid.shape[:2]
    th, tw = h // rows, w // cols
    cells = [divmod(n, cols) for n in range(k)]
    return [grid[r * th : (r + 1) * th, c * tw : (c + 1) * tw] for r, c in cells]


def image_tiles(width: int, height: int) -> int:
    """Billing tiles of a ``width x height`` image (768 px squares), for the token estimate."""
    return max(1, math.ceil(width / TILE_SIDE)) * max(1, math.ceil(height / TILE_SIDE))


def encode_image(image: Image, fmt: ImageFormat = "jpeg", quality: int = 90) -> bytes:
    """Encode an RGB image as JPEG or PNG bytes with OpenCV."""
    bgr = cv2.cvtColor(np.ascontiguousarray(image, dtype=np.uint8), cv2.COLOR_RGB2BGR)
    if fmt == "jpeg":
        ok, buf = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    elif fmt == "png":
        ok, buf = cv2.imencode(".png", bgr)
    else:
        raise ValueError(f"image format must be 'jpeg' or 'png', got {fmt!r}")
    if not ok:
        raise ValueError(f"OpenCV could not encode a {image.shape} image as {fmt}")
    return bytes(buf.tobytes())


def decode_image(data: bytes) -> Image:
    """Decode JPEG/PNG (or anything OpenCV reads) bytes into an RGB image."""
    bgr = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_COLOR)
    if bgr is None:
        raise ValueError("the image bytes could not be decoded")
    return np.asarray(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), dtype=np.uint8)


def data_url(data: bytes, fmt: ImageFormat) -> str:
    """A ``data:image/...;base64,...`` URL for encoded image bytes."""
    return f"data:{_MIME[fmt]};base64,{base64.b64encode(data).decode('ascii')}"


def decode_data_url(url: str) -> bytes:
    """The bytes of a base64 ``data:`` URL.

    :raises ValueError: for a URL that is not a base64 data URL (a remote
        ``https://`` image is refused: nothing is fetched from the network).
    """
    head, sep, payload = url.partition(",")
    if not sep or not head.startswith("data:") or not head.endswith(";base64"):
        raise ValueError("only base64 data: URLs are accepted as images")
    try:
        return base64.b64decode(payload, validate=True)
    except (binascii.Error, ValueError):
        raise ValueError("the data URL's base64 payload is malformed") from None
