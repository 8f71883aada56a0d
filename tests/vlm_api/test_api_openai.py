"""The ``openai`` backend through the official client against the local server."""

from __future__ import annotations

import json
import os
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from api_views import candidates, episode, green_blob, make_panorama, make_view

from skillnav_core.errors import ConfigError, SkillNavError
from skillnav_core.registry import get_registry
from skillnav_core.vlm.openai_backend import (
    Budget,
    BudgetExceededError,
    OpenAIVLM,
    OpenAIVLMConfig,
    Prices,
    VLMConfigError,
    make_openai_vlm,
)
from skillnav_core.vlm.server import VLMServer, start_server
from skillnav_core.vlm.types import Usage

KEY_ENV = "SKILLNAV_TEST_VLM_KEY"
KEY = "sk-test-Zq8Xv3Lm9Pw2Rt7Yk4Nb6Hc1"


@pytest.fixture
def key(monkeypatch: pytest.MonkeyPatch) -> str:
    monkeypatch.setenv(KEY_ENV, KEY)
    return KEY


@pytest.fixture
def server() -> Iterator[tuple[VLMServer, str]]:
    with start_server() as running:
        yield running


def backend(url: str, tmp_path: Path, **kw: object) -> OpenAIVLM:
    settings: dict[str, object] = {
        "base_url": url,
        "model": "pixel",
        "api_key_env": KEY_ENV,
        "cache_dir": str(tmp_path / "cache"),
        "timeout_s": 5.0,
        "max_retries": 1,
        **kw,
    }
    return OpenAIVLM(OpenAIVLMConfig(**settings))  # type: ignore[arg-type]


def run_roles(vlm: OpenAIVLM) -> list[Usage]:
    pano = make_panorama({2: green_blob()})
    vlm.reset(episode(), "plant", ["a plant has green leaves"])
    p = vlm.predict(pano, "plant")
    pl = vlm.plan(pano[2], "plant", None)
    g = vlm.goal(pano[2], "plant")
    a = vlm.act(pano[2], candidates(4), pl.subgoal)
    assert max(range(6), key=lambda k: p.scores[k]) == 2
    assert pl.detected and "plant" in pl.subgoal
    assert g.pixel is not None and abs(g.pixel[0] - 128) <= 3 and abs(g.pixel[1] - 80) <= 3
    assert a.choice in (2, 3)  # the discs nearest the plant's column
    return [p.usage, pl.usage, g.usage, a.usage]


def test_all_four_roles_through_the_real_client(key: str, server, tmp_path: Path) -> None:
    srv, url = server
    usages = run_roles(backend(url, tmp_path, cache="off"))
    for u in usages:
        assert u.error is None and not u.fallback and not u.cache_hit
        assert u.prompt_tokens > 0 and u.completion_tokens > 0 and u.images == 1
    assert srv.stats["requests"] == 4


def test_check_passes_and_is_cheap(key: str, server, tmp_path: Path) -> None:
    _srv, url = server
    result = backend(url, tmp_path).check()
    assert result.reply == "OK" and result.model == "pixel"
    assert not (tmp_path / "cache").exists()  # the check bypasses the cache


def test_cache_miss_then_hit_then_modes(key: str, server, tmp_path: Path) -> None:
    srv, url = server
    first = run_roles(backend(url, tmp_path))
    assert not any(u.cache_hit for u in first) and srv.stats["requests"] == 4
    files = list((tmp_path / "cache").rglob("*.json"))
    assert len(files) == 4 and all(f.parent.name == f.stem[:2] for f in files)

    again = run_roles(backend(url, tmp_path))  # readwrite: a rerun makes no request
    assert all(u.cache_hit for u in again) and srv.stats["requests"] == 4
    assert [u.prompt_tokens for u in again] == [u.prompt_tokens for u in first]

    readonly = backend(url, tmp_path, cache="read")
    assert all(u.cache_hit for u in run_roles(readonly)) and srv.stats["requests"] == 4

    off = backend(url, tmp_path, cache="off")
    assert not any(u.cache_hit for u in run_roles(off)) and srv.stats["requests"] == 8


def test_read_mode_never_writes(key: str, server, tmp_path: Path) -> None:
    _srv, url = server
    run_roles(backend(url, tmp_path, cache="read"))
    assert not (tmp_path / "cache").exists()


def test_cache_key_changes_with_model_and_params(key: str, server, tmp_path: Path) -> None:
    srv, url = server
    run_roles(backend(url, tmp_path))
    run_roles(backend(url, tmp_path, model="pixel-b"))
    run_roles(backend(url, tmp_path, temperature=0.5))
    assert srv.stats["requests"] == 12


def test_cache_dir_defaults_to_env(
    monkeypatch: pytest.MonkeyPatch, key: str, tmp_path: Path
) -> None:
    monkeypatch.setenv("SKILLNAV_CACHE_DIR", str(tmp_path / "env-cache"))
    vlm = OpenAIVLM(OpenAIVLMConfig(api_key_env=KEY_ENV))
    assert vlm.cache.directory == tmp_path / "env-cache" and vlm.cache.mode == "readwrite"


