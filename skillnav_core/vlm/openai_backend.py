"""``vlm=openai``: a real VLM behind any OpenAI-compatible chat-completions API.

Gemini (Google's OpenAI-compatible endpoint), vLLM serving Qwen2.5-VL, Ollama,
OpenAI itself and ``skillnav serve-vlm`` all speak this protocol, so one
backend covers them; the presets in ``configs/vlm/`` differ only in their
settings. The official ``openai`` client does the HTTP. See
``docs/vlm-backends.md`` for commands.

The API key
    is read from the environment variable named by ``api_key_env`` when the
    backend is built, and is kept only inside the client. It is never part
    of the config, a repr, a log line, a cache entry or an error message
    (every message that could echo it is scrubbed by :func:`_Secret.scrub`).

Reliability
    Timeouts (``timeout_s``) and retries (``max_retries``) are the client's
    own: it retries connection errors, timeouts, 408, 409, 429 and 5xx with
    exponential backoff (0.5 s doubling, at most 8 s, minus up to 25 %
    jitter) and honours ``Retry-After``. A request that still fails becomes a
    documented fallback (see :mod:`skillnav_core.vlm.chat`). HTTP 401, 403
    and 404 raise :class:`VLMConfigError` at once: a bad key or an unknown
    model would waste every episode. :meth:`OpenAIVLM.check` makes one tiny
    request so that happens before the run starts.

Cache and budget
    Replies are cached on disk (:mod:`skillnav_core.vlm.cache`, default mode
    ``readwrite``). A :class:`Budget` prices usage with ``prices`` and stops
    the run at ``max_usd`` / ``max_tokens_total``; cache hits are free.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import openai
from pydantic import BaseModel, ConfigDict, Field, field_validator

from skillnav_core.vlm.cache import CacheEntry, CacheMode, ResponseCache, request_key
from skillnav_core.vlm.chat import (
    BudgetExceededError,
    ChatVLM,
    Completion,
    Message,
    VLMCallError,
    VLMConfigError,
    user_message,
)
from skillnav_core.vlm.hints import format_hints
from skillnav_core.vlm.imaging import data_url, encode_image, grid_shape, image_tiles
from skillnav_core.vlm.prompting import Role, estimate_tokens, render_prompt
from skillnav_core.vlm.types import Usage

__all__ = [
    "Budget",
    "BudgetEstimate",
    "BudgetExceededError",
    "CheckResult",
    "OpenAIVLM",
    "OpenAIVLMConfig",
    "Prices",
    "VLMConfigError",
    "make_openai_vlm",
]

#: The key placeholder sent when ``require_key`` is false and the variable is unset
#: (vLLM and Ollama accept any key; the client refuses to run without one).
PLACEHOLDER_KEY = "EMPTY"


class Prices(BaseModel):
    """USD per million input (prompt) and output (completion) tokens."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    input_per_m: float = Field(0.0, ge=0.0, allow_inf_nan=False)
    output_per_m: float = Field(0.0, ge=0.0, allow_inf_nan=False)

    def cost(self, prompt_tokens: int, completion_tokens: int) -> float:
        """USD for this many tokens."""
        return (prompt_tokens * self.input_per_m + completion_tokens * self.output_per_m) / 1e6


