"""Test settings of the revisit-penalty package.

The tests run from a checkout as well as after ``pip install -e .``: the
package root goes on ``sys.path`` so that both ``skillnav_revisit_penalty``
and the ``hydra_plugins`` namespace portion are importable either way.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))
