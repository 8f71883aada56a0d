#!/usr/bin/env bash
# The project's one test command: lint, format, types, import layers, tests.
# Run from the repository root after `python3 -m pip install -e '.[dev]'`.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== ruff check";        python3 -m ruff check .
echo "== ruff format";       python3 -m ruff format --check .
echo "== mypy";              python3 -m mypy skillnav_core skillnav_skills
echo "== import layers";     lint-imports
echo "== pytest";            python3 -m pytest -n auto "$@"