class OpenAIVLMConfig(BaseModel):
    """Settings of ``vlm=openai`` (``configs/vlm/openai.yaml`` lists them with comments)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    backend: Literal["openai"] = "openai"
    base_url: str = "https://api.openai.com/v1"
    model: str = "gpt-4o-mini"
    api_key_env: str = Field("OPENAI_API_KEY", min_length=1)
    require_key: bool = True
    temperature: float = Field(0.0, ge=0.0, le=2.0)
    max_tokens: int = Field(500, ge=1)
    reasoning_effort: Literal["none", "minimal", "low", "medium", "high"] | None = None
    timeout_s: float = Field(60.0, gt=0.0, allow_inf_nan=False)
    max_retries: int = Field(4, ge=0, le=20)
    image_format: Literal["jpeg", "png"] = "jpeg"
    jpeg_quality: int = Field(90, ge=1, le=100)
    image_width: int | None = Field(None, ge=32, le=4096)
    hint_roles: tuple[Role, ...] = ("predict", "plan")
    cache: CacheMode = "readwrite"
    cache_dir: str | None = None
    prices: Prices = Prices()
    max_usd: float | None = Field(None, ge=0.0)
    max_tokens_total: int | None = Field(None, ge=0)

    @field_validator("base_url")
    @classmethod
    def _check_url(cls, url: str) -> str:
        if not url.startswith(("http://", "https://")):
            raise ValueError(f"base_url must start with http:// or https://, got {url!r}")
        return url.rstrip("/")

    @field_validator("api_key_env")
    @classmethod
    def _check_env_name(cls, name: str) -> str:
        # A value that looks like a key rather than a variable name would end up in saved configs.
        if not name.replace("_", "").isalnum() or name.startswith(("sk-", "AIza")):
            raise ValueError(
                "api_key_env is the NAME of an environment variable (e.g. GEMINI_API_KEY), "
                "not the key itself"
            )
        return name


class _Secret:
    """Holds the API key; its repr and str never show it."""

    __slots__ = ("_value",)

    def __init__(self, value: str) -> None:
        self._value = value

    def __repr__(self) -> str:
        return "<secret>"

    __str__ = __repr__

    def reveal(self) -> str:
        """The key, for the client constructor only."""
        return self._value

    def scrub(self, text: str) -> str:
        """``text`` with the key and any 6+ character piece of it replaced by ``***``.

        Servers echo keys in error bodies, sometimes masked to a prefix and a
        suffix, so pieces are scrubbed too, longest first.
        """
        key = self._value
        if len(key) < 6 or key == PLACEHOLDER_KEY:
            return text.replace(key, "***") if len(key) >= 4 else text
        out = text
        for length in range(len(key), 5, -1):
            for start in range(len(key) - length + 1):
                piece = key[start : start + length]
                if piece in out:
                    out = out.replace(piece, "***")
        return out


@dataclass(frozen=True)
class CheckResult:
    """What :meth:`OpenAIVLM.check` found: the service answered and how fast."""

    model: str
    base_url: str
    latency_s: float
    reply: str


@dataclass(frozen=True)
class BudgetEstimate:
    """Projected spend of a run (an upper bound on calls: Goal counted at every step)."""

    calls: int
    prompt_tokens: int
    completion_tokens: int
    usd: float

    @property
    def total_tokens(self) -> int:
        """Prompt plus completion tokens."""
        return self.prompt_tokens + self.completion_tokens


class Budget:
    """A run's VLM spend: priced usage, checked against ``max_usd`` and ``max_tokens_total``.

    Thread-safe, so one instance can be shared by all the backends of a run.
    Cache hits cost nothing. :meth:`charge` adds a call and raises
    :class:`BudgetExceededError` once a limit is passed; :meth:`ensure_available`
    raises before a request when a limit is already reached, so a run
    overshoots by at most the calls in flight.
    """

    def __init__(
        self,
        prices: Prices | None = None,
        max_usd: float | None = None,
        max_tokens_total: int | None = None,
    ) -> None:
        self.prices = prices or Prices()
        self.max_usd = max_usd
        self.max_tokens_total = max_tokens_total
        self.spent_usd = 0.0
        self.spent_tokens = 0
        self.calls = 0
        self._lock = threading.Lock()

    @classmethod
    def from_config(cls, config: OpenAIVLMConfig | Mapping[str, Any]) -> Budget:
        """The budget that a backend config describes."""
        cfg = config if isinstance(config, OpenAIVLMConfig) else OpenAIVLMConfig(**config)
        return cls(cfg.prices, cfg.max_usd, cfg.max_tokens_total)

    def __repr__(self) -> str:
        return (
            f"Budget(spent_usd={self.spent_usd:.4f}, spent_tokens={self.spent_tokens}, "
            f"max_usd={self.max_usd}, max_tokens_total={self.max_tokens_total})"
        )

    def cost(self, usage: Usage) -> float:
        """USD of one call's usage (0 for a cache hit)."""
        if usage.cache_hit:
            return 0.0
        return self.prices.cost(usage.prompt_tokens, usage.completion_tokens)

    def _over(self, usd: float, tokens: int) -> str | None:
        if self.max_usd is not None and usd > self.max_usd:
            return f"${usd:.4f} exceeds vlm.max_usd = ${self.max_usd:g}"
        if self.max_tokens_total is not None and tokens > self.max_tokens_total:
            return f"{tokens} tokens exceed vlm.max_tokens_total = {self.max_tokens_total}"
        return None

    def ensure_available(self) -> None:
        """Raise :class:`BudgetExceededError` when a limit is already reached."""
        with self._lock:
            full_usd = self.max_usd is not None and self.spent_usd >= self.max_usd
            full_tok = (
                self.max_tokens_total is not None and self.spent_tokens >= self.max_tokens_total
            )
            if full_usd or full_tok:
                raise BudgetExceededError(
                    f"VLM budget used up (${self.spent_usd:.4f}, {self.spent_tokens} tokens; "
                    f"limits max_usd={self.max_usd}, max_tokens_total={self.max_tokens_total}); "
                    "raise the limit or resume later (finished episodes are kept)"
                )

    def charge(self, usage: Usage) -> None:
        """Add one call; raise :class:`BudgetExceededError` when a limit is now exceeded."""
        tokens = 0 if usage.cache_hit else usage.total_tokens
        with self._lock:
            self.calls += 1
            self.spent_usd += self.cost(usage)
            self.spent_tokens += tokens
            why = self._over(self.spent_usd, self.spent_tokens)
        if why:
            raise BudgetExceededError(f"VLM budget exceeded: {why}")

    def estimate(
        self,
        episodes: int,
        steps: int,
        *,
        k: int = 6,
        image_width: int = 256,
        aspect: float = 0.75,
        n_hints: int = 3,
        completion_tokens_per_call: int = 40,
        target: str = "tv monitor",
    ) -> BudgetEstimate:
        """Projected spend of ``episodes`` x ``steps`` with all four roles at every step.

        Prompt tokens use the project's estimate on the real prompts (with
        ``n_hints`` typical hint lines in Predict and Plan, and the grid's
        image tiles); completions are ``completion_tokens_per_call`` each
        (the roles answer in a short JSON object). Cache hits are ignored, so
        this is an upper bound for a rerun.
        """
        if episodes < 0 or steps < 0:
            raise ValueError("episodes and steps must be >= 0")
        hints = format_hints(["tell the target apart from a similar looking object"] * n_hints)
        rows, cols = grid_shape(k)
        tile_h = round(image_width * aspect)
        grid_tiles = image_tiles(cols * image_width, rows * tile_h)
        view_tiles = image_tiles(image_width, tile_h)
        prompts = {
            "predict": (
                render_prompt("predict", target=target, k=k, last=k - 1, max_score=10, hints=hints),
                grid_tiles,
            ),
            "plan": (render_prompt("plan", target=target, previous="x" * 30, hints=hints), 1),
            "goal": (
                render_prompt("goal", target=target, width=image_width, height=tile_h, hints=""),
                view_tiles,
            ),
            "act": (
                render_prompt("act", target=target, subgoal="x" * 30, n_candidates=5, hints=""),
                view_tiles,
            ),
        }
        per_step = sum(estimate_tokens(text, tiles) for text, tiles in prompts.values())
        calls = episodes * steps * len(prompts)
        prompt_tokens = episodes * steps * per_step
        completion_tokens = calls * completion_tokens_per_call
        usd = self.prices.cost(prompt_tokens, completion_tokens)
        return BudgetEstimate(calls, prompt_tokens, completion_tokens, usd)

    def check_estimate(self, episodes: int, steps: int, **kwargs: Any) -> BudgetEstimate:
        """:meth:`estimate`, raising :class:`BudgetExceededError` when it exceeds a limit."""
        est = self.estimate(episodes, steps, **kwargs)
        why = self._over(est.usd, est.total_tokens)
        if why:
            raise BudgetExceededError(
                f"the run is projected to cost up to ${est.usd:.2f} / {est.total_tokens} tokens "
                f"({est.calls} calls): {why}; lower the episode count or raise the limit"
            )
        return est


