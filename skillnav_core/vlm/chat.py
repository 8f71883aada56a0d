"""The four roles over a chat-completion transport: images, prompts, parsing, repair, fallback.

:class:`ChatVLM` implements the :class:`~skillnav_core.vlm.backend.VLMBackend`
protocol once for every backend that talks to a model in OpenAI chat
messages; a subclass supplies only :meth:`ChatVLM._complete`, which sends one
request and returns the reply text (the OpenAI-compatible HTTP backend, or
the in-process pixel engine).

What each role sends (one user message: the prompt text, then one image):

* **Predict**: the K views in one labelled grid (:func:`~skillnav_core.vlm.imaging.panorama_grid`,
  each tile ``image_width`` wide, or as wide as a view when that is unset).
* **Plan** and **Goal**: the chosen view, resized to ``image_width`` (when set). The Goal
  prompt names the size of the image *sent*; the answer is scaled back to
  the view's own pixels.
* **Act**: the chosen view with the numbered candidate arrows
  (:func:`~skillnav_core.vlm.candidates.draw_candidates`), resized.

Prompts come from the prompt files (:func:`~skillnav_core.vlm.prompting.render_prompt`);
the ``{hints}`` slot carries the episode's experience hints in the roles of
``hint_roles`` (Predict and Plan, as in the paper) and is empty elsewhere.

Unusable replies and failed calls (the documented fallbacks)
    A reply that cannot be parsed (:mod:`~skillnav_core.vlm.parsing`) is
    retried **once**, with the reply and a repair instruction appended to the
    conversation. If that fails too, or the transport fails after its own
    retries, the step goes on with a fallback and ``usage.fallback = True``,
    ``usage.error`` saying why:

    ========  =============================================================
    Predict   every direction 5.0 (uniform: the map and the skills decide)
    Plan      sub-goal ``"explore"``, ``detected = False``
    Goal      ``None`` (reject: a made-up pixel could form a false anchor)
    Act       the longest candidate (ties: the lower number)
    ========  =============================================================

    A reply that parses but needed a documented fill-in (a missing Predict
    direction, a missing sub-goal) has ``fallback = True`` and no error.
    Nothing is ever chosen at random.

Errors that a retry cannot fix (:class:`VLMConfigError`: a bad key, an unknown
model) and :class:`BudgetExceededError` are raised, never turned into fallbacks.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

from skillnav_core.errors import ConfigError, FatalRunError
from skillnav_core.state import EpisodeSpec, Panorama, View
from skillnav_core.vlm.candidates import draw_candidates
from skillnav_core.vlm.hints import format_hints
from skillnav_core.vlm.imaging import (
    Image,
    ImageFormat,
    data_url,
    encode_image,
    image_tiles,
    panorama_grid,
    resize_to_width,
)
from skillnav_core.vlm.parsing import (
    EXPLORE,
    Parsed,
    ReplyParseError,
    parse_act,
    parse_goal,
    parse_plan,
    parse_predict,
    repair_instruction,
)
from skillnav_core.vlm.prompting import Role, estimate_tokens, render_prompt
from skillnav_core.vlm.types import (
    ALPHA_MAX,
    ActResult,
    Candidate,
    GoalResult,
    PlanResult,
    PredictResult,
    Usage,
)

__all__ = [
    "BudgetExceededError",
    "ChatVLM",
    "Completion",
    "VLMCallError",
    "VLMConfigError",
]

T = TypeVar("T")

#: Predict's fallback score for every direction.
UNIFORM_SCORE = 5.0

Message = dict[str, Any]


class VLMConfigError(ConfigError, FatalRunError):
    """The VLM service refused the configuration (key, permission, model); fix it and rerun.

    Raised by ``check()`` before a run and by any call that gets HTTP 401, 403
    or 404, because no retry can fix those.
    """


class BudgetExceededError(FatalRunError, RuntimeError):
    """The run's VLM spend reached ``max_usd`` or ``max_tokens_total``."""


class VLMCallError(RuntimeError):
    """One request failed after the transport's own retries (timeout, 429, 5xx, connection)."""


@dataclass(frozen=True)
class Completion:
    """One reply of the transport and what it cost (``None``: the API did not say)."""

    text: str
    prompt_tokens: int | None = None
    completion_tokens: int | None = None
    cache_hit: bool = False


def _label(category: str) -> str:
    return category.replace("_", " ")


