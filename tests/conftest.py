"""Test-wide settings.

Installed third-party plugins must never leak into the tests, so the
registry loads only the built-in distribution unless a test says otherwise.
Hypothesis has a derandomized ``ci`` profile (the default) and a heavier
``fuzzing`` profile, chosen with ``HYPOTHESIS_PROFILE``.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

os.environ["SKILLNAV_LOAD_PLUGINS"] = os.environ.get("SKILLNAV_TEST_PLUGINS", "")

settings.register_profile(
    "ci",
    max_examples=200,
    derandomize=True,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("fuzzing", max_examples=20000, deadline=None, print_blob=True)
settings.register_profile("dev", max_examples=50, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