class OpenAIVLM(ChatVLM):
    """The ``vlm=openai`` backend; see the module docstring.

    :param config: validated settings.
    :param budget: an optional run-wide :class:`Budget` charged for every call
        this backend makes (share one instance between all backends of a run).
    :raises VLMConfigError: when the key's environment variable is unset.
    """

    def __init__(self, config: OpenAIVLMConfig | None = None, *, budget: Budget | None = None):
        cfg = config or OpenAIVLMConfig()
        super().__init__(
            image_format=cfg.image_format,
            image_width=cfg.image_width,
            hint_roles=cfg.hint_roles,
            jpeg_quality=cfg.jpeg_quality,
        )
        self.config = cfg
        self.budget = budget
        self.cache = ResponseCache(cfg.cache_dir, cfg.cache)
        key = os.environ.get(cfg.api_key_env, "")
        if not key:
            if cfg.require_key:
                raise VLMConfigError(
                    f"vlm.api_key_env: the environment variable {cfg.api_key_env} is not set; "
                    f"export {cfg.api_key_env}=<your key> (or set vlm.require_key=false for a "
                    "local server that needs no key)"
                )
            key = PLACEHOLDER_KEY
        self._secret = _Secret(key)
        self._client = openai.OpenAI(
            api_key=key,
            base_url=cfg.base_url,
            timeout=cfg.timeout_s,
            max_retries=cfg.max_retries,
        )

    def __repr__(self) -> str:
        return (
            f"OpenAIVLM(model={self.config.model!r}, base_url={self.config.base_url!r}, "
            f"cache={self.config.cache!r})"
        )

    def close(self) -> None:
        """Close the HTTP connection pool."""
        self._client.close()

    # -- requests -------------------------------------------------------------
    def _params(self, max_tokens: int | None = None) -> dict[str, Any]:
        params: dict[str, Any] = {
            "temperature": self.config.temperature,
            "max_tokens": self.config.max_tokens if max_tokens is None else max_tokens,
        }
        if self.config.reasoning_effort is not None:
            params["reasoning_effort"] = self.config.reasoning_effort
        return params

    def _config_error(self, exc: openai.APIStatusError) -> VLMConfigError:
        cfg = self.config
        detail = self._secret.scrub(_short(exc))
        status = exc.status_code
        if status == 401:
            fix = (
                f"the API key in ${cfg.api_key_env} was rejected; check it and that it belongs "
                f"to {cfg.base_url}"
            )
        elif status == 403:
            fix = (
                f"the key in ${cfg.api_key_env} may not use model {cfg.model!r} "
                "(permission denied); enable the API or pick another model"
            )
        else:
            fix = (
                f"model {cfg.model!r} or the endpoint {cfg.base_url} was not found; "
                "check vlm.model and vlm.base_url (it usually ends in /v1)"
            )
        return VLMConfigError(f"vlm: HTTP {status}: {fix}. Server said: {detail}")

    def _send(self, messages: list[Message], params: Mapping[str, Any]) -> Any:
        """One chat request through the client (it retries); errors are classified here."""
        try:
            return self._client.chat.completions.create(
                model=self.config.model,
                messages=messages,  # type: ignore[arg-type]
                **params,
            )
        except (
            openai.AuthenticationError,
            openai.PermissionDeniedError,
            openai.NotFoundError,
        ) as exc:
            raise self._config_error(exc) from None
        except openai.APIStatusError as exc:
            raise VLMCallError(
                self._secret.scrub(f"HTTP {exc.status_code}: {_short(exc)}")
            ) from None
        except openai.APITimeoutError:
            raise VLMCallError(
                f"timed out after {self.config.timeout_s:g} s ({self.config.max_retries} retries)"
            ) from None
        except openai.APIConnectionError as exc:
            raise VLMCallError(self._secret.scrub(f"connection failed: {_short(exc)}")) from None
        except openai.OpenAIError as exc:  # a malformed response body, for instance
            raise VLMCallError(self._secret.scrub(f"{type(exc).__name__}: {_short(exc)}")) from None

    def _complete(self, role: Role, messages: list[Message]) -> Completion:
        params = self._params()
        key = request_key(self.config.base_url, self.config.model, messages, params)
        hit = self.cache.get(key)
        if hit is not None:
            return Completion(hit.text, hit.prompt_tokens, hit.completion_tokens, cache_hit=True)
        if self.budget is not None:
            self.budget.ensure_available()
        response = self._send(messages, params)
        choices = getattr(response, "choices", None) or []
        text = (choices[0].message.content or "") if choices else ""
        usage = getattr(response, "usage", None)
        prompt_tokens = getattr(usage, "prompt_tokens", None) if usage else None
        completion_tokens = getattr(usage, "completion_tokens", None) if usage else None
        entry = CacheEntry(text, prompt_tokens, completion_tokens)
        self.cache.put(key, entry, model=self.config.model)
        return Completion(text, prompt_tokens, completion_tokens)

    def _on_reply(self, reply: Completion, prompt_tokens: int, completion_tokens: int) -> None:
        """Charge the budget for a request that reached the service (cache hits are free)."""
        if self.budget is not None and not reply.cache_hit:
            usage = Usage(
                prompt_tokens=prompt_tokens,
                completion_tokens=completion_tokens,
                images=0,
                latency_s=0.0,
            )
            self.budget.charge(usage)

    # -- pre-flight -----------------------------------------------------------
    def check(self, *, image: bool = True) -> CheckResult:
        """One cheap request (1 output token) that fails loudly on a bad setup.

        With ``image`` the request carries a 32x32 picture, so a model that
        cannot take images is caught too. It bypasses the cache and the budget.

        :raises VLMConfigError: for a rejected key, a forbidden or unknown
            model, an unreachable server, or a server that refuses images.
        """
        import numpy as np

        start = time.perf_counter()
        text = "This is a connection check. Reply with the single word OK."
        if image:
            pixels = np.full((32, 32, 3), 128, dtype=np.uint8)
            url = data_url(encode_image(pixels, self.config.image_format), self.config.image_format)
            messages: list[Message] = [user_message(text, url)]
        else:
            messages = [{"role": "user", "content": text}]
        try:
            response = self._send(messages, self._params(max_tokens=1))
        except VLMCallError as exc:
            hint = (
                " (does the model accept images? try another model)"
                if "HTTP 400" in str(exc) or "HTTP 422" in str(exc)
                else ""
            )
            raise VLMConfigError(
                f"vlm: the check request to {self.config.base_url} (model "
                f"{self.config.model!r}) failed: {exc}{hint}"
            ) from None
        choices = getattr(response, "choices", None) or []
        reply = (choices[0].message.content or "") if choices else ""
        return CheckResult(
            self.config.model, self.config.base_url, time.perf_counter() - start, reply
        )


def _short(exc: BaseException, limit: int = 300) -> str:
    """A one-line, bounded description of an exception."""
    text = " ".join(str(exc).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def make_openai_vlm(*, budget: Budget | None = None, **config: Any) -> OpenAIVLM:
    """Factory registered as ``openai``: validate ``config`` and build the backend.

    No request is made here (the runner validates configs by building one
    backend); call :meth:`OpenAIVLM.check` for the pre-flight request.

    :param budget: a run-wide :class:`Budget` to charge (not a config key).
    """
    return OpenAIVLM(OpenAIVLMConfig(**config), budget=budget)
