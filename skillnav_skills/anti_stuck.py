"""Anti-stuck recovery: escape when the agent stops making progress (Tier.OVERRIDE).

**Failure it fixes.** The agent keeps choosing a heading that runs it into a
wall, a table or a doorframe, or keeps returning to where it started, and its
position stops changing (the paper's "stuck!" failure).

**When it fires.** At step ``t`` the agent is *stuck* when its planar
displacement over the sliding window of ``window`` steps (W = 2) is below
``tau_move``: ``|p[t] - p[t-W]| < tau_move``, where ``p`` are the recorded poses
(``history.poses[-1]`` is the current one), and it stays stuck while an escape
is failing (see below). While stuck, the skill proposes

    ``HardOverride({k_esc: c_esc} | {k: 0 for k in its own failed set})``

where ``k_esc`` is the most open heading (largest
``surroundings.free_distance``, ties to the lower index) that is not in
``F_t = history.failed``. ``F_t`` is the union of every skill's blocked set,
so the escape never points where the ABAB detector (or any other skill)
blocks, whichever skill was registered first: blocked sets are staged during
``observe`` and committed before ``propose``.

**Progressive elimination.** If the agent executed the escape heading
(``history.headings[-1] == k_esc``) and still moved less than ``tau_move`` in
that step, the heading failed: it joins the skill's own failed set (staged with
``history.stage_failed``), and the next most open heading is tried. The escape
routine keeps running while that set is non-empty, even when the window
displacement alone would no longer call the agent stuck (the window may still
span a move made before the failed escape). As soon as the agent moves again
(one step of at least ``tau_move``) the failed set is cleared.

**Every heading blocked.** When ``F_t`` covers all ``K`` headings, the escape
falls back to the skill's own failed heading that failed *longest ago* (it
is then the first to be retried, and moves to the back of the queue if it
fails again), so the skill cycles through its dead ends instead of giving up.
A heading blocked by another skill is never picked while any heading is free;
in the fallback, if another skill also blocks the retried heading, the block
wins the merge (a block beats a force). With no failed heading of its own to
retry, the skill forces nothing.

Without surroundings (no map) the skill cannot tell which way is open, so it
abstains.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from pydantic import Field

from skillnav_core import (
    ALPHA_MAX,
    EpisodeSpec,
    HardOverride,
    History,
    Skill,
    SkillParams,
    StepContext,
    Tier,
    hookimpl,
)

__all__ = ["AntiStuck", "skillnav_register_skills"]


class AntiStuck(Skill):
    """Force the most open untried heading while the agent is not moving."""

    name = "anti_stuck"
    tier = Tier.OVERRIDE

    class Params(SkillParams):
        """Window, threshold and escape value of anti-stuck recovery."""

        window: int = Field(
            default=2,
            ge=1,
            description="Sliding window W (steps) of the displacement test; the paper uses 2.",
        )
        tau_move: float = Field(
            default=0.1,
            gt=0.0,
            description=(
                "Displacement (m) below which the agent counts as stuck, over the window, "
                "and below which an escape step counts as failed. 0.1 m, as in MerNav."
            ),
        )
        c_esc: float = Field(
            default=ALPHA_MAX,
            gt=0.0,
            le=ALPHA_MAX,
            description="Score forced on the escape heading; alpha_max so that it wins the argmax.",
        )

    params: Params

    def __init__(self, params: SkillParams | Mapping[str, Any] | None = None) -> None:
        super().__init__(params)
        self.reset(None)

    def reset(self, episode: EpisodeSpec | None) -> None:
        """Forget the escape in progress and the failed headings."""
        self._stuck = False
        self._escape: int | None = None  # the heading forced at the previous step
        # Own failed headings, oldest failure first (dict keeps insertion order).
        self._failed: dict[int, None] = {}

    def observe(self, context: StepContext) -> None:
        """Judge the last escape, update the failed set and decide whether the agent is stuck."""
        history = context.history
        tau = self.params.tau_move
        before = set(self._failed)
        moved = _step_distance(history, 1)
        executed = bool(history.headings) and history.headings[-1] == self._escape
        if self._escape is not None and executed and moved < tau:
            self._failed.pop(self._escape, None)  # a repeat failure goes to the back
            self._failed[self._escape] = None
        if moved >= tau:
            self._failed.clear()  # the agent moves again
        self._escape = None
        # A failed escape keeps the routine going even if the window (which still
        # spans an earlier move) says otherwise: the last step went nowhere.
        self._stuck = bool(self._failed) or _step_distance(history, self.params.window) < tau
        if set(self._failed) != before:
            history.stage_failed(self.name, self._failed)

    def propose(self, context: StepContext) -> HardOverride | None:
        """Force the escape heading and block the skill's own failed headings while stuck."""
        if not self._stuck or context.surroundings is None:
            return None
        blocked = context.history.failed
        candidates = [k for k in range(context.k) if k not in blocked]
        if candidates:
            free = np.asarray(context.surroundings.free_distance)
            # max() keeps the first of equal keys, i.e. the lower index
            escape: int | None = max(candidates, key=lambda k: float(free[k]))
        else:
            escape = next(iter(self._failed), None)  # the least recently failed
        values = dict.fromkeys(self._failed, 0.0)
        if escape is not None:
            values[escape] = self.params.c_esc
        self._escape = escape
        return HardOverride(values) if values else None


def _step_distance(history: History, steps: int) -> float:
    """Planar distance between the current pose and the one ``steps`` earlier.

    ``inf`` while the history is shorter than that, so a new episode is never
    taken for a stuck one.
    """
    if len(history.poses) <= steps:
        return math.inf
    a, b = history.poses[-1 - steps], history.poses[-1]
    return math.hypot(b.x - a.x, b.y - a.y)


@hookimpl
def skillnav_register_skills(register: Callable[[type[Skill]], None]) -> None:
    """Register :class:`AntiStuck` (entry point ``skillnav.anti_stuck``)."""
    register(AntiStuck)
