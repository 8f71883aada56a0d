"""Run every benchmark and record the output in ``docs/benchmarks.md``.

Usage: ``python -m bench`` from the checkout (``--no-write`` only prints).
Each benchmark prints its own figures, measured side by side in one run;
this runner adds a description of the machine and the exact commands.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BENCHES = [
    (
        "Agent step breakdown (vlm=sim, all built-in skills)",
        ["bench/bench_agent.py", "--episodes", "3"],
    ),
    ("pybullet world: panorama, scene build, memory", ["bench/bench_sim.py"]),
    ("Mapping per step", ["bench/bench_mapping.py"]),
]


def machine() -> str:
    """One paragraph about the machine the figures come from."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (
        f"{os.cpu_count()} logical cores ({cpu}), Python {platform.python_version()}, "
        f"{platform.system()} {platform.release()}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--no-write", action="store_true", help="print, do not write the doc")
    args = parser.parse_args()
    env = {**os.environ, "PYTHONPATH": str(ROOT), "SKILLNAV_LOAD_PLUGINS": ""}
    sections = []
    for title, cmd in BENCHES:
        print(f"== {title}", flush=True)
        started = time.perf_counter()
        out = subprocess.run(
            [sys.executable, *cmd], cwd=ROOT, env=env, capture_output=True, text=True, check=True
        ).stdout
        print(out, flush=True)
        took = time.perf_counter() - started
        sections.append(
            f"## {title}\n\n`python {' '.join(cmd)}` ({took:.0f} s)\n\n```\n{out.strip()}\n```\n"
        )
    doc = (
        "# Benchmarks\n\n"
        "Written by `python -m bench`; every figure below was measured in that one run.\n"
        "Benchmarks print figures and ratios; they are not pass/fail tests.\n\n"
        f"Machine: {machine()}.\n\n" + "\n".join(sections)
    )
    if not args.no_write:
        (ROOT / "docs" / "benchmarks.md").write_text(doc)
        print("wrote docs/benchmarks.md")


if __name__ == "__main__":
    main()
