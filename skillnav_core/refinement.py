"""The Refinement Layer: runs the skills of one step and composes their interventions.

One call of :meth:`RefinementLayer.refine`:

1. every active skill *observes* the step context;
2. the history commits the staged ``F_t`` writes (so no skill saw another's
   write of the same phase);
3. every active skill *proposes* an intervention of its declared tier;
4. interventions are merged within each tier (order-independent, see
   :mod:`skillnav_core.composer`) and applied Soft, then Boost, then Override;
5. the heading is the argmax of the refined scores. Ties go to the direction
   set by the higher tier (override membership counts even if the value did
   not change; a boost counts when its floor was at or above the score before
   it; soft counts when its gamma is not 1), then to the lower index. The
   full ``ranking`` is kept too, so the agent can skip a direction that
   offers no navigable motion (as WMNav checks navigability per direction).

The result carries a trace: per skill, its tier, whether it fired, which
directions it touched and the values before, proposed and after its tier.
"""

from __future__ import annotations

import dataclasses
import os
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skillnav_core.composer import (
    apply_boost,
    apply_override,
    apply_soft,
    merge_floors,
    merge_gammas,
    merge_overrides,
)
from skillnav_core.errors import SkillError, TierMismatchError
from skillnav_core.skill import Skill, StepContext
from skillnav_core.state import EpisodeSpec
from skillnav_core.tiers import (
    ALPHA_MAX,
    ALPHA_SOFT,
    INTERVENTION_FOR_TIER,
    Disk,
    HardOverride,
    Intervention,
    LowerBoundBoost,
    SoftScaling,
    Tier,
    as_vector,
)

__all__ = [
    "Refinement",
    "RefinementLayer",
    "SkillFailure",
    "SkillTrace",
    "choose_heading",
    "rank_headings",
]

OnSkillError = Literal["raise", "disable"]


