"""Evaluation: run a benchmark's episodes, label them from ground truth, summarise.

Only this package (and the simulator's ground-truth objects it uses) sees
ground truth. Outputs are described in DESIGN.md, "Outputs of an evaluation
run": ``episodes.jsonl`` (one line per finished episode, flushed as it ends),
``steps/<id>.jsonl`` (per-step logs) and ``summary.json``.
"""

from skillnav_core.eval.config import EvalConfig, RunConfig, validate_run_config
from skillnav_core.eval.evaluator import count_loop_events, count_stuck_events, label_episode
from skillnav_core.eval.summary import summarize

__all__ = [
    "EvalConfig",
    "RunConfig",
    "count_loop_events",
    "count_stuck_events",
    "label_episode",
    "summarize",
    "validate_run_config",
]
