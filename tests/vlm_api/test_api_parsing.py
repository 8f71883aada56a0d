"""Reply parsing: JSON extraction, coercion, range checks, and the repair/fallback path."""

from __future__ import annotations

import math

import pytest
from api_views import candidates, episode, make_panorama, make_view

from skillnav_core.vlm.chat import ChatVLM, Completion, Message, VLMCallError
from skillnav_core.vlm.parsing import (
    ReplyParseError,
    extract_json_object,
    parse_act,
    parse_goal,
    parse_plan,
    parse_predict,
)
from skillnav_core.vlm.prompting import Role


# -- JSON extraction ------------------------------------------------------------
def test_extracts_from_fences_and_prose() -> None:
    text = 'Sure! Here you go:\n```json\n{"0": 3, "1": "7"}\n```\nHope this helps {not json}.'
    assert extract_json_object(text) == {"0": 3, "1": "7"}


def test_skips_unbalanced_and_non_json_candidates() -> None:
    assert extract_json_object('I think {maybe} so. {"choice": 2}') == {"choice": 2}
    assert extract_json_object('{"subgoal": "the {odd} door", "detected": false}') == {
        "subgoal": "the {odd} door",
        "detected": False,
    }


def test_relaxed_python_style_is_read_without_evaluating() -> None:
    assert extract_json_object("{'detected': True, 'subgoal': 'door',}") == {
        "detected": True,
        "subgoal": "door",
    }
    with pytest.raises(ReplyParseError):
        extract_json_object("{__import__('os').system('true')}")


@pytest.mark.parametrize("text", ["", "   ", "no json here", "[1, 2, 3]", "{unclosed"])
def test_garbage_has_no_object(text: str) -> None:
    with pytest.raises(ReplyParseError):
        extract_json_object(text)


# -- Predict --------------------------------------------------------------------
def test_predict_coerces_numbers_and_strings() -> None:
    got = parse_predict('{"Direction 0": 1, "1": "2.5", "angle_2": 3, "3": 4, "4": 5, "5": 6}', 6)
    assert got.value == (1.0, 2.5, 3.0, 4.0, 5.0, 6.0) and not got.partial


def test_predict_unwraps_lists_and_wrappers() -> None:
    assert parse_predict('{"scores": [1, 2, 3]}', 3).value == (1.0, 2.0, 3.0)
    assert parse_predict('{"scores": {"0": 1, "1": 2, "2": 3}}', 3).value == (1.0, 2.0, 3.0)


def test_predict_nan_missing_and_out_of_range_get_the_mean() -> None:
    got = parse_predict('{"0": 2, "1": NaN, "2": 11, "3": -1, "4": true, "5": 4}', 6)
    assert got.partial and got.note is not None
    assert got.value == (2.0, 3.0, 3.0, 3.0, 3.0, 4.0)
    assert parse_predict('{"0": 8}', 3).value == (8.0, 8.0, 8.0)


def test_predict_with_no_valid_score_is_an_error() -> None:
    with pytest.raises(ReplyParseError, match="no direction"):
        parse_predict('{"0": "high", "1": NaN, "7": 3}', 6)


# -- Plan / Goal / Act ----------------------------------------------------------
def test_plan_variants() -> None:
    assert parse_plan('{"Subtask": " the  door ", "Flag": "yes"}').value == ("the door", True)
    assert parse_plan('{"subgoal": "sofa", "detected": 0}').value == ("sofa", False)
    missing = parse_plan('{"detected": false}')
    assert missing.value == ("explore", False) and missing.partial
    with pytest.raises(ReplyParseError, match="detected"):
        parse_plan('{"subgoal": "sofa", "detected": "maybe"}')


def test_goal_variants() -> None:
    assert parse_goal('{"pixel": [10.4, "20"]}', 64, 48).value == (10, 20)
    assert parse_goal('{"pixel": {"x": 3, "y": 4}}', 64, 48).value == (3, 4)
    assert parse_goal('{"u": 5, "v": 6}', 64, 48).value == (5, 6)
    assert parse_goal('{"pixel": null}', 64, 48).value is None
    assert parse_goal('{"pixel": "none"}', 64, 48).value is None
    with pytest.raises(ReplyParseError, match="outside"):
        parse_goal('{"pixel": [64, 2]}', 64, 48)
    with pytest.raises(ReplyParseError):
        parse_goal('{"pixel": [NaN, 2]}', 64, 48)


