"""Property tests of the tier algebra: one test per law, named after it."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import example, find, given, settings
from hypothesis import strategies as st

from skillnav_core import (
    ALPHA_MAX,
    ALPHA_SOFT,
    CANONICAL_ORDER,
    HardOverride,
    LowerBoundBoost,
    RefinementLayer,
    Skill,
    SoftScaling,
    StepContext,
    Tier,
    compose,
)
from skillnav_core.state import History, Observation, Pose
from skillnav_core.testing import synthetic_panorama

K = 6
NON_CANONICAL = [o for o in itertools.permutations(Tier) if o != CANONICAL_ORDER]


@st.composite
def problems(draw: st.DrawFn, k: int = K) -> dict:
    """A random composition problem: scores, gamma, floor and an override map.

    Values are drawn from small grids as well as continuous ranges so that
    ties and boundary values (0, alpha_soft, alpha_max) appear often.
    """
    score = st.one_of(
        st.sampled_from([0.0, 1.0, ALPHA_SOFT, ALPHA_MAX]),
        st.floats(0.0, ALPHA_MAX, allow_nan=False),
    )
    alpha = draw(st.lists(score, min_size=k, max_size=k))
    gamma = draw(st.lists(st.one_of(st.just(1.0), st.floats(0.05, 5.0)), min_size=k, max_size=k))
    floor = draw(st.lists(st.one_of(st.just(0.0), score), min_size=k, max_size=k))
    keys = draw(st.sets(st.integers(0, k - 1), max_size=k))
    override = {
        i: draw(st.one_of(st.sampled_from([0.0, ALPHA_MAX]), st.floats(0.0, 12.0)))
        for i in sorted(keys)
    }
    return {"alpha": alpha, "gamma": gamma, "floor": floor, "override": override}


def _result(p: dict, order=CANONICAL_ORDER) -> np.ndarray:
    return compose(
        p["alpha"], gamma=p["gamma"], floor=p["floor"], override=p["override"], order=order
    )


@given(problems())
def test_p1_floor_preservation(p: dict) -> None:
    """P1: a positive floor on a non-overridden direction is a lower bound of the result."""
    out = _result(p)
    for k in range(K):
        if p["floor"][k] > 0 and k not in p["override"]:
            assert out[k] >= p["floor"][k]


@given(problems())
def test_p2_override_dominance(p: dict) -> None:
    """P2: an overridden direction ends exactly at its replacement value."""
    out = _result(p)
    for k, c in p["override"].items():
        assert out[k] == c


@given(problems())
@example({"alpha": [9.0] * K, "gamma": [1.0] * K, "floor": [0.0] * K, "override": {}})
def test_p3_scaling_neutrality(p: dict) -> None:
    """P3: gamma 1, floor 0 and no override leave a score untouched, even above alpha_soft."""
    out = _result(p)
    for k in range(K):
        if p["gamma"][k] == 1.0 and p["floor"][k] == 0.0 and k not in p["override"]:
            assert out[k] == p["alpha"][k]


def _breaks_p1_or_p2(p: dict, order) -> bool:
    out = _result(p, order)
    p1 = all(
        out[k] >= p["floor"][k] for k in range(K) if p["floor"][k] > 0 and k not in p["override"]
    )
    p2 = all(out[k] == c for k, c in p["override"].items())
    return not (p1 and p2)


def test_every_non_canonical_order_breaks_p1_or_p2() -> None:
    """Each of the five other orders has a witness input that breaks P1 or P2."""
    witnesses = {
        # soft after boost demotes a boosted direction below its floor (P1)
        "floor_then_shrink": {
            "alpha": [0.0] * K,
            "gamma": [0.5] + [1.0] * (K - 1),
            "floor": [6.0] + [0.0] * (K - 1),
            "override": {},
        },
        # boost after override re-raises a block (P2)
        "block_then_floor": {
            "alpha": [0.0] * K,
            "gamma": [1.0] * K,
            "floor": [6.0] + [0.0] * (K - 1),
            "override": {0: 0.0},
        },
        # soft after override rescales a forced value (P2)
        "force_then_scale": {
            "alpha": [0.0] * K,
            "gamma": [0.5] + [1.0] * (K - 1),
            "floor": [0.0] * K,
            "override": {0: ALPHA_MAX},
        },
    }
    for order in NON_CANONICAL:
        assert any(_breaks_p1_or_p2(w, order) for w in witnesses.values()), order
    assert not any(_breaks_p1_or_p2(w, CANONICAL_ORDER) for w in witnesses.values())


@pytest.mark.parametrize("order", NON_CANONICAL, ids=lambda o: "-".join(t.name for t in o))
def test_search_finds_a_witness_for_each_non_canonical_order(order) -> None:
    """Hypothesis itself finds an input breaking P1 or P2 under every other order."""
    witness = find(
        problems(),
        lambda p: _breaks_p1_or_p2(p, order),
        settings=settings(max_examples=5000, database=None),
    )
    assert _breaks_p1_or_p2(witness, order)
    assert not _breaks_p1_or_p2(witness, CANONICAL_ORDER)


@given(problems(), st.floats(0.05, 5.0), st.floats(0.05, 5.0), st.integers(0, K - 1))
def test_soft_scaling_monotone_in_gamma(p: dict, g1: float, g2: float, k: int) -> None:
    """A larger gamma on one direction never gives that direction a smaller score."""
    lo, hi = sorted((g1, g2))
    a, b = list(p["gamma"]), list(p["gamma"])
    a[k], b[k] = lo, hi
    out_lo = compose(p["alpha"], gamma=a)
    out_hi = compose(p["alpha"], gamma=b)
    assert out_lo[k] <= out_hi[k]


@given(problems())
def test_outputs_stay_in_range(p: dict) -> None:
    """Results lie in [0, max(alpha_max, max c)]."""
    out = _result(p)
    ceiling = max([ALPHA_MAX, *p["override"].values()])
    assert np.all(out >= 0.0) and np.all(out <= ceiling)


@given(problems())
def test_soft_never_amplifies_past_the_ceiling(p: dict) -> None:
    """Amplification stops at alpha_soft unless the score was already above it."""
    out = compose(p["alpha"], gamma=p["gamma"])
    for k in range(K):
        assert out[k] <= max(p["alpha"][k], ALPHA_SOFT)


# --------------------------------------------------------------------------
# Within-tier merge: independent of registration order
# --------------------------------------------------------------------------
def _fixed_skill(name: str, tier: Tier, intervention):
    """A skill class that always proposes ``intervention``."""
    cls = type(
        f"Fixed_{name}",
        (Skill,),
        {"name": name, "tier": tier, "propose": lambda self, ctx: intervention},
    )
    return cls()


@st.composite
def skill_layers(draw: st.DrawFn) -> list:
    """Between one and six fixed skills of random tiers and interventions."""
    n = draw(st.integers(1, 6))
    skills = []
    for i in range(n):
        tier = draw(st.sampled_from(list(Tier)))
        if tier is Tier.SOFT:
            iv = SoftScaling(draw(st.lists(st.floats(0.1, 3.0), min_size=K, max_size=K)))
        elif tier is Tier.BOOST:
            iv = LowerBoundBoost(draw(st.lists(st.floats(0.0, ALPHA_MAX), min_size=K, max_size=K)))
        else:
            keys = draw(st.sets(st.integers(0, K - 1), min_size=1, max_size=3))
            iv = HardOverride({k: draw(st.sampled_from([0.0, ALPHA_MAX, 3.0])) for k in keys})
        skills.append(_fixed_skill(f"s{i}", tier, iv))
    return skills


_ORIGIN = Pose(0.0, 0.0)
_OBSERVATION = Observation(synthetic_panorama(_ORIGIN), _ORIGIN, 0)  # read-only, shared


def _context(scores: list[float]) -> StepContext:
    return StepContext(0, np.array(scores), _OBSERVATION, History())


@given(
    skill_layers(),
    st.lists(st.floats(0.0, ALPHA_MAX), min_size=K, max_size=K),
    st.randoms(use_true_random=False),
)
def test_merge_is_independent_of_registration_order(skills, scores, rnd) -> None:
    """Permuting the skills of a layer changes neither the scores nor the heading."""
    base = RefinementLayer(skills).refine(scores, _context(scores))
    shuffled = list(skills)
    rnd.shuffle(shuffled)
    again = RefinementLayer(shuffled).refine(scores, _context(scores))
    np.testing.assert_array_equal(base.scores, again.scores)
    assert base.heading == again.heading
    assert sorted(t.as_dict()["skill"] for t in base.trace) == sorted(
        t.as_dict()["skill"] for t in again.trace
    )
