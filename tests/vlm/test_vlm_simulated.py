"""The simulated VLM: determinism, rates as configured, hints, Act, config and plugin."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pluggy
import pytest
import yaml
from pydantic import ValidationError
from vlm_synthetic import Patch, episode, make_panorama, make_view

from skillnav_core import hookspecs
from skillnav_core.vlm import (
    SimulatedVLM,
    SimVLMConfig,
    VLMBackend,
    candidates_from_view,
    load_hints,
)
from skillnav_core.vlm import plugin as vlm_plugin

CONFIG_FILE = Path(__file__).resolve().parents[2] / "configs" / "vlm" / "sim.yaml"
N = 2000  # draws per rate estimate: a binomial sd of at most 0.011
TOL = 0.04

BIG_CHAIR = Patch("chair", 40, 100, 50, 110, 2.0)  # 3600 px of 19200: full size factor
BIG_STOOL = Patch("stool", 40, 100, 50, 110, 2.0)


def _hints(target: str, l_max: int = 3) -> list[str]:
    return [h.text for h in load_hints(target, l_max)]


def _sim(**knobs: Any) -> SimulatedVLM:
    return SimulatedVLM(SimVLMConfig(**knobs))


def _rate(
    vlm: SimulatedVLM,
    target: str,
    hints: list[str],
    call: Callable[[SimulatedVLM], bool],
) -> float:
    """Fraction of ``N`` episodes (seeds) in which ``call`` is true at step 0.

    ``reset`` alone puts the backend at step 0, so no Predict call is needed
    before the role under test (it would only cost time).
    """
    hits = 0
    for seed in range(N):
        vlm.reset(episode(seed, target), target, hints)
        hits += call(vlm)
    return hits / N


def _strip(result: Any) -> Any:
    """A result without the host-dependent latency."""
    return result.model_dump(exclude={"usage": {"latency_s"}})


# -- determinism -------------------------------------------------------------
def _episode_trace(seed: int) -> list[Any]:
    vlm = SimulatedVLM()
    vlm.reset(episode(seed), "chair", _hints("chair"))
    pano = make_panorama({0: [BIG_CHAIR], 3: [BIG_STOOL], 4: [Patch("table", 60, 110, 0, 160)]})
    out: list[Any] = []
    for _ in range(3):
        out.append(_strip(vlm.predict(pano, "chair")))
        for k in (0, 3, 4):
            out.append(_strip(vlm.plan(pano[k], "chair", None)))
            out.append(_strip(vlm.goal(pano[k], "chair")))
            out.append(_strip(vlm.act(pano[k], candidates_from_view(pano[k]), "x")))
    return out


def test_same_seed_same_outputs() -> None:
    assert _episode_trace(3) == _episode_trace(3)


def test_different_episode_seeds_differ() -> None:
    pano = make_panorama()
    scores = set()
    for seed in range(5):
        vlm = SimulatedVLM()
        vlm.reset(episode(seed), "chair", [])
        scores.add(vlm.predict(pano, "chair").scores)
    assert len(scores) == 5


def test_config_seed_changes_the_draws() -> None:
    pano = make_panorama()
    a, b = SimulatedVLM(), _sim(seed=1)
    for vlm in (a, b):
        vlm.reset(episode(0), "chair", [])
    assert a.predict(pano, "chair").scores != b.predict(pano, "chair").scores


def test_draws_do_not_depend_on_call_history() -> None:
    """Runs that differ only in skills share their numbers until they diverge."""
    pano = make_panorama({0: [BIG_CHAIR], 2: [BIG_STOOL]})
    a, b = SimulatedVLM(), SimulatedVLM()
    for vlm in (a, b):
        vlm.reset(episode(11), "chair", [])
        vlm.predict(pano, "chair")
    b.plan(pano[2], "chair", None)  # b looked elsewhere first (another skill's choice)
    b.goal(pano[2], "chair")
    assert _strip(a.plan(pano[0], "chair", None)) == _strip(b.plan(pano[0], "chair", None))
    assert _strip(a.goal(pano[0], "chair")) == _strip(b.goal(pano[0], "chair"))


def test_steps_are_counted_by_predict() -> None:
    vlm = SimulatedVLM()
    vlm.reset(episode(0), "chair", [])
    pano = make_panorama()
    first = vlm.predict(pano, "chair").scores
    assert vlm.step == 0
    second = vlm.predict(pano, "chair").scores
    assert vlm.step == 1 and first != second
    vlm.reset(episode(0), "chair", [])
    assert vlm.predict(pano, "chair").scores == first


# -- Predict -----------------------------------------------------------------
def test_predict_prefers_target_then_context_then_blank() -> None:
    vlm = _sim(predict_noise_sigma=0.0)
    vlm.reset(episode(0), "toilet", [])
    pano = make_panorama(
        {
            0: [Patch("toilet", 50, 100, 60, 100)],
            2: [Patch("sink", 40, 100, 40, 120)],
            4: [Patch("fridge", 20, 110, 40, 120)],
        }
    )
    s = vlm.predict(pano, "toilet").scores
    assert len(s) == 6 and all(0.0 <= x <= 10.0 for x in s)
    assert s[0] > s[2] > s[1] > s[4]  # target > co-occurring > blank > room cue against
    assert s[1] == pytest.approx(s[3])


def test_far_target_is_not_seen() -> None:
    vlm = _sim(predict_noise_sigma=0.0)
    vlm.reset(episode(0), "chair", [])
    near = make_panorama({0: [Patch("chair", 50, 100, 60, 100, 2.0)]}, depth=9.0)
    far = make_panorama({0: [Patch("chair", 50, 100, 60, 100, 7.0)]}, depth=9.0)
    assert vlm.predict(near, "chair").scores[0] > vlm.predict(far, "chair").scores[0] + 5


def test_predict_confusion_rate_and_hint() -> None:
    knobs = {"predict_noise_sigma": 0.0}
    pano = make_panorama({0: [BIG_STOOL]})
    vlm = _sim(**knobs)

    def confused(v: SimulatedVLM) -> bool:
        # Without noise a direction scores either blank or blank + target evidence.
        s = v.predict(pano, "chair").scores
        return s[0] > s[1] + 3.0

    rate = _rate(vlm, "chair", [], confused)
    assert rate == pytest.approx(0.35, abs=TOL)
    hinted = _rate(vlm, "chair", _hints("chair"), confused)
    assert hinted == pytest.approx(0.35 * 0.3, abs=TOL)


# -- Plan --------------------------------------------------------------------
def test_plan_recall_below_one_and_grows_with_size() -> None:
    vlm = _sim(plan_false_alarm=0.0)
    big = make_panorama({0: [BIG_CHAIR]})
    small = make_panorama({0: [Patch("chair", 60, 66, 70, 78, 2.0)]})  # 48 px = 0.0025

    def plan(p: Any) -> Callable[[SimulatedVLM], bool]:
        return lambda v: v.plan(p[0], "chair", None).detected

    assert _rate(vlm, "chair", [], plan(big)) == pytest.approx(0.9, abs=TOL)
    expected_small = 0.9 * math.sqrt(48 / 19200 / 0.01)
    assert _rate(vlm, "chair", [], plan(small)) == pytest.approx(expected_small, abs=TOL)


def test_plan_false_detection_on_lookalike_and_hint_for_named_pair_only() -> None:
    vlm = _sim(plan_false_alarm=0.0)
    stool = make_panorama({0: [BIG_STOOL]})
    ottoman = make_panorama({0: [Patch("ottoman", 40, 100, 50, 110)]})
    bench = make_panorama({0: [Patch("bench", 40, 100, 50, 110)]})

    def flag(p: Any, target: str) -> Callable[[SimulatedVLM], bool]:
        return lambda v: v.plan(p[0], target, None).detected

    assert _rate(vlm, "chair", [], flag(stool, "chair")) == pytest.approx(0.3, abs=TOL)
    assert _rate(vlm, "chair", _hints("chair"), flag(stool, "chair")) == pytest.approx(
        0.09, abs=TOL
    )
    # The first sofa hint names the bench only: the ottoman confusion is untouched.
    bench_hint = _hints("sofa", 1)
    assert "bench" in bench_hint[0]
    assert _rate(vlm, "sofa", bench_hint, flag(bench, "sofa")) == pytest.approx(0.09, abs=TOL)
    assert _rate(vlm, "sofa", bench_hint, flag(ottoman, "sofa")) == pytest.approx(0.3, abs=TOL)
    # A hint for another target's pair does nothing either.
    assert _rate(vlm, "chair", _hints("tv_monitor"), flag(stool, "chair")) == (
        pytest.approx(0.3, abs=TOL)
    )


def test_plan_false_alarm_on_empty_view() -> None:
    vlm = SimulatedVLM()
    pano = make_panorama()
    rate = _rate(vlm, "chair", [], lambda v: v.plan(pano[0], "chair", None).detected)
    assert rate == pytest.approx(0.02, abs=0.015)


def test_plan_subgoals() -> None:
    vlm = _sim(plan_false_alarm=0.0, plan_recall=1.0)
    vlm.reset(episode(0), "bed", [])
    pano = make_panorama(
        {
            0: [Patch("bed", 40, 100, 20, 140)],
            1: [Patch("nightstand", 60, 100, 60, 90)],
            2: [Patch("door", 10, 110, 60, 100)],
            3: [Patch("gizmo", 60, 100, 60, 90)],
        }
    )
    vlm.predict(pano, "bed")
    assert vlm.plan(pano[0], "bed", None).subgoal == "the bed"
    assert vlm.plan(pano[1], "bed", "the bed").subgoal.startswith("the nightstand")
    assert vlm.plan(pano[2], "bed", None).subgoal == "the doorway"
    assert vlm.plan(pano[3], "bed", None).subgoal == "the open space ahead"  # unknown label


# -- Goal --------------------------------------------------------------------
def test_goal_recall_and_pixel_on_target() -> None:
    vlm = SimulatedVLM()
    pano = make_panorama({0: [BIG_CHAIR]})
    pixels: list[tuple[int, int]] = []

    def confirm(v: SimulatedVLM) -> bool:
        r = v.goal(pano[0], "chair")
        if r.pixel is not None:
            pixels.append(r.pixel)
        return r.pixel is not None

    assert _rate(vlm, "chair", [], confirm) == pytest.approx(0.85, abs=TOL)
    us, vs = np.array(pixels).T
    assert abs(us.mean() - 79.5) < 1.0 and abs(vs.mean() - 69.5) < 1.0
    assert 2.0 < us.std() < 6.0  # pixel noise, sigma 4 px
    seg = pano[0].segmentation
    assert seg is not None
    on_target = np.mean([seg[v, u] == 1 for u, v in pixels])
    assert on_target > 0.95


def test_goal_confirms_lookalike_at_its_rate_and_hints_skip_goal_by_default() -> None:
    vlm = SimulatedVLM()
    pano = make_panorama({0: [BIG_STOOL]})

    def confirm(v: SimulatedVLM) -> bool:
        return v.goal(pano[0], "chair").pixel is not None

    assert _rate(vlm, "chair", [], confirm) == pytest.approx(0.3, abs=TOL)
    # The paper puts hints into the Predict and Plan prompts only.
    assert _rate(vlm, "chair", _hints("chair"), confirm) == pytest.approx(0.3, abs=TOL)
    with_goal = _sim(hint_roles=("predict", "plan", "goal"))
    assert _rate(with_goal, "chair", _hints("chair"), confirm) == pytest.approx(0.09, abs=TOL)


def test_goal_rejects_empty_view() -> None:
    vlm = SimulatedVLM()
    pano = make_panorama({0: [Patch("table", 40, 100, 50, 110)]})
    assert _rate(vlm, "chair", [], lambda v: v.goal(pano[0], "chair").confirmed) == 0.0


# -- Act ---------------------------------------------------------------------
def test_act_aims_at_the_confirmed_target_with_an_error_rate() -> None:
    # The chair is on the left of the view; the wall leaves room for several arrows.
    pano = make_panorama({0: [Patch("chair", 50, 100, 10, 40, 2.5)]}, depth=6.0)
    view = pano[0]
    cands = candidates_from_view(view)
    assert len(cands) >= 3
    vlm = _sim(goal_recall=1.0, plan_recall=1.0)
    vlm.reset(episode(0), "chair", [])
    vlm.predict(pano, "chair")
    pixel = vlm.goal(view, "chair").pixel
    assert pixel is not None
    bearing = math.atan2(*reversed(view.back_project(*pixel)[:2]))
    aimed = min(cands, key=lambda c: abs(c.bearing - bearing)).index
    assert aimed == 1  # leftmost

    def picks_aimed(v: SimulatedVLM) -> bool:
        v.plan(view, "chair", None)
        assert v.goal(view, "chair").confirmed
        return v.act(view, cands, "the chair").choice == aimed

    assert _rate(vlm, "chair", [], picks_aimed) == pytest.approx(0.9, abs=TOL)


def test_act_explores_the_most_open_candidate() -> None:
    # A box blocks the right half: the longest candidates are on the left.
    pano = make_panorama({0: [Patch("box", 0, 120, 90, 160, 1.8)]}, depth=6.0)
    view = pano[0]
    cands = candidates_from_view(view)
    vlm = _sim(act_error=0.0)
    vlm.reset(episode(0), "chair", [])
    vlm.predict(pano, "chair")
    choice = vlm.act(view, cands, "the open space ahead").choice
    longest = max(cands, key=lambda c: (c.distance, -c.index))
    assert choice == longest.index


def test_act_stops_next_to_the_confirmed_target() -> None:
    pano = make_panorama({0: [Patch("chair", 30, 120, 40, 120, 0.6)]})
    vlm = _sim(goal_recall=1.0, goal_pixel_sigma=0.0)
    vlm.reset(episode(0), "chair", [])
    vlm.predict(pano, "chair")
    assert vlm.goal(pano[0], "chair").confirmed
    assert vlm.act(pano[0], [], "the chair").choice == "STOP"
    with pytest.raises(ValueError, match="at least one candidate"):
        vlm.act(pano[1], [], "the open space ahead")


# -- accounting ----------------------------------------------------------------
def test_usage_is_constant_in_episode_length() -> None:
    vlm = SimulatedVLM()
    vlm.reset(episode(0), "chair", _hints("chair"))
    pano = make_panorama()
    first = vlm.predict(pano, "chair").usage
    for _ in range(30):
        last = vlm.predict(pano, "chair").usage
    assert first.images == last.images == 6
    assert first.prompt_tokens == last.prompt_tokens > 6 * 258
    bare = SimulatedVLM()
    bare.reset(episode(0), "chair", [])
    assert bare.predict(pano, "chair").usage.prompt_tokens < first.prompt_tokens
    plan = vlm.plan(pano[0], "chair", None).usage
    assert plan.images == 1 and 0 < plan.completion_tokens < 50 and plan.latency_s >= 0.0


# -- config and plugin -----------------------------------------------------------
def test_yaml_mirrors_every_knob_and_default() -> None:
    data = yaml.safe_load(CONFIG_FILE.read_text())
    assert data["backend"] == "sim"
    assert set(data) == set(SimVLMConfig.model_fields)
    assert SimVLMConfig(**data) == SimVLMConfig()


def test_config_rejects_unknown_and_bad_knobs() -> None:
    with pytest.raises(ValidationError, match="plan_recal"):
        SimVLMConfig(plan_recal=0.5)  # type: ignore[call-arg]
    with pytest.raises(ValidationError, match="goal_recall"):
        SimVLMConfig(goal_recall=1.5)
    with pytest.raises(ValidationError, match=r"priors\.bed\.sink"):
        SimVLMConfig(priors={"bed": {"sink": 3.0}})


def test_plugin_registers_the_sim_factory() -> None:
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs)
    pm.register(vlm_plugin)
    pm.check_pending()
    found: dict[str, Callable[..., Any]] = {}
    pm.hook.skillnav_register_vlm_backends(register=found.__setitem__)
    assert set(found) == {"sim", "openai", "pixel"}
    backend = found["sim"](**yaml.safe_load(CONFIG_FILE.read_text()))
    assert isinstance(backend, SimulatedVLM) and isinstance(backend, VLMBackend)
    with pytest.raises(ValidationError):
        found["sim"](nonsense=1)


def test_view_without_segmentation_sees_no_objects() -> None:
    vlm = SimulatedVLM()
    vlm.reset(episode(0), "chair", [])
    view = make_view(patches=[BIG_CHAIR], labels={})
    pano = make_panorama()
    vlm.predict(pano, "chair")
    assert vlm.goal(view, "chair").pixel is None