def user_message(text: str, image_url: str) -> Message:
    """One user turn: the prompt text, then one image as an OpenAI content part."""
    return {
        "role": "user",
        "content": [
            {"type": "text", "text": text},
            {"type": "image_url", "image_url": {"url": image_url}},
        ],
    }


class ChatVLM:
    """Role logic shared by the chat backends; subclasses implement :meth:`_complete`.

    :param image_format: ``jpeg`` or ``png`` for every image sent.
    :param image_width: width each view is resized to before sending (a grid
        tile for Predict); ``None`` sends views at their own size.
    :param hint_roles: the roles whose prompt carries the experience hints.
    :param jpeg_quality: JPEG quality, 1 to 100.
    """

    def __init__(
        self,
        *,
        image_format: ImageFormat = "jpeg",
        image_width: int | None = None,
        hint_roles: Sequence[Role] = ("predict", "plan"),
        jpeg_quality: int = 90,
    ) -> None:
        self.image_format: ImageFormat = image_format
        self.image_width = None if image_width is None else int(image_width)
        self.hint_roles = tuple(hint_roles)
        self.jpeg_quality = int(jpeg_quality)
        self._target = ""
        self._hints: tuple[str, ...] = ()
        self._step = -1

    # -- transport (subclasses) -----------------------------------------------
    def _complete(self, role: Role, messages: list[Message]) -> Completion:
        """Send one chat request and return its reply.

        :raises VLMCallError: when the request failed for good (becomes a fallback).
        :raises VLMConfigError: when no retry can help (propagates).
        """
        raise NotImplementedError

    def _on_reply(self, reply: Completion, prompt_tokens: int, completion_tokens: int) -> None:
        """Called once per reply with its (reported or estimated) tokens; for budgets."""

    # -- protocol -------------------------------------------------------------
    @property
    def step(self) -> int:
        """Index of the current step (0 after the first ``predict``)."""
        return max(self._step, 0)

    def reset(self, episode: EpisodeSpec, target: str, hints: Sequence[str]) -> None:
        """Start an episode: keep the target and the hint texts for the prompts."""
        self._target = target
        self._hints = tuple(str(h) for h in hints)
        self._step = -1

    def predict(self, views: Panorama, target: str) -> PredictResult:
        """Score the K views from one labelled grid image; opens a new step."""
        self._step += 1
        k = len(views)
        width = self.image_width or views[0].intrinsics.width
        grid = panorama_grid([v.rgb for v in views.views], width)
        prompt = render_prompt(
            "predict",
            target=_label(target),
            k=k,
            last=k - 1,
            max_score=int(ALPHA_MAX),
            hints=self._hints_for("predict"),
        )
        parsed, usage = self._ask("predict", prompt, grid, lambda t: parse_predict(t, k), k=k)
        scores = (UNIFORM_SCORE,) * k if parsed is None else parsed.value
        return PredictResult.model_validate({"scores": scores, "usage": usage}, context={"k": k})

    def plan(self, view: View, target: str, previous: str | None) -> PlanResult:
        """Sub-goal and detection flag for the chosen view."""
        image = self._fit(view.rgb)
        prompt = render_prompt(
            "plan",
            target=_label(target),
            previous=previous or "none",
            hints=self._hints_for("plan"),
        )
        parsed, usage = self._ask("plan", prompt, image, parse_plan)
        subgoal, detected = (EXPLORE, False) if parsed is None else parsed.value
        return PlanResult(subgoal=subgoal, detected=detected, usage=usage)

    def goal(self, view: View, target: str) -> GoalResult:
        """Confirm the target's pixel, or reject; the pixel is in the view's own coordinates."""
        image = self._fit(view.rgb)
        h, w = image.shape[:2]
        prompt = render_prompt(
            "goal", target=_label(target), width=w, height=h, hints=self._hints_for("goal")
        )
        parsed, usage = self._ask("goal", prompt, image, lambda t: parse_goal(t, w, h))
        pixel = None if parsed is None else parsed.value
        k = view.intrinsics
        if pixel is not None:
            # Back to the view's pixels; the centre of the sent pixel maps to the view.
            u = min(k.width - 1, int((pixel[0] + 0.5) * k.width / w))
            v = min(k.height - 1, int((pixel[1] + 0.5) * k.height / h))
            pixel = (u, v)
        return GoalResult.model_validate(
            {"pixel": pixel, "usage": usage}, context={"width": k.width, "height": k.height}
        )

    def act(self, view: View, candidates: Sequence[Candidate], subgoal: str) -> ActResult:
        """Choose a numbered candidate arrow, or STOP.

        :raises ValueError: without candidates (the agent turns elsewhere instead).
        """
        if not candidates:
            raise ValueError(
                "act() needs at least one candidate; turn to another direction when a view has none"
            )
        n = max(c.index for c in candidates)
        image = self._fit(draw_candidates(view, candidates))
        prompt = render_prompt(
            "act",
            target=_label(self._target),
            subgoal=subgoal,
            n_candidates=len(candidates),
            hints=self._hints_for("act"),
        )
        parsed, usage = self._ask("act", prompt, image, lambda t: parse_act(t, n))
        if parsed is None:
            choice: int | str = min(candidates, key=lambda c: (-c.distance, c.index)).index
        else:
            choice = parsed.value
        return ActResult.model_validate(
            {"choice": choice, "usage": usage}, context={"n_candidates": n}
        )

    # -- internals ------------------------------------------------------------
    def _hints_for(self, role: Role) -> str:
        return format_hints(self._hints) if role in self.hint_roles else ""

    def _fit(self, image: Image) -> Image:
        return image if self.image_width is None else resize_to_width(image, self.image_width)

    def encode(self, image: Image) -> str:
        """The data URL of ``image`` in the configured format."""
        return data_url(
            encode_image(image, self.image_format, self.jpeg_quality), self.image_format
        )

    def _ask(
        self,
        role: Role,
        prompt: str,
        image: Image,
        parse: Any,
        *,
        k: int = 6,
    ) -> tuple[Parsed[Any] | None, Usage]:
        """One role's conversation: a request, at most one repair, then a fallback.

        Returns the parsed reply (``None`` means: use the role's fallback) and
        the usage summed over the requests made.
        """
        start = time.perf_counter()
        tiles = image_tiles(image.shape[1], image.shape[0])
        messages = [user_message(prompt, self.encode(image))]
        tally = _Tally()
        parsed: Parsed[Any] | None = None
        error: str | None = None
        for attempt in range(2):
            try:
                reply = self._complete(role, messages)
            except VLMCallError as exc:
                error = f"{role}: request failed: {exc}"
                break
            self._on_reply(reply, *tally.add(reply, messages, tiles))
            try:
                parsed = parse(reply.text)
                break
            except ReplyParseError as exc:
                if attempt == 1:
                    error = f"{role}: unusable reply after one repair: {exc}"
                    break
                messages = [
                    *messages,
                    {"role": "assistant", "content": reply.text},
                    {"role": "user", "content": repair_instruction(role, str(exc), k=k)},
                ]
        usage = Usage(
            prompt_tokens=tally.prompt_tokens,
            completion_tokens=tally.completion_tokens,
            images=tally.images,
            latency_s=time.perf_counter() - start,
            cache_hit=tally.requests > 0 and tally.hits == tally.requests,
            fallback=parsed is None or parsed.partial,
            error=error,
        )
        return parsed, usage


