"""The simulated VLM (``vlm=sim``): a seeded, documented stand-in for a real model.

It answers the four roles from the buffers of the views it is handed and
nothing else: their depth, their segmentation ids and ``labels``, and their
camera (to turn a pixel into a bearing). It never sees the scene, the
episode's ground truth or any view it was not given. Its imperfections are
explicit and seeded (``docs/vlm.md`` has the full model):

* **Predict** scores a direction from the target pixels it shows, the
  co-occurring objects and room cues of a prior table, how open it is, and
  Gaussian noise; a look-alike counts as the target at a confusion rate.
* **Plan** detects a visible target with a recall below one that grows with
  its size in the image, and falsely detects a look-alike at a confusion rate.
* **Goal** confirms a visible target (recall below one) with a noisy pixel on
  it, or confirms a look-alike (a false positive), or rejects.
* **Act** points at the sub-goal (the confirmed pixel, the Plan's focus, or
  the most open candidate) and picks another candidate at an error rate.

Experience hints lower a look-alike confusion only when a loaded hint names
that look-alike (the rate is multiplied by ``hint_factor``), and only for the
roles whose prompts carry the hints (``hint_roles``, Predict and Plan as in
the paper).

Randomness: each call draws from its own ``numpy.random.Generator`` seeded by
``SeedSequence((config.seed, episode.seed, step, role, direction))``. The
backend counts steps itself: ``reset`` sets step 0 and every ``predict``
after the first opens the next step. So two runs that differ only in skills
draw the same numbers until they choose different directions or reach
different places.
"""

from __future__ import annotations

import json
import math
import re
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from skillnav_core.state import EpisodeSpec, Panorama, View, wrap_angle
from skillnav_core.vlm.hints import format_hints
from skillnav_core.vlm.perception import (
    Sighting,
    object_pixel,
    open_space,
    pixel_bearing,
    pixel_distance,
    sightings,
)
from skillnav_core.vlm.prompting import ROLES, Role, estimate_tokens, render_prompt
from skillnav_core.vlm.sim_config import SimVLMConfig
from skillnav_core.vlm.types import (
    ALPHA_MAX,
    ActResult,
    Candidate,
    GoalResult,
    PlanResult,
    PredictResult,
    Usage,
)

__all__ = ["SimVLMConfig", "SimulatedVLM", "hinted_lookalikes", "make_simulated_vlm"]

_ROLE_CODE: dict[Role, int] = {role: i for i, role in enumerate(ROLES)}
_U64 = (1 << 64) - 1

#: Extra words by which a hint may name a look-alike, besides its category name.
_ALIASES: dict[str, tuple[str, ...]] = {
    "picture_frame": ("picture", "painting"),
    "mirror": ("reflection",),
    "sofa": ("couch",),
    "tv_monitor": ("television", "monitor", "screen"),
}


def hinted_lookalikes(
    target: str, hints: Sequence[str], lookalikes: Mapping[str, Sequence[str]]
) -> frozenset[str]:
    """The look-alikes of ``target`` that some hint text names.

    This is how the simulated VLM "understands" a hint: it can only use what
    is in the prompt, so a hint helps against a look-alike exactly when its
    text mentions that look-alike (by category name or a listed alias).
    """
    text = " ".join(hints).lower()
    named = set()
    for alike in lookalikes.get(target, ()):
        words = (alike.replace("_", " "), *_ALIASES.get(alike, ()))
        if any(re.search(rf"\b{re.escape(w)}s?\b", text) for w in words):
            named.add(alike)
    return frozenset(named)


def _label(category: str) -> str:
    return category.replace("_", " ")


