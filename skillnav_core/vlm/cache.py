"""The on-disk response cache of the chat VLM backends.

One JSON file per request, at ``<cache_dir>/<key[:2]>/<key>.json``. The key is
the sha256 of a canonical JSON document holding the base URL, the model, the
sampling parameters and the messages, where every image is replaced by the
sha256 of its encoded bytes (:func:`request_key`). A rerun of the same
episodes therefore sends no request at all.

An entry holds the reply text and the token counts the API reported for the
original call (``null`` when it reported none), never a credential. Writes
go to a temporary file in the same directory that is then renamed over the
target, so concurrent runs (threads or processes) never read half a file; a
damaged entry reads as a miss.

Modes: ``off`` (neither read nor write), ``read`` (hits are used, nothing is
written: for a shared, frozen cache) and ``readwrite`` (the default).

Default location: ``$SKILLNAV_CACHE_DIR`` when set, else
``$XDG_CACHE_HOME/skillnav/vlm``, else ``~/.cache/skillnav/vlm``.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

__all__ = ["CacheEntry", "CacheMode", "ResponseCache", "default_cache_dir", "request_key"]

CacheMode = Literal["off", "read", "readwrite"]

#: Bumped when the key recipe or the entry layout changes, so old entries miss.
CACHE_VERSION = 1


def default_cache_dir() -> Path:
    """Where the cache lives when the config does not say (see the module docstring)."""
    env = os.environ.get("SKILLNAV_CACHE_DIR")
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    return base / "skillnav" / "vlm"


def _canonical_messages(messages: Sequence[Mapping[str, Any]]) -> list[Any]:
    """Messages with each data-URL image replaced by the sha256 of its encoded bytes."""
    out: list[Any] = []
    for message in messages:
        content = message.get("content")
        if isinstance(content, list):
            parts = []
            for part in content:
                if part.get("type") == "image_url":
                    url = str(part["image_url"]["url"])
                    digest = hashlib.sha256(url.encode("ascii", "replace")).hexdigest()
                    parts.append({"type": "image_sha256", "sha256": digest})
                else:
                    parts.append(dict(part))
            out.append({"role": message.get("role"), "content": parts})
        else:
            out.append({"role": message.get("role"), "content": content})
    return out


def request_key(
    base_url: str,
    model: str,
    messages: Sequence[Mapping[str, Any]],
    params: Mapping[str, Any],
) -> str:
    """The cache key (hex sha256) of one chat request.

    The image hash is taken over the data URL, which is a fixed function of
    the encoded bytes and their format, so equal bytes give equal keys.
    """
    doc = {
        "v": CACHE_VERSION,
        "base_url": base_url.rstrip("/"),
        "model": model,
        "params": dict(params),
        "messages": _canonical_messages(messages),
    }
    blob = json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(blob.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class CacheEntry:
    """A stored reply and what the original call cost."""

    text: str
    prompt_tokens: int | None
    completion_tokens: int | None


def _count(value: Any) -> int | None:
    return None if value is None else int(value)


class ResponseCache:
    """Reply cache in a directory; see the module docstring."""

    def __init__(self, directory: str | Path | None = None, mode: CacheMode = "readwrite") -> None:
        if mode not in ("off", "read", "readwrite"):
            raise ValueError(f"cache mode must be off, read or readwrite, got {mode!r}")
        self.mode: CacheMode = mode
        self.directory = Path(directory).expanduser() if directory else default_cache_dir()

    def __repr__(self) -> str:
        return f"ResponseCache({str(self.directory)!r}, mode={self.mode!r})"

    @property
    def readable(self) -> bool:
        """Whether hits are used."""
        return self.mode != "off"

    @property
    def writable(self) -> bool:
        """Whether new replies are stored."""
        return self.mode == "readwrite"

    def path(self, key: str) -> Path:
        """File of ``key`` (sharded by its first two hex digits)."""
        return self.directory / key[:2] / f"{key}.json"

    def get(self, key: str) -> CacheEntry | None:
        """The entry of ``key``, or ``None`` (also for a damaged file or mode ``off``)."""
        if not self.readable:
            return None
        try:
            data = json.loads(self.path(key).read_text("utf-8"))
            return CacheEntry(
                text=str(data["text"]),
                prompt_tokens=_count(data["prompt_tokens"]),
                completion_tokens=_count(data["completion_tokens"]),
            )
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def put(self, key: str, entry: CacheEntry, *, model: str = "") -> None:
        """Store ``entry`` under ``key`` atomically (no-op unless ``readwrite``)."""
        if not self.writable:
            return
        target = self.path(key)
        target.parent.mkdir(parents=True, exist_ok=True)
        doc = {
            "v": CACHE_VERSION,
            "key": key,
            "model": model,
            "text": entry.text,
            "prompt_tokens": entry.prompt_tokens,
            "completion_tokens": entry.completion_tokens,
        }
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=".tmp-", suffix=".json")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump(doc, fh)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