class _Tally:
    """Tokens, images and cache hits summed over the requests of one role call."""

    def __init__(self) -> None:
        self.prompt_tokens = 0
        self.completion_tokens = 0
        self.images = 0
        self.requests = 0
        self.hits = 0

    def add(self, reply: Completion, messages: list[Message], tiles: int) -> tuple[int, int]:
        """Account one reply, estimating what the API did not report; its (prompt, completion)."""
        images = sum(
            1
            for m in messages
            if isinstance(m["content"], list)
            for p in m["content"]
            if p.get("type") == "image_url"
        )
        if reply.prompt_tokens is None:
            text = "".join(_texts(messages))
            prompt_tokens = estimate_tokens(text, images * tiles)
        else:
            prompt_tokens = reply.prompt_tokens
        if reply.completion_tokens is None:
            completion_tokens = estimate_tokens(reply.text)
        else:
            completion_tokens = reply.completion_tokens
        prompt_tokens = max(0, int(prompt_tokens))
        completion_tokens = max(0, int(completion_tokens))
        self.prompt_tokens += prompt_tokens
        self.completion_tokens += completion_tokens
        self.images += images
        self.requests += 1
        self.hits += int(reply.cache_hit)
        return prompt_tokens, completion_tokens


def _texts(messages: list[Message]) -> list[str]:
    out: list[str] = []
    for m in messages:
        content = m["content"]
        if isinstance(content, str):
            out.append(content)
        else:
            out.extend(str(p.get("text", "")) for p in content if p.get("type") == "text")
    return out