class SimulatedVLM:
    """The simulated VLM backend; see the module docstring for its behaviour.

    One instance serves one episode at a time (``reset`` starts it).
    """

    def __init__(self, config: SimVLMConfig | None = None) -> None:
        self.config = config or SimVLMConfig()
        self._episode_seed = 0
        self._target = ""
        self._hint_texts: tuple[str, ...] = ()
        self._hinted: frozenset[str] = frozenset()
        self._step = -1
        self._k = 6
        # Per-step memory, like a chat session: the last Plan focus and Goal pixel.
        self._plan_focus: tuple[View, tuple[int, int] | None] | None = None
        self._goal_pixel: tuple[View, tuple[int, int]] | None = None

    # -- episode and step -----------------------------------------------------
    @property
    def step(self) -> int:
        """Index of the current step (0 after the first ``predict``)."""
        return max(self._step, 0)

    @property
    def hinted(self) -> frozenset[str]:
        """Look-alikes of the target that this episode's hints address."""
        return self._hinted

    def reset(self, episode: EpisodeSpec, target: str, hints: Sequence[str]) -> None:
        """Start an episode: only ``episode.seed`` is read from the spec."""
        self._episode_seed = int(episode.seed) & _U64
        self._target = target
        self._hint_texts = tuple(str(h) for h in hints)
        self._hinted = hinted_lookalikes(target, self._hint_texts, self.config.lookalikes)
        self._step = -1
        self._plan_focus = None
        self._goal_pixel = None

    def _rng(self, role: Role, direction: int) -> np.random.Generator:
        entropy = [self.config.seed, self._episode_seed, self.step, _ROLE_CODE[role], direction]
        return np.random.default_rng(np.random.SeedSequence(entropy))

    def _direction(self, view: View) -> int:
        """Panorama index of a view, from its fixed world bearing."""
        return round(wrap_angle(view.bearing) / (2.0 * math.pi / self._k)) % self._k

    def _confusion(self, role: Role, rate: float, alike: str) -> float:
        if role in self.config.hint_roles and alike in self._hinted:
            return rate * self.config.hint_factor
        return rate

    def _hints_for(self, role: Role) -> str:
        return format_hints(self._hint_texts) if role in self.config.hint_roles else ""

    def _usage(self, prompt: str, images: int, answer: object, start: float) -> Usage:
        return Usage(
            prompt_tokens=estimate_tokens(prompt, images),
            completion_tokens=estimate_tokens(json.dumps(answer)),
            images=images,
            latency_s=time.perf_counter() - start,
        )

    def _seen(self, view: View) -> list[Sighting]:
        return sightings(view, self.config.detect_range, self.config.min_fraction)

    # -- Predict --------------------------------------------------------------
    def predict(self, views: Panorama, target: str) -> PredictResult:
        """Score every direction; opens a new step."""
        start = time.perf_counter()
        self._step += 1
        self._k = len(views)
        self._plan_focus = None
        self._goal_pixel = None
        scores = tuple(self._score(view, k, target) for k, view in enumerate(views.views))
        prompt = render_prompt(
            "predict",
            target=_label(target),
            k=self._k,
            last=self._k - 1,
            max_score=int(ALPHA_MAX),
            hints=self._hints_for("predict"),
        )
        answer = {str(k): round(s, 1) for k, s in enumerate(scores)}
        usage = self._usage(prompt, self._k, answer, start)
        return PredictResult.model_validate(
            {"scores": scores, "usage": usage}, context={"k": self._k}
        )

    def _score(self, view: View, direction: int, target: str) -> float:
        cfg = self.config
        rng = self._rng("predict", direction)
        noise = float(rng.normal(0.0, cfg.predict_noise_sigma))
        alikes = cfg.lookalikes.get(target, ())
        priors = {**cfg.priors.get("*", {}), **cfg.priors.get(target, {})}
        target_fraction = 0.0
        context = 0.0
        for s in self._seen(view):
            if s.category == target:
                target_fraction += s.fraction
            elif s.category in alikes and rng.random() < self._confusion(
                "predict", cfg.predict_confusion, s.category
            ):
                # One draw per look-alike in view, largest first: taken for the target.
                target_fraction += s.fraction
            if s.category in priors:
                strength = min(1.0, math.sqrt(s.fraction / cfg.predict_context_saturation))
                context += priors[s.category] * strength
        evidence = min(1.0, math.sqrt(target_fraction / cfg.predict_target_saturation))
        raw = (
            cfg.predict_base
            + cfg.predict_target_weight * evidence
            + cfg.predict_context_weight * float(np.clip(context, -1.0, 1.0))
            + cfg.predict_open_weight * open_space(view, cfg.predict_open_saturation)
            + noise
        )
        return float(np.clip(raw, 0.0, ALPHA_MAX))

    # -- Plan -----------------------------------------------------------------
    def plan(self, view: View, target: str, previous: str | None) -> PlanResult:
        """Detection flag and a sub-goal naming what the simulated model would approach."""
        start = time.perf_counter()
        cfg = self.config
        rng = self._rng("plan", self._direction(view))
        u_detect, u_alike, u_alarm = rng.random(3)  # fixed count: draws stay aligned
        seen = self._seen(view)
        mine = [s for s in seen if s.category == target]
        alikes = [s for s in seen if s.category in cfg.lookalikes.get(target, ())]

        focus: Sighting | None = None
        detected = False
        if mine and u_detect < cfg.plan_recall * self._size(mine[0], cfg.plan_saturation):
            focus, detected = mine[0], True
        elif alikes:
            rate = self._confusion("plan", cfg.plan_confusion, alikes[0].category)
            if u_alike < rate * self._size(alikes[0], cfg.plan_saturation):
                focus, detected = alikes[0], True
        if not detected and u_alarm < cfg.plan_false_alarm:
            detected = True  # a hallucination: nothing in particular to point at

        if detected:
            subgoal = f"the {_label(target)}"
        else:
            focus = self._context_focus(seen, target)
            if focus is None:
                subgoal = "the open space ahead"
            elif focus.category == "door":
                subgoal = "the doorway"
            else:
                subgoal = f"the {_label(focus.category)}, a {_label(target)} may be near it"
        pixel = None if focus is None else object_pixel(view, focus.object_id, cfg.detect_range)
        self._plan_focus = (view, pixel)

        prompt = render_prompt(
            "plan",
            target=_label(target),
            previous=previous or "none",
            hints=self._hints_for("plan"),
        )
        usage = self._usage(prompt, 1, {"subgoal": subgoal, "detected": detected}, start)
        return PlanResult(subgoal=subgoal, detected=detected, usage=usage)

    @staticmethod
    def _size(sighting: Sighting, saturation: float) -> float:
        """Size factor in ``[0, 1]``: small or distant objects are harder to recognise."""
        return min(1.0, math.sqrt(sighting.fraction / saturation))

    def _context_focus(self, seen: Sequence[Sighting], target: str) -> Sighting | None:
        """The most telling co-occurring object in view, for an exploring sub-goal."""
        priors = {**self.config.priors.get("*", {}), **self.config.priors.get(target, {})}
        ranked = [
            (priors[s.category] * math.sqrt(s.fraction), s)
            for s in seen
            if priors.get(s.category, 0.0) > 0.0
        ]
        if not ranked:
            return None
        return max(ranked, key=lambda pair: (pair[0], -pair[1].object_id))[1]

    # -- Goal -----------------------------------------------------------------
    def goal(self, view: View, target: str) -> GoalResult:
        """Confirm a visible target (or, mistakenly, a look-alike) with a noisy pixel."""
        start = time.perf_counter()
        cfg = self.config
        rng = self._rng("goal", self._direction(view))
        u_recall, u_alike = rng.random(2)
        jitter = rng.normal(0.0, cfg.goal_pixel_sigma, size=2)
        seen = self._seen(view)
        mine = [s for s in seen if s.category == target]
        alikes = [s for s in seen if s.category in cfg.lookalikes.get(target, ())]

        chosen: Sighting | None = None
        if mine and u_recall < cfg.goal_recall * self._size(mine[0], cfg.goal_saturation):
            chosen = mine[0]
        elif alikes:
            rate = self._confusion("goal", cfg.goal_confusion, alikes[0].category)
            if u_alike < rate * self._size(alikes[0], cfg.goal_saturation):
                chosen = alikes[0]

        pixel: tuple[int, int] | None = None
        if chosen is not None:
            u, v = object_pixel(view, chosen.object_id, cfg.detect_range)
            k = view.intrinsics
            pixel = (
                int(np.clip(round(u + jitter[0]), 0, k.width - 1)),
                int(np.clip(round(v + jitter[1]), 0, k.height - 1)),
            )
            self._goal_pixel = (view, pixel)

        k = view.intrinsics
        prompt = render_prompt(
            "goal",
            target=_label(target),
            width=k.width,
            height=k.height,
            hints=self._hints_for("goal"),
        )
        usage = self._usage(prompt, 1, {"pixel": pixel}, start)
        return GoalResult.model_validate(
            {"pixel": pixel, "usage": usage}, context={"width": k.width, "height": k.height}
        )

    # -- Act ------------------------------------------------------------------
    def act(self, view: View, candidates: Sequence[Candidate], subgoal: str) -> ActResult:
        """Aim at the sub-goal; STOP when the confirmed target is within reach.

        The aim is, in order: the pixel the Goal role confirmed on this view in
        this step, the Plan role's focus on this view, else the most open
        candidate. With probability ``act_error`` another candidate is picked.
        STOP is answered when a pixel was confirmed on this view and lies
        within ``act_stop_distance`` (0 disables it).

        :raises ValueError: when there is no candidate and no reason to STOP.
        """
        start = time.perf_counter()
        cfg = self.config
        rng = self._rng("act", self._direction(view))
        u_error = float(rng.random())

        confirmed = (
            self._goal_pixel[1] if self._goal_pixel and self._goal_pixel[0] is view else None
        )
        choice: int | str
        if confirmed is not None and pixel_distance(view, confirmed) <= cfg.act_stop_distance:
            choice = "STOP"
        elif not candidates:
            raise ValueError(
                "act() needs at least one candidate unless STOP is due; "
                "turn to another direction when a view has none"
            )
        else:
            aim = confirmed
            if aim is None and self._plan_focus and self._plan_focus[0] is view:
                aim = self._plan_focus[1]
            best = self._aimed(view, candidates, aim)
            if len(candidates) > 1 and u_error < cfg.act_error:
                others = [c for c in candidates if c.index != best.index]
                best = others[int(rng.integers(len(others)))]
            choice = best.index

        prompt = render_prompt(
            "act",
            target=_label(self._target),
            subgoal=subgoal,
            n_candidates=len(candidates),
            hints=self._hints_for("act"),
        )
        usage = self._usage(prompt, 1, {"choice": choice}, start)
        return ActResult.model_validate(
            {"choice": choice, "usage": usage},
            context={"n_candidates": max(i.index for i in candidates) if candidates else 0},
        )

    @staticmethod
    def _aimed(
        view: View, candidates: Sequence[Candidate], aim: tuple[int, int] | None
    ) -> Candidate:
        if aim is None:
            # Exploring: the longest move; ties go to the lower number.
            return min(candidates, key=lambda c: (-c.distance, c.index))
        bearing = pixel_bearing(view, aim)
        return min(candidates, key=lambda c: (abs(wrap_angle(c.bearing - bearing)), c.index))


def make_simulated_vlm(**config: Any) -> SimulatedVLM:
    """Factory registered as ``sim``: validate ``config`` and build the backend."""
    return SimulatedVLM(SimVLMConfig(**config))