@dataclass(frozen=True)
class SkillTrace:
    """What one skill did at one step."""

    skill: str
    tier: Tier
    fired: bool
    directions: tuple[int, ...] = ()
    before: tuple[float, ...] = ()
    proposed: tuple[float, ...] = ()
    after: tuple[float, ...] = ()
    disks: tuple[Disk, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form, used in per-step logs."""
        return {
            "skill": self.skill,
            "tier": self.tier.label,
            "fired": self.fired,
            "directions": list(self.directions),
            "before": [round(v, 6) for v in self.before],
            "proposed": [round(v, 6) for v in self.proposed],
            "after": [round(v, 6) for v in self.after],
            "disks": [
                {"center": list(d.center), "radius": d.radius, "value": d.value} for d in self.disks
            ],
        }


@dataclass(frozen=True)
class SkillFailure:
    """A skill that raised under ``on_skill_error="disable"`` and was switched off."""

    skill: str
    step: int
    phase: str
    message: str


@dataclass(frozen=True, eq=False)
class Refinement:
    """The outcome of one refinement: final scores, heading and trace."""

    scores_in: NDArray[np.float64]
    scores: NDArray[np.float64]
    heading: int
    trace: tuple[SkillTrace, ...]
    ranking: tuple[int, ...] = ()
    disks: tuple[Disk, ...] = ()
    failures: tuple[SkillFailure, ...] = ()

    @property
    def fired(self) -> tuple[str, ...]:
        """Names of the skills that fired at this step."""
        return tuple(t.skill for t in self.trace if t.fired)


def rank_headings(scores: ArrayLike, authority: ArrayLike) -> tuple[int, ...]:
    """All directions, best first: by score, then higher ``authority``, then lower index."""
    s = np.asarray(scores, dtype=np.float64)
    a = np.asarray(authority, dtype=np.int64)
    return tuple(sorted(range(s.shape[0]), key=lambda k: (-s[k], -a[k], k)))


def choose_heading(scores: ArrayLike, authority: ArrayLike) -> int:
    """Argmax of ``scores``; ties by higher ``authority``, then lower index."""
    return rank_headings(scores, authority)[0]


@dataclass
class _Proposal:
    skill: Skill
    intervention: Intervention | None
    floor: NDArray[np.float64] | None = None


@dataclass
class RefinementLayer:
    """Runs a fixed set of skills and composes their interventions every step.

    ``on_skill_error="raise"`` turns any exception in a skill (or an
    intervention of the wrong tier or shape) into a :class:`SkillError`
    naming the skill, phase and step. ``"disable"`` records a
    :class:`SkillFailure`, switches the skill off until the next episode and
    keeps going.
    """

    skills: Sequence[Skill]
    alpha_soft: float = ALPHA_SOFT
    alpha_max: float = ALPHA_MAX
    on_skill_error: OnSkillError = "raise"
    trace_to_stderr: bool = field(default_factory=lambda: os.environ.get("SKILLNAV_TRACE") == "1")
    failures: list[SkillFailure] = field(default_factory=list)
    _disabled: set[str] = field(default_factory=set)

    def __post_init__(self) -> None:
        names = [s.name for s in self.skills]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"RefinementLayer got the same skill twice: {duplicates}")
        if self.on_skill_error not in ("raise", "disable"):
            raise ValueError(
                f"on_skill_error must be 'raise' or 'disable', got {self.on_skill_error!r}"
            )
        if not 0.0 < self.alpha_soft <= self.alpha_max:
            raise ValueError("alpha_soft must be in (0, alpha_max]")

    # ------------------------------------------------------------------
    def reset(self, episode: EpisodeSpec | None) -> None:
        """Start an episode: re-enable every skill and reset its memory."""
        self._disabled.clear()
        for skill in self.skills:
            self._guard(skill, -1, "reset", skill.reset, episode)

    @property
    def active(self) -> list[Skill]:
        """Skills not disabled by a failure in this episode."""
        return [s for s in self.skills if s.name not in self._disabled]

    def refine(self, scores: ArrayLike, context: StepContext) -> Refinement:
        """Observe, commit, propose, merge and compose; return scores, heading and trace."""
        step = context.step
        alpha = as_vector(f"scores (step {step})", scores, low=0.0, high=self.alpha_max)
        k = alpha.shape[0]
        ctx = dataclasses.replace(
            context, scores=alpha, alpha_max=self.alpha_max, alpha_soft=self.alpha_soft
        )
        n_failures = len(self.failures)
        for skill in self.active:
            self._guard(skill, step, "observe", skill.observe, ctx)
        ctx.history.commit()
        proposals = []
        for skill in self.active:
            intervention = self._guard(skill, step, "propose", skill.propose, ctx)
            if skill.name in self._disabled:
                continue
            try:
                proposals.append(self._checked(skill, intervention, ctx, k))
            except SkillError as exc:
                self._fail(skill, step, "propose", exc)
        refinement = self._compose(alpha, proposals, tuple(self.failures[n_failures:]))
        if self.trace_to_stderr:
            _print_trace(step, refinement)
        return refinement

    # ------------------------------------------------------------------
    def _guard(self, skill: Skill, step: int, phase: str, fn: Any, arg: Any) -> Any:
        try:
            return fn(arg)
        except Exception as exc:
            self._fail(skill, step, phase, exc)
            return None

    def _fail(self, skill: Skill, step: int, phase: str, exc: Exception) -> None:
        if isinstance(exc, SkillError):
            error = exc
        else:
            error = SkillError(skill.name, step, phase, f"{type(exc).__name__}: {exc}")
        if self.on_skill_error == "raise":
            raise error from exc
        self._disabled.add(skill.name)
        self.failures.append(SkillFailure(skill.name, step, phase, str(error)))

    def _checked(self, skill: Skill, intervention: Any, ctx: StepContext, k: int) -> _Proposal:
        if intervention is None:
            return _Proposal(skill, None)
        expected = INTERVENTION_FOR_TIER[skill.tier]
        if not isinstance(intervention, expected):
            raise TierMismatchError(
                skill.name,
                ctx.step,
                "propose",
                f"declared tier {skill.tier.label!r} must return {expected.__name__} or None, "
                f"got {type(intervention).__name__}",
            )
        if isinstance(intervention, SoftScaling | LowerBoundBoost) and intervention.k != k:
            raise SkillError(
                skill.name,
                ctx.step,
                "propose",
                f"{type(intervention).__name__} has {intervention.k} directions, expected {k}",
            )
        if isinstance(intervention, HardOverride):
            bad = [i for i in intervention.values if i >= k]
            if bad:
                raise SkillError(
                    skill.name,
                    ctx.step,
                    "propose",
                    f"HardOverride direction index {bad[0]} out of range [0, {k})",
                )
        if isinstance(intervention, LowerBoundBoost):
            if intervention.floor.max(initial=0.0) > self.alpha_max:
                raise SkillError(skill.name, ctx.step, "propose", "floor above alpha_max")
            floor = np.array(intervention.floor)
            if intervention.disks and ctx.surroundings is not None:
                for disk in intervention.disks:
                    reach = ctx.surroundings.reaches(ctx.pose, disk.center, disk.radius)
                    floor = np.where(
                        reach, np.maximum(floor, min(disk.value, self.alpha_max)), floor
                    )
            return _Proposal(skill, intervention, floor)
        return _Proposal(skill, intervention)

    def _compose(
        self,
        alpha: NDArray[np.float64],
        proposals: list[_Proposal],
        failures: tuple[SkillFailure, ...],
    ) -> Refinement:
        k = alpha.shape[0]
        by_tier: dict[Tier, list[_Proposal]] = {t: [] for t in Tier}
        for p in proposals:
            by_tier[p.skill.tier].append(p)
        authority = np.zeros(k, dtype=np.int64)

        soft = [p for p in by_tier[Tier.SOFT] if isinstance(p.intervention, SoftScaling)]
        gamma = merge_gammas(((p.skill.name, p.intervention.gamma) for p in soft), k)  # type: ignore[union-attr]
        s_in, s_out = alpha, apply_soft(alpha, gamma, self.alpha_soft)
        authority[gamma != 1.0] = int(Tier.SOFT)

        boosts = [p for p in by_tier[Tier.BOOST] if p.floor is not None]
        floor = merge_floors((p.floor for p in boosts if p.floor is not None), k)
        b_in, b_out = s_out, apply_boost(s_out, floor)
        authority[(floor > 0.0) & (floor >= b_in)] = int(Tier.BOOST)

        overrides = [p for p in by_tier[Tier.OVERRIDE] if isinstance(p.intervention, HardOverride)]
        merged = merge_overrides(p.intervention.values for p in overrides)  # type: ignore[union-attr]
        o_in, o_out = b_out, apply_override(b_out, merged)
        for d in merged:
            authority[d] = int(Tier.OVERRIDE)

        stage = {Tier.SOFT: (s_in, s_out), Tier.BOOST: (b_in, b_out), Tier.OVERRIDE: (o_in, o_out)}
        traces = []
        for p in proposals:
            traces.append(_trace(p, *stage[p.skill.tier]))
        disks = tuple(
            d
            for p in boosts
            if isinstance(p.intervention, LowerBoundBoost)
            for d in p.intervention.disks
        )
        o_out.setflags(write=False)
        ranking = rank_headings(o_out, authority)
        return Refinement(
            scores_in=alpha,
            scores=o_out,
            heading=ranking[0],
            ranking=ranking,
            trace=tuple(traces),
            disks=disks,
            failures=failures,
        )


def _trace(p: _Proposal, before: NDArray[np.float64], after: NDArray[np.float64]) -> SkillTrace:
    iv = p.intervention
    if iv is None:
        return SkillTrace(p.skill.name, p.skill.tier, fired=False)
    if isinstance(iv, SoftScaling):
        dirs = iv.touched()
        proposed: Iterable[float] = (float(iv.gamma[d]) for d in dirs)
        disks: tuple[Disk, ...] = ()
    elif isinstance(iv, LowerBoundBoost):
        assert p.floor is not None
        dirs = tuple(int(i) for i in np.flatnonzero(p.floor > 0.0))
        proposed = (float(p.floor[d]) for d in dirs)
        disks = iv.disks
    else:
        dirs = iv.touched()
        proposed = (iv.values[d] for d in dirs)
        disks = ()
    return SkillTrace(
        skill=p.skill.name,
        tier=p.skill.tier,
        fired=bool(dirs) or bool(disks),
        directions=dirs,
        before=tuple(float(before[d]) for d in dirs),
        proposed=tuple(proposed),
        after=tuple(float(after[d]) for d in dirs),
        disks=disks,
    )


def _print_trace(step: int, refinement: Refinement) -> None:
    parts = [f"[skillnav trace] step {step}: heading {refinement.heading}"]
    for t in refinement.trace:
        if t.fired:
            changes = ", ".join(
                f"d{d}: {b:.2f}->{a:.2f}"
                for d, b, a in zip(t.directions, t.before, t.after, strict=True)
            )
            parts.append(f"  {t.skill} ({t.tier.label}) {changes}")
    for f in refinement.failures:
        parts.append(f"  FAILED {f.message}")
    print("\n".join(parts), file=sys.stderr)
