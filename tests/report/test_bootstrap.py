"""Seeded percentile-bootstrap intervals and paired differences."""

from __future__ import annotations

import math

import numpy as np

from skillnav_core.eval.summary import summarize
from skillnav_core.report.bootstrap import (
    bootstrap_mean,
    episode_values,
    paired_difference,
)


def test_interval_contains_the_estimate_and_is_deterministic():
    rng = np.random.default_rng(7)
    values = 100.0 * (rng.random(60) < 0.4)
    a = bootstrap_mean(values, seed=3)
    b = bootstrap_mean(values, seed=3)
    assert a == b
    assert a.low <= a.estimate <= a.high
    assert a.estimate == values.mean()
    assert 0.0 < a.high - a.low < 40.0
    assert bootstrap_mean(values, seed=4) != a  # the seed is really used


def test_wider_with_fewer_episodes():
    rng = np.random.default_rng(0)
    values = rng.random(400)
    wide = bootstrap_mean(values[:20])
    narrow = bootstrap_mean(values)
    assert (wide.high - wide.low) > (narrow.high - narrow.low)


def test_degenerate_samples():
    empty = bootstrap_mean([])
    assert empty.n == 0 and math.isnan(empty.estimate) and empty.format() == "n/a"
    one = bootstrap_mean([42.0])
    assert (one.estimate, one.low, one.high) == (42.0, 42.0, 42.0)
    same = bootstrap_mean([5.0] * 30)
    assert same.low == same.high == 5.0


def test_chunked_resampling_is_used_for_large_samples():
    values = np.arange(50_000, dtype=float) % 2
    iv = bootstrap_mean(values, resamples=200)
    assert iv.low < 0.5 < iv.high


def test_paired_difference():
    rng = np.random.default_rng(1)
    ids = [f"e{i}" for i in range(50)]
    hardness = rng.normal(0, 30, size=50)  # episode difficulty shared by both configurations
    base = {k: 50 + h for k, h in zip(ids, hardness)}
    better = {k: v + 10.0 + rng.normal(0, 1) for k, v in base.items()}
    delta = paired_difference(base, better)
    assert delta.n == 50
    assert delta.low <= delta.estimate <= delta.high
    assert delta.low > 8.0 and delta.high < 12.0 and delta.excludes_zero
    # Unpaired, the shared difficulty swamps the 10-point gain.
    unpaired = bootstrap_mean(list(base.values()))
    assert (unpaired.high - unpaired.low) > 5 * (delta.high - delta.low)
    assert paired_difference(base, better) == delta


def test_paired_difference_uses_shared_ids_only():
    base = {"a": 0.0, "b": 100.0, "c": 0.0}
    other = {"b": 100.0, "c": 100.0, "z": 0.0}
    delta = paired_difference(base, other)
    assert delta.n == 2 and delta.estimate == 50.0
    exact = paired_difference({"a": 1.0, "b": 2.0}, {"a": 11.0, "b": 12.0})
    assert (exact.estimate, exact.low, exact.high) == (10.0, 10.0, 10.0)
    assert not paired_difference({"a": 1.0}, {"b": 1.0}).n


def test_episode_values_match_the_summary(lines_factory):
    lines = lines_factory(30, seed=9)
    s = summarize(lines, {})
    assert round(np.mean(list(episode_values(lines, "sr").values())), 2) == s["sr"]
    assert round(np.mean(list(episode_values(lines, "spl").values())), 2) == s["spl"]
