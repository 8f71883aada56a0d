"""``summary.json`` from the lines of ``episodes.jsonl``.

Rates are percentages in ``[0, 100]``. Crashed episodes (outcome ``error``)
count in ``episodes`` and as failures in every rate. Because the summary is
computed from the file's lines alone, a resumed run and an uninterrupted run
of the same configuration give the same summary.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping
from typing import Any

__all__ = ["OUTCOMES", "summarize"]

OUTCOMES = ("success", "false_positive", "max_steps", "error")


def _pct(part: float, whole: int) -> float:
    return round(100.0 * part / whole, 2) if whole else 0.0


def _mean(total: float, n: int) -> float:
    return round(total / n, 4) if n else 0.0


def summarize(lines: Iterable[Mapping[str, Any]], config: Mapping[str, Any]) -> dict[str, Any]:
    """Aggregate episode lines (sorted by id first, so order never matters)."""
    episodes = sorted(lines, key=lambda e: str(e["id"]))
    n = len(episodes)
    outcomes = Counter(e["outcome"] for e in episodes)
    spl_total = sum(float(e.get("spl") or 0.0) for e in episodes)
    per_category: dict[str, dict[str, Any]] = {}
    for e in episodes:
        cat = per_category.setdefault(e["category"], {"succ": 0, "total": 0, "spl_total": 0.0})
        cat["total"] += 1
        cat["succ"] += int(e["outcome"] == "success")
        cat["spl_total"] += float(e.get("spl") or 0.0)
    for cat in per_category.values():
        cat["sr"] = _pct(cat["succ"], cat["total"])
        cat["spl"] = _pct(cat.pop("spl_total"), cat["total"])
    activations: Counter[str] = Counter()
    for e in episodes:
        activations.update(e.get("skill_activations") or {})

    def total(key: str) -> int:
        return sum(int(e.get(key) or 0) for e in episodes)

    stuck, loops = total("stuck_events"), total("loop_events")
    return {
        "episodes": n,
        "sr": _pct(outcomes["success"], n),
        "spl": _pct(spl_total, n),
        "fp_rate": _pct(outcomes["false_positive"], n),
        "ms_rate": _pct(outcomes["max_steps"], n),
        "errors": outcomes["error"],
        "outcomes": {k: outcomes[k] for k in OUTCOMES},
        "per_category": dict(sorted(per_category.items())),
        "tokens_per_episode": _mean(total("prompt_tokens") + total("completion_tokens"), n),
        "prompt_tokens_per_episode": _mean(total("prompt_tokens"), n),
        "vlm_calls_per_episode": _mean(total("vlm_calls"), n),
        "cache_hits": total("cache_hits"),
        "vlm_errors": total("vlm_errors"),
        "vlm_fallbacks": total("vlm_fallbacks"),
        "skill_activations": dict(sorted(activations.items())),
        "skill_activations_per_episode": {k: _mean(v, n) for k, v in sorted(activations.items())},
        "skill_failures": sum(len(e.get("skill_failures") or []) for e in episodes),
        "stuck_events": stuck,
        "loop_events": loops,
        "stuck_events_per_episode": _mean(stuck, n),
        "loop_events_per_episode": _mean(loops, n),
        "mean_steps": _mean(total("steps"), n),
        "config": dict(config),
    }
