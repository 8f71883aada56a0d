"""The Refinement Layer: heading ties, traces, staged history, and failing skills."""

from __future__ import annotations

import numpy as np
import pytest

from skillnav_core import (
    ALPHA_MAX,
    Disk,
    HardOverride,
    LowerBoundBoost,
    RefinementLayer,
    Skill,
    SkillError,
    SoftScaling,
    StepContext,
    Surroundings,
    Tier,
    TierMismatchError,
)
from skillnav_core.refinement import choose_heading
from skillnav_core.state import History, Observation, Pose
from skillnav_core.testing import synthetic_panorama

K = 6


def make(name: str, tier: Tier, propose, observe=None) -> Skill:
    body = {"name": name, "tier": tier, "propose": lambda self, ctx: propose(ctx)}
    if observe is not None:
        body["observe"] = lambda self, ctx: observe(ctx)
    return type(f"S_{name}", (Skill,), body)()


def ctx(scores, history=None, surroundings=None, step=0, pose=None) -> StepContext:
    pose = pose or Pose(0.0, 0.0)
    return StepContext(
        step,
        np.asarray(scores, float),
        Observation(synthetic_panorama(pose), pose, step),
        history or History(),
        surroundings,
    )


def test_no_skills_is_identity_and_argmax() -> None:
    scores = [1.0, 4.0, 2.0, 4.0, 0.0, 3.0]
    r = RefinementLayer([]).refine(scores, ctx(scores))
    assert r.scores.tolist() == scores
    assert r.heading == 1  # tie between 1 and 3 goes to the lower index
    assert r.trace == ()


def test_escape_force_beats_anchor_floor_at_equal_value() -> None:
    """c_esc = alpha_max wins over an anchor's alpha_max because override outranks boost."""
    scores = [0.0] * K
    anchor = make("anchor", Tier.BOOST, lambda c: LowerBoundBoost([ALPHA_MAX] + [0.0] * 5))
    escape = make("escape", Tier.OVERRIDE, lambda c: HardOverride({4: ALPHA_MAX}))
    r = RefinementLayer([anchor, escape]).refine(scores, ctx(scores))
    assert r.scores[0] == r.scores[4] == ALPHA_MAX
    assert r.heading == 4


def test_override_membership_counts_even_without_change() -> None:
    scores = [5.0, 5.0, 0.0, 0.0, 0.0, 0.0]
    same = make("same", Tier.OVERRIDE, lambda c: HardOverride({1: 5.0}))
    r = RefinementLayer([same]).refine(scores, ctx(scores))
    assert r.heading == 1


def test_boost_counts_only_when_floor_reaches_the_score() -> None:
    scores = [6.0, 6.0, 0.0, 0.0, 0.0, 0.0]
    low = make("low", Tier.BOOST, lambda c: LowerBoundBoost([0.0, 3.0, 0, 0, 0, 0]))
    assert RefinementLayer([low]).refine(scores, ctx(scores)).heading == 0
    equal = make("equal", Tier.BOOST, lambda c: LowerBoundBoost([0.0, 6.0, 0, 0, 0, 0]))
    assert RefinementLayer([equal]).refine(scores, ctx(scores)).heading == 1


def test_choose_heading_orders_by_score_authority_index() -> None:
    assert choose_heading([1, 3, 3, 3], [0, 1, 2, 2]) == 2
    assert choose_heading([5, 3], [0, 3]) == 0


