"""Evaluation: run a benchmark's episodes, label them from ground truth, summarise.

Only this package (and the simulator's ground-truth objects it uses) sees
ground truth. Outputs are described in DESIGN.md, "Outputs of an evaluation
run": ``episodes.jsonl`` (one line per finished episode, flushed as it ends),
``steps/<id>.jsonl`` (per-step logs) and ``summary.json``.

Modules: ``config`` (the validated run config), ``runner`` (episodes in,
files out), ``executors`` (serial, process), ``sources`` (worlds, agents and
backends from a config), ``evaluator`` (labels and event counters) and
``summary``. Only the light ``evaluator`` and ``summary`` are imported here,
so reading results does not load the agent.
"""

from skillnav_core.eval.evaluator import count_loop_events, count_stuck_events, label_episode
from skillnav_core.eval.summary import summarize

__all__ = ["count_loop_events", "count_stuck_events", "label_episode", "summarize"]
