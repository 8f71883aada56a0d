"""Turning a chat VLM's reply text into the values of the four roles' results.

Models wrap their JSON in Markdown fences, put prose around it, write numbers
as strings, forget a direction or answer ``NaN``. The rules below accept what
is unambiguous and reject the rest with a :class:`ReplyParseError` whose
message says what was wrong (the backend sends it back in its one repair
request, so it is written for the model to read).

JSON extraction (:func:`extract_json_object`)
    The first balanced ``{...}`` in the text that decodes to a JSON object
    wins; braces inside JSON strings do not count, and fences or prose around
    it are ignored. A candidate that is not strict JSON gets one relaxed
    retry: Python's ``True``/``False``/``None`` become JSON's, trailing commas
    are dropped, and single quotes become double quotes when the candidate
    has no double quote at all. Nothing is ever evaluated as Python.

Predict (:func:`parse_predict`)
    A direction key is any key with exactly one integer in it (``"3"``,
    ``"Direction 3"``, ``"angle_3"``); ``{"scores": [...]}`` or a nested
    object is unwrapped. A score is a number or a numeric string (booleans
    are not numbers). A score that is not finite or lies outside
    ``[0, ALPHA_MAX]`` is invalid. Missing or invalid directions get the mean
    of the valid ones and the result is marked ``partial``; no valid score at
    all is an error.

Plan (:func:`parse_plan`)
    ``detected`` (or ``flag``/``found``) is required: a boolean, 0/1 or
    ``"true"``/``"false"``/``"yes"``/``"no"``. ``subgoal`` (or ``subtask``)
    is whitespace-normalised and cut to 200 characters; when it is missing
    or blank it becomes ``"explore"`` and the result is ``partial``.

Goal (:func:`parse_goal`)
    ``pixel`` is ``null`` (reject) or ``[u, v]`` / ``{"u": .., "v": ..}``
    (``x``/``y`` too); top-level ``u``/``v`` also work. Coordinates are
    rounded and must lie inside the image the model was shown.

Act (:func:`parse_act`)
    ``choice`` (or ``action``/``arrow``/``number``) is ``"STOP"`` (any case)
    or an integral number or numeric string in ``[1, n]``.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from skillnav_core.vlm.types import ALPHA_MAX

__all__ = [
    "Parsed",
    "ReplyParseError",
    "extract_json_object",
    "parse_act",
    "parse_goal",
    "parse_plan",
    "parse_predict",
    "repair_instruction",
]

T = TypeVar("T")

#: Longest sub-goal kept from a reply (the result model allows 500).
MAX_SUBGOAL = 200

#: Sub-goal used when a Plan reply has none.
EXPLORE = "explore"


class ReplyParseError(ValueError):
    """A reply that cannot be turned into a result; the message says why."""


@dataclass(frozen=True)
class Parsed(Generic[T]):
    """A parsed value; ``partial`` when part of it was filled in by a documented rule."""

    value: T
    partial: bool = False
    note: str | None = None


# -- JSON extraction ----------------------------------------------------------
def _balanced_candidates(text: str) -> Iterator[str]:
    """Every balanced ``{...}`` substring, by start position; braces in strings are skipped."""
    for start, ch in enumerate(text):
        if ch != "{":
            continue
        depth, quote, escaped = 0, "", False
        for end in range(start, len(text)):
            c = text[end]
            if quote:
                if escaped:
                    escaped = False
                elif c == "\\":
                    escaped = True
                elif c == quote:
                    quote = ""
            elif c in "\"'":
                # Single quotes open strings too, so a relaxed candidate stays balanced;
                # an apostrophe in prose outside JSON never reaches here (we start at "{").
                quote = c
            elif c == "{":
                depth += 1
            elif c == "}":
                depth -= 1
                if depth == 0:
                    yield text[start : end + 1]
                    break


_PY_LITERALS = {"True": "true", "False": "false", "None": "null"}


def _relaxed(candidate: str) -> str:
    """A best-effort strict-JSON rewrite of a nearly-JSON candidate (see module docstring)."""
    out = candidate
    if '"' not in out:
        out = out.replace("'", '"')
    out = re.sub(r"\b(True|False|None)\b", lambda m: _PY_LITERALS[m.group(1)], out)
    out = re.sub(r",\s*([}\]])", r"\1", out)
    return out


def extract_json_object(text: str) -> dict[str, Any]:
    """The first JSON object in ``text`` (see the module docstring for the rules).

    :raises ReplyParseError: when there is none.
    """
    if not isinstance(text, str) or not text.strip():
        raise ReplyParseError("the reply is empty")
    for candidate in _balanced_candidates(text):
        for attempt in (candidate, _relaxed(candidate)):
            try:
                value = json.loads(attempt)
            except (json.JSONDecodeError, RecursionError):
                continue
            if isinstance(value, dict):
                return value
    raise ReplyParseError("the reply holds no JSON object")


def _lower_keys(obj: Mapping[str, Any]) -> dict[str, Any]:
    return {str(k).strip().lower().replace("-", "_").replace(" ", "_"): v for k, v in obj.items()}


def _first(obj: Mapping[str, Any], names: tuple[str, ...]) -> tuple[bool, Any]:
    keys = _lower_keys(obj)
    for name in names:
        if name in keys:
            return True, keys[name]
    return False, None


def _number(value: Any) -> float | None:
    """A float from a number or a numeric string; ``None`` for anything else (bools too)."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            return None
    return None


