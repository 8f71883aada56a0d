"""``skillnav plugins``: list every registered skill, VLM backend and scene generator."""

from __future__ import annotations

import argparse
import json
from typing import Any

from skillnav_core.registry import get_registry


def add_parser(sub: Any) -> None:
    """Add the ``plugins`` sub-command."""
    p = sub.add_parser("plugins", help="list registered skills, VLM backends and scenes")
    p.add_argument("--json", action="store_true", help="print a JSON list of objects")
    p.set_defaults(handler=run)


def run(ns: argparse.Namespace) -> int:
    """Print the registry as a table or as JSON."""
    entries = [e.as_dict() for e in get_registry().all_entries()]
    if ns.json:
        print(json.dumps(entries, indent=2))
        return 0
    if not entries:
        print("no plugins registered")
        return 0
    headers = ("name", "kind", "tier", "distribution", "version")
    rows = [tuple(str(e.get(h, "")) for h in headers) for e in entries]
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]
    print("  ".join(h.ljust(w) for h, w in zip(headers, widths)))
    print("  ".join("-" * w for w in widths))
    for row in rows:
        print("  ".join(c.ljust(w) for c, w in zip(row, widths)))
    return 0