def test_trace_records_before_proposed_after() -> None:
    scores = [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
    soft = make("soft", Tier.SOFT, lambda c: SoftScaling([2.0, 1, 1, 1, 1, 0.5]))
    block = make("block", Tier.OVERRIDE, lambda c: HardOverride({0: 0.0}))
    idle = make("idle", Tier.BOOST, lambda c: None)
    r = RefinementLayer([soft, block, idle]).refine(scores, ctx(scores))
    t = {x.skill: x for x in r.trace}
    assert t["soft"].directions == (0, 5) and t["soft"].before == (2.0, 2.0)
    assert t["soft"].proposed == (2.0, 0.5) and t["soft"].after == (4.0, 1.0)
    assert (
        t["block"].directions == (0,) and t["block"].before == (4.0,) and t["block"].after == (0.0,)
    )
    assert not t["idle"].fired and t["soft"].fired
    assert r.fired == ("soft", "block")
    assert r.scores.tolist() == [0.0, 2.0, 2.0, 2.0, 2.0, 1.0]


def test_block_beats_force_on_the_same_direction() -> None:
    scores = [1.0] * K
    force = make("force", Tier.OVERRIDE, lambda c: HardOverride({2: ALPHA_MAX}))
    block = make("block", Tier.OVERRIDE, lambda c: HardOverride({2: 0.0}))
    for order in ([force, block], [block, force]):
        assert RefinementLayer(order).refine(scores, ctx(scores)).scores[2] == 0.0


def test_history_writes_are_staged_until_propose() -> None:
    """No skill sees another's F_t write during observe; all see all during propose."""
    seen_in_observe: dict[str, frozenset] = {}
    seen_in_propose: dict[str, frozenset] = {}

    def writer(name, dirs):
        def observe(c):
            seen_in_observe[name] = c.history.failed
            c.history.stage_failed(name, dirs)

        def propose(c):
            seen_in_propose[name] = c.history.failed
            return None

        return make(name, Tier.OVERRIDE, propose, observe)

    a, b = writer("a", {1}), writer("b", {2})
    h = History()
    for skills in ([a, b], [b, a]):
        h = History()
        RefinementLayer(skills).refine([1.0] * K, ctx([1.0] * K, history=h))
        assert seen_in_observe == {"a": frozenset(), "b": frozenset()}
        assert seen_in_propose == {"a": frozenset({1, 2}), "b": frozenset({1, 2})}
    assert h.failed_by("a") == {1} and h.failed == {1, 2}


def test_disks_become_floors_for_directions_that_reach_them() -> None:
    s = Surroundings(
        free_distance=np.full(K, 5.0),
        explored=np.zeros(K),
        frontier=np.zeros(K, bool),
        visited=np.zeros(K),
        coverage=0.0,
        mean_curiosity=0.0,
    )
    disk = Disk((2.0, 0.0), 0.5)
    anchor = make("anchor", Tier.BOOST, lambda c: LowerBoundBoost(np.zeros(K), disks=[disk]))
    r = RefinementLayer([anchor]).refine([1.0] * K, ctx([1.0] * K, surroundings=s))
    assert r.scores[0] == ALPHA_MAX and r.heading == 0
    assert all(r.scores[k] == 1.0 for k in range(1, K))
    assert r.disks == (disk,)


def test_tier_mismatch_is_rejected_with_the_skill_name() -> None:
    liar = make("liar", Tier.SOFT, lambda c: HardOverride({0: 0.0}))
    with pytest.raises(TierMismatchError, match="skill 'liar'.*declared tier 'soft'"):
        RefinementLayer([liar]).refine([1.0] * K, ctx([1.0] * K))


def test_wrong_shape_and_index_are_rejected() -> None:
    short = make("short", Tier.SOFT, lambda c: SoftScaling([1.0, 2.0]))
    with pytest.raises(SkillError, match="skill 'short'.*2 directions, expected 6"):
        RefinementLayer([short]).refine([1.0] * K, ctx([1.0] * K))
    far = make("far", Tier.OVERRIDE, lambda c: HardOverride({9: 0.0}))
    with pytest.raises(SkillError, match="skill 'far'.*index 9 out of range"):
        RefinementLayer([far]).refine([1.0] * K, ctx([1.0] * K))


def _boom(c):
    raise ZeroDivisionError("bad luck")


def test_crashing_skill_raises_with_name_and_step() -> None:
    crash = make("crash", Tier.SOFT, _boom)
    with pytest.raises(
        SkillError, match="skill 'crash' failed in propose at step 7: ZeroDivisionError"
    ):
        RefinementLayer([crash]).refine([1.0] * K, ctx([1.0] * K, step=7))


def test_disable_policy_records_and_continues() -> None:
    crash = make("crash", Tier.SOFT, lambda c: SoftScaling([2.0] * K), observe=_boom)
    fine = make("fine", Tier.OVERRIDE, lambda c: HardOverride({3: ALPHA_MAX}))
    layer = RefinementLayer([crash, fine], on_skill_error="disable")
    r = layer.refine([1.0] * K, ctx([1.0] * K, step=3))
    assert r.heading == 3 and r.scores[0] == 1.0
    assert [f.skill for f in r.failures] == ["crash"] and r.failures[0].phase == "observe"
    r2 = layer.refine([1.0] * K, ctx([1.0] * K, step=4))
    assert r2.failures == () and [t.skill for t in r2.trace] == ["fine"]
    layer.reset(None)
    assert [s.name for s in layer.active] == ["crash", "fine"]


def test_nan_scores_name_the_step() -> None:
    with pytest.raises(ValueError, match=r"scores \(step 5\)\[2\] must be finite"):
        RefinementLayer([]).refine([1, 1, float("nan"), 1, 1, 1], ctx([1.0] * K, step=5))


def test_trace_switch_prints_to_stderr(capsys) -> None:
    block = make("block", Tier.OVERRIDE, lambda c: HardOverride({0: 0.0}))
    RefinementLayer([block], trace_to_stderr=True).refine([3.0] * K, ctx([3.0] * K))
    err = capsys.readouterr().err
    assert "[skillnav trace] step 0: heading 1" in err and "block (override) d0: 3.00->0.00" in err