# -- Predict ------------------------------------------------------------------
_DIGITS = re.compile(r"\d+")


def _direction_index(key: str) -> int | None:
    found = _DIGITS.findall(str(key))
    return int(found[0]) if len(found) == 1 else None


def parse_predict(text: str, k: int) -> Parsed[tuple[float, ...]]:
    """``k`` scores from a Predict reply.

    :raises ReplyParseError: when no direction has a valid score.
    """
    obj: Any = extract_json_object(text)
    # Unwrap {"scores": {...}} / {"scores": [...]} and any single-key wrapper.
    if isinstance(obj, dict) and len(obj) == 1:
        (only,) = obj.values()
        if isinstance(only, dict | list):
            obj = only
    items: list[tuple[int, Any]]
    if isinstance(obj, list):
        items = list(enumerate(obj))
    else:
        items = [(i, v) for key, v in obj.items() if (i := _direction_index(key)) is not None]
    scores: dict[int, float] = {}
    invalid: list[int] = []
    for i, raw in items:
        if not 0 <= i < k or i in scores:
            continue  # out-of-range direction, or a duplicate (the first one wins)
        s = _number(raw)
        if s is None or not math.isfinite(s) or not 0.0 <= s <= ALPHA_MAX:
            invalid.append(i)
            continue
        scores[i] = s
    if not scores:
        raise ReplyParseError(
            f"no direction has a valid score; give each of the directions 0 to {k - 1} "
            f"a number from 0 to {ALPHA_MAX:g}"
        )
    missing = [i for i in range(k) if i not in scores]
    if not missing:
        return Parsed(tuple(scores[i] for i in range(k)))
    fill = sum(scores.values()) / len(scores)
    bad = sorted(set(invalid) & set(missing))
    note = f"directions {missing} missing or invalid (invalid: {bad}); filled with {fill:.2f}"
    return Parsed(tuple(scores.get(i, fill) for i in range(k)), partial=True, note=note)


# -- Plan ---------------------------------------------------------------------
_TRUE = {"true", "yes", "1", "y"}
_FALSE = {"false", "no", "0", "n"}


def _flag(value: Any) -> bool | None:
    if isinstance(value, bool):
        return value
    if isinstance(value, int | float) and value in (0, 1):
        return bool(value)
    if isinstance(value, str):
        word = value.strip().lower()
        if word in _TRUE:
            return True
        if word in _FALSE:
            return False
    return None