# -- the key never leaks -------------------------------------------------------
def test_key_never_leaks(key: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    outputs: list[str] = []
    with start_server(require_key="another-key") as (_srv, url):
        vlm = backend(url, tmp_path)
        outputs += [repr(vlm), str(vlm), repr(vlm.config), vlm.config.model_dump_json()]
        with pytest.raises(VLMConfigError) as bad_key:
            vlm.check()
        outputs.append(str(bad_key.value))
        with pytest.raises(VLMConfigError):
            vlm.predict(make_panorama(), "plant")
    with start_server() as (_srv, url):
        echo = backend(url, tmp_path, model="error-401")  # the server echoes the key back
        with pytest.raises(VLMConfigError) as echoed:
            echo.check()
        outputs.append(str(echoed.value))
        assert "***" in str(echoed.value)
        with start_server(fault_rate=1.0, seed=3) as (_, bad_url):
            faulty = backend(bad_url, tmp_path, max_retries=0, timeout_s=0.3, cache="off")
            faulty.reset(episode(), "plant", [])
            for _ in range(4):
                outputs.append(str(faulty.plan(make_view(), "plant", None).usage))
        ok = backend(url, tmp_path)
        usages = run_roles(ok)
        outputs += [u.model_dump_json() for u in usages]
    for f in (tmp_path / "cache").rglob("*"):
        if f.is_file():
            outputs.append(f.read_text())
    captured = capsys.readouterr()
    outputs += [captured.out, captured.err]
    blob = "\n".join(outputs)
    assert "Incorrect API key" in blob and KEY_ENV in blob
    assert KEY not in blob and KEY[:10] not in blob and KEY[-8:] not in blob


def test_missing_key_is_a_config_error(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv(KEY_ENV, raising=False)
    with pytest.raises(VLMConfigError, match=f"export {KEY_ENV}"):
        make_openai_vlm(api_key_env=KEY_ENV)
    assert isinstance(VLMConfigError("x"), ConfigError)
    local = make_openai_vlm(api_key_env=KEY_ENV, require_key=False, cache_dir=str(tmp_path))
    assert local.config.require_key is False


def test_a_key_is_refused_as_a_variable_name() -> None:
    with pytest.raises(ValueError, match="NAME of an environment variable"):
        OpenAIVLMConfig(api_key_env="sk-abc123")
    with pytest.raises(ValueError):
        OpenAIVLMConfig(api_key="sk-abc")  # type: ignore[call-arg]


# -- clear stops ---------------------------------------------------------------
@pytest.mark.parametrize(
    ("model", "status", "words"),
    [
        ("error-401", 401, "rejected"),
        ("error-403", 403, "permission"),
        ("error-404", 404, "vlm.model"),
    ],
)
def test_auth_and_unknown_model_stop_before_any_episode(
    key: str, server, tmp_path: Path, model: str, status: int, words: str
) -> None:
    _srv, url = server
    vlm = backend(url, tmp_path, model=model, max_retries=3)
    start = time.perf_counter()
    with pytest.raises(VLMConfigError, match=words) as err:
        vlm.check()
    assert f"HTTP {status}" in str(err.value)
    with pytest.raises(VLMConfigError):  # also mid-run: never a fallback
        vlm.reset(episode(), "plant", [])
        vlm.plan(make_view(), "plant", None)
    assert time.perf_counter() - start < 1.0  # not retried


def test_unreachable_server_fails_the_check(key: str, tmp_path: Path) -> None:
    with start_server() as (_, url):
        pass  # the port is closed again now
    with pytest.raises(VLMConfigError, match="check request"):
        backend(url, tmp_path, max_retries=0, timeout_s=1.0).check()


# -- faults and latency --------------------------------------------------------
@pytest.mark.parametrize(("retries", "rate"), [(2, 0.4), (0, 0.5)])
def test_fault_injection_every_call_returns_a_result(
    key: str, tmp_path: Path, retries: int, rate: float
) -> None:
    with start_server(fault_rate=rate, seed=11) as (srv, url):
        vlm = backend(url, tmp_path, cache="off", timeout_s=0.5, max_retries=retries)
        vlm.reset(episode(), "plant", [])
        pano = make_panorama({2: green_blob()})
        results = []
        for _ in range(5):
            results.append(vlm.predict(pano, "plant"))
            results.append(vlm.plan(pano[2], "plant", None))
            results.append(vlm.act(pano[2], candidates(4), "explore"))
    usages = [r.usage for r in results]
    errors = sum(u.error is not None for u in usages)
    transport = srv.stats["http500"] + srv.stats["timeout"]
    assert len(results) == 15 and transport + srv.stats["garbage"] >= 3
    assert all(u.error is None or u.fallback for u in usages)  # an error always means a fallback
    if retries:
        assert srv.stats["requests"] > 15 and errors == 0  # the client's retries absorbed them
    else:
        # No retries: every transport fault costs its call; garbage costs one only if the
        # repair request also fails.
        assert transport <= errors <= transport + srv.stats["garbage"]
        assert all("request failed" in (u.error or "request failed") for u in usages)


def test_all_faults_become_counted_fallbacks(key: str, tmp_path: Path) -> None:
    with start_server(fault_rate=1.0, seed=5) as (_srv, url):
        vlm = backend(url, tmp_path, cache="off", timeout_s=0.3, max_retries=0)
        vlm.reset(episode(), "plant", [])
        results = [vlm.plan(make_view(), "plant", None) for _ in range(4)]
    assert all(r.usage.fallback and r.usage.error for r in results)
    assert all((r.subgoal, r.detected) == ("explore", False) for r in results)


def test_latency_injection_is_measured(key: str, tmp_path: Path) -> None:
    with start_server(latency_ms=150) as (_srv, url):
        vlm = backend(url, tmp_path, cache="off")
        vlm.reset(episode(), "plant", [])
        usage = vlm.plan(make_view(), "plant", None).usage
    assert 0.15 <= usage.latency_s < 2.0


# -- server ------------------------------------------------------------------
def test_server_binds_loopback_only() -> None:
    with pytest.raises(ConfigError, match="loopback"):
        VLMServer(0, host="0.0.0.0")
    with start_server() as (srv, url):
        assert srv.server_address[0] == "127.0.0.1" and url.startswith("http://127.0.0.1:")


def test_models_endpoint_via_client(key: str, server) -> None:
    import openai

    _srv, url = server
    client = openai.OpenAI(api_key=KEY, base_url=url, max_retries=0)
    assert [m.id for m in client.models.list()] == ["pixel"]
    client.close()


# -- budget and registration ---------------------------------------------------
def test_budget_charges_and_stops(key: str, server, tmp_path: Path) -> None:
    srv, url = server
    budget = Budget(Prices(input_per_m=1000.0, output_per_m=1000.0), max_usd=1.0)
    vlm = OpenAIVLM(backend(url, tmp_path, cache="off").config, budget=budget)
    vlm.reset(episode(), "plant", [])
    with pytest.raises(BudgetExceededError) as err:
        for _ in range(10):
            vlm.plan(make_view(), "plant", None)
    assert isinstance(err.value, SkillNavError) and budget.spent_usd > 1.0
    before = srv.stats["requests"]
    with pytest.raises(BudgetExceededError, match="used up"):
        vlm.plan(make_view(), "plant", None)
    assert srv.stats["requests"] == before  # refused before sending


def test_budget_estimate_and_cache_hits_are_free() -> None:
    budget = Budget(Prices(input_per_m=0.10, output_per_m=0.40), max_usd=0.5)
    est = budget.estimate(episodes=100, steps=40)
    assert est.calls == 16000 and est.prompt_tokens > 16000 * 300 and 0.4 < est.usd < 2.0
    with pytest.raises(BudgetExceededError, match="projected"):
        budget.check_estimate(1000, 40)
    hit = Usage(prompt_tokens=10**6, completion_tokens=10**6, images=1, latency_s=0, cache_hit=True)
    budget.charge(hit)
    assert budget.spent_usd == 0.0 and budget.calls == 1
    tokens = Budget(max_tokens_total=100)
    with pytest.raises(BudgetExceededError, match="max_tokens_total"):
        tokens.charge(Usage(prompt_tokens=90, completion_tokens=20, images=1, latency_s=0))


def test_backends_are_registered() -> None:
    registry = get_registry()
    assert registry.vlm_backend("openai") is not None and registry.vlm_backend("pixel") is not None


def test_presets_validate(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    import yaml

    root = Path(__file__).resolve().parents[2] / "configs" / "vlm"
    for name in ("openai", "gemini", "qwen_vllm", "ollama"):
        cfg = OpenAIVLMConfig(**yaml.safe_load((root / f"{name}.yaml").read_text()))
        assert cfg.backend == "openai" and cfg.cache == "readwrite"
        fields = set(cfg.model_dump())
        assert {f for f in fields if "key" in f} == {"api_key_env", "require_key"}
        assert "sk-" not in json.dumps(cfg.model_dump())
    assert (
        OpenAIVLMConfig(**yaml.safe_load((root / "openai.yaml").read_text())) == OpenAIVLMConfig()
    )
    monkeypatch.delenv("VLLM_API_KEY", raising=False)
    local = yaml.safe_load((root / "qwen_vllm.yaml").read_text())
    assert make_openai_vlm(**{**local, "cache_dir": str(tmp_path)}).config.require_key is False
    assert os.environ.get("VLLM_API_KEY") is None


def test_factory_takes_a_shared_budget(key: str, tmp_path: Path) -> None:
    budget = Budget(max_tokens_total=10**6)
    factory = get_registry().vlm_backend("openai")
    a = factory(budget=budget, api_key_env=KEY_ENV, cache_dir=str(tmp_path))
    b = factory(budget=budget, api_key_env=KEY_ENV, cache_dir=str(tmp_path))
    assert a.budget is budget and b.budget is budget
