"""The revisit-penalty skill passes SkillNav's conformance kit and damps as documented."""

from __future__ import annotations

import importlib.metadata as metadata
from typing import Any, ClassVar

import numpy as np
import pytest
from skillnav_core import (
    History,
    Observation,
    Pose,
    SoftScaling,
    StepContext,
    Surroundings,
    load_registry,
)
from skillnav_core.testing import SkillConformance, synthetic_panorama

import skillnav_revisit_penalty
from skillnav_revisit_penalty import RevisitPenalty

DIST = "skillnav-revisit-penalty"


class TestRevisitPenaltyConformance(SkillConformance):
    """Every skill package subclasses the kit; the default scripts have visited cells."""

    skill_class = RevisitPenalty
    invalid_params: ClassVar[list[dict[str, Any]]] = [
        {"strength": -0.1},
        {"strength": 1.5},
        {"min_gamma": 0.0},
        {"min_gamma": 1.2},
    ]


def context(visited: list[float]) -> StepContext:
    """A one-step context whose surroundings have the given visited fractions."""
    k = len(visited)
    pose = Pose(0.0, 0.0)
    around = Surroundings(
        free_distance=np.full(k, 2.0),
        explored=np.zeros(k),
        frontier=np.zeros(k, dtype=bool),
        visited=np.array(visited),
        coverage=0.0,
        mean_curiosity=5.0,
    )
    obs = Observation(synthetic_panorama(pose, k), pose, 0)
    return StepContext(0, np.full(k, 5.0), obs, History(), around)


def test_gamma_is_one_minus_strength_times_visited_with_a_floor() -> None:
    proposal = RevisitPenalty({"strength": 0.5, "min_gamma": 0.6}).propose(
        context([0.0, 0.2, 0.5, 1.0, 0.0, 0.9])
    )
    assert isinstance(proposal, SoftScaling)
    np.testing.assert_allclose(proposal.gamma, [1.0, 0.9, 0.75, 0.6, 1.0, 0.6])


def test_silent_on_fresh_ground_or_with_zero_strength() -> None:
    assert RevisitPenalty().propose(context([0.0] * 6)) is None
    assert RevisitPenalty({"strength": 0.0}).propose(context([0.5] * 6)) is None


def test_hook_skillnav_register_skills_registers_the_skill() -> None:
    registry = load_registry(
        entry_points=False, extra_plugins=[(skillnav_revisit_penalty, DIST, "0.1.0")]
    )
    entry = registry.get("skill", "revisit_penalty")
    assert entry.obj is RevisitPenalty and entry.distribution == DIST


def test_installed_entry_point_is_found_by_the_registry() -> None:
    try:
        metadata.distribution(DIST)
    except metadata.PackageNotFoundError:
        pytest.skip(f"{DIST} is not installed (pip install -e {DIST})")
    registry = load_registry(env={"SKILLNAV_LOAD_PLUGINS": DIST})
    entry = registry.get("skill", "revisit_penalty")
    assert entry.distribution == DIST and entry.obj is RevisitPenalty
    # an empty allow-list keeps third-party skills out, as the main test suite does
    assert "revisit_penalty" not in load_registry(env={"SKILLNAV_LOAD_PLUGINS": ""}).names("skill")