def parse_plan(text: str) -> Parsed[tuple[str, bool]]:
    """``(subgoal, detected)`` from a Plan reply.

    :raises ReplyParseError: when ``detected`` is missing or not a boolean.
    """
    obj = extract_json_object(text)
    found, raw_flag = _first(obj, ("detected", "flag", "found", "detection", "visible"))
    detected = _flag(raw_flag) if found else None
    if detected is None:
        raise ReplyParseError('"detected" must be true or false')
    _, raw_goal = _first(obj, ("subgoal", "sub_goal", "subtask", "sub_task", "goal"))
    subgoal = " ".join(raw_goal.split())[:MAX_SUBGOAL] if isinstance(raw_goal, str) else ""
    if not subgoal:
        return Parsed((EXPLORE, detected), partial=True, note=f"no sub-goal; used {EXPLORE!r}")
    return Parsed((subgoal, detected))


# -- Goal ---------------------------------------------------------------------
_NULLS = {"null", "none", "", "no"}


def _pixel_pair(value: Any) -> tuple[Any, Any] | None:
    if isinstance(value, list | tuple) and len(value) == 2:
        return value[0], value[1]
    if isinstance(value, dict):
        keys = _lower_keys(value)
        for a, b in (("u", "v"), ("x", "y"), ("column", "row")):
            if a in keys and b in keys:
                return keys[a], keys[b]
    return None


def parse_goal(text: str, width: int, height: int) -> Parsed[tuple[int, int] | None]:
    """The confirmed pixel ``(u, v)`` in a ``width x height`` image, or ``None`` (reject).

    :raises ReplyParseError: for a missing, malformed or out-of-image pixel.
    """
    obj = extract_json_object(text)
    found, raw = _first(obj, ("pixel", "point", "coordinates", "uv", "target"))
    if not found:
        pair = _pixel_pair(obj)
        if pair is None:
            raise ReplyParseError('the reply has no "pixel"; give [u, v] or null')
        raw = list(pair)
    if raw is None or (isinstance(raw, str) and raw.strip().lower() in _NULLS) or raw is False:
        return Parsed(None)
    pair = _pixel_pair(raw)
    if pair is None:
        raise ReplyParseError(f'"pixel" must be [u, v] or null, got {str(raw)[:60]!r}')
    u, v = _number(pair[0]), _number(pair[1])
    if u is None or v is None or not (math.isfinite(u) and math.isfinite(v)):
        raise ReplyParseError(f'"pixel" coordinates must be numbers, got {str(raw)[:60]!r}')
    ui, vi = round(u), round(v)
    if not (0 <= ui < width and 0 <= vi < height):
        raise ReplyParseError(
            f'"pixel" [{ui}, {vi}] is outside the image ({width} wide, {height} high)'
        )
    return Parsed((ui, vi))


# -- Act ----------------------------------------------------------------------
def parse_act(text: str, n: int) -> Parsed[int | str]:
    """The chosen arrow number in ``[1, n]``, or ``"STOP"``.

    :raises ReplyParseError: for a missing or out-of-range choice.
    """
    obj = extract_json_object(text)
    found, raw = _first(obj, ("choice", "action", "arrow", "number", "answer"))
    if not found:
        raise ReplyParseError('the reply has no "choice"')
    if isinstance(raw, str) and raw.strip().upper() == "STOP":
        return Parsed("STOP")
    number = _number(raw)
    if number is None or not math.isfinite(number) or number != int(number):
        raise ReplyParseError(f'"choice" must be an arrow number or "STOP", got {str(raw)[:40]!r}')
    choice = int(number)
    if not 1 <= choice <= n:
        raise ReplyParseError(f'"choice" {choice} is not an arrow; the arrows are 1 to {n}')
    return Parsed(choice)


# -- repair -------------------------------------------------------------------
_FORMATS: dict[str, str] = {
    "predict": '{{"0": <score>, "1": <score>, ..., "{last}": <score>}}',
    "plan": '{{"subgoal": "<a few words>", "detected": true or false}}',
    "goal": '{{"pixel": [u, v]}} or {{"pixel": null}}',
    "act": '{{"choice": <arrow number>}} or {{"choice": "STOP"}}',
}


def repair_instruction(role: str, reason: str, *, k: int = 6) -> str:
    """The follow-up message of the one repair request after an unusable reply."""
    form = _FORMATS[role].format(last=k - 1)
    return (
        f"Your previous answer could not be used: {reason}. "
        f"Reply again with one JSON object only, no other text, exactly in this form: {form}"
    )