def test_act_variants() -> None:
    assert parse_act('{"choice": "3"}', 4).value == 3
    assert parse_act('{"action": 2.0}', 4).value == 2
    assert parse_act('{"choice": "stop"}', 4).value == "STOP"
    for bad in ('{"choice": 5}', '{"choice": 0}', '{"choice": 1.5}', '{"choice": true}', "{}"):
        with pytest.raises(ReplyParseError):
            parse_act(bad, 4)


# -- repair and fallback through the role logic --------------------------------
class Scripted(ChatVLM):
    """A chat backend that replays canned replies and records the conversations."""

    def __init__(self, replies: list[str | Exception]) -> None:
        super().__init__()
        self.replies = list(replies)
        self.sent: list[list[Message]] = []

    def _complete(self, role: Role, messages: list[Message]) -> Completion:
        self.sent.append(messages)
        reply = self.replies.pop(0)
        if isinstance(reply, Exception):
            raise reply
        return Completion(reply)


def test_garbage_is_repaired_once() -> None:
    vlm = Scripted(["I like direction two!", '{"0": 1, "1": 2, "2": 3, "3": 4, "4": 5, "5": 6}'])
    vlm.reset(episode(), "plant", [])
    out = vlm.predict(make_panorama(), "plant")
    assert out.scores == (1, 2, 3, 4, 5, 6)
    assert not out.usage.fallback and out.usage.error is None
    assert len(vlm.sent) == 2
    repair = vlm.sent[1]
    assert repair[1] == {"role": "assistant", "content": "I like direction two!"}
    assert "could not be used" in repair[2]["content"] and '"5"' in repair[2]["content"]
    assert out.usage.images == 2  # the repair request resends the image


def test_every_role_falls_back_after_a_failed_repair() -> None:
    vlm = Scripted(["garbage"] * 8)
    vlm.reset(episode(), "plant", [])
    view, cands = make_view(), candidates(4)
    results = [
        vlm.predict(make_panorama(), "plant"),
        vlm.plan(view, "plant", None),
        vlm.goal(view, "plant"),
        vlm.act(view, cands, "explore"),
    ]
    for r in results:
        assert r.usage.fallback and r.usage.error and "after one repair" in r.usage.error
    predict, plan, goal, act = results
    assert predict.scores == (5.0,) * 6  # type: ignore[attr-defined]
    assert (plan.subgoal, plan.detected) == ("explore", False)  # type: ignore[attr-defined]
    assert goal.pixel is None  # type: ignore[attr-defined]
    longest = min(cands, key=lambda c: (-c.distance, c.index)).index
    assert act.choice == longest  # type: ignore[attr-defined]


def test_transport_failure_falls_back_without_repair() -> None:
    vlm = Scripted([VLMCallError("timed out")])
    vlm.reset(episode(), "plant", [])
    out = vlm.plan(make_view(), "plant", "the door")
    assert out.usage.fallback and "timed out" in (out.usage.error or "")
    assert len(vlm.sent) == 1


def test_partial_reply_is_a_fallback_without_error() -> None:
    vlm = Scripted(['{"0": 6, "1": 8}'])
    vlm.reset(episode(), "plant", [])
    out = vlm.predict(make_panorama(), "plant")
    assert out.scores[2:] == (7.0,) * 4 and out.usage.fallback and out.usage.error is None


def test_goal_pixel_is_scaled_back_to_the_view() -> None:
    vlm = Scripted(['{"pixel": [63, 47]}'])
    vlm.image_width = 64  # the view is 256 wide: the model saw a quarter-size image
    vlm.reset(episode(), "plant", [])
    out = vlm.goal(make_view(), "plant")
    assert "64 pixels wide and 48 pixels high" in vlm.sent[0][0]["content"][0]["text"]
    assert out.pixel == (254, 190)  # the centre of sent pixel (63, 47)


def test_hints_go_only_into_predict_and_plan() -> None:
    vlm = Scripted(['{"0": 1, "1": 1, "2": 1, "3": 1, "4": 1, "5": 1}', '{"detected": false}'] * 2)
    vlm.reset(episode(), "plant", ["a plant has leaves"])
    vlm.predict(make_panorama(), "plant")
    vlm.plan(make_view(), "plant", None)
    vlm.replies = ['{"pixel": null}']
    vlm.goal(make_view(), "plant")
    texts = [m[0]["content"][0]["text"] for m in vlm.sent]
    assert ["a plant has leaves" in t for t in texts] == [True, True, False]


def test_scores_are_finite_after_any_fallback() -> None:
    vlm = Scripted(['{"0": NaN}', '{"0": Infinity}'])
    vlm.reset(episode(), "plant", [])
    out = vlm.predict(make_panorama(), "plant")
    assert all(math.isfinite(s) for s in out.scores) and out.usage.fallback
