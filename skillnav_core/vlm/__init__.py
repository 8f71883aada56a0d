"""The VLM layer: the four roles' protocol, their results, prompts, hints and backends.

Depends on :mod:`skillnav_core.state` (and numpy, cv2, pydantic, yaml) only;
it never imports the simulator or the maps. See ``docs/vlm.md`` and
``docs/vlm-backends.md``. The ``openai`` backend lives in
:mod:`skillnav_core.vlm.openai_backend` and is imported only when used, so
the ``openai`` package loads only for ``vlm=openai``.
"""

from skillnav_core.vlm.backend import VLMBackend
from skillnav_core.vlm.candidates import candidates_from_view, draw_candidates
from skillnav_core.vlm.chat import BudgetExceededError, ChatVLM, VLMConfigError
from skillnav_core.vlm.hints import Hint, format_hints, hint_categories, load_hints
from skillnav_core.vlm.pixel import PixelEngine, PixelVLM, PixelVLMConfig, make_pixel_vlm
from skillnav_core.vlm.prompting import (
    ROLES,
    TOKENS_PER_IMAGE,
    Role,
    estimate_tokens,
    render_prompt,
)
from skillnav_core.vlm.sim_config import DEFAULT_LOOKALIKES, DEFAULT_PRIORS, SimVLMConfig
from skillnav_core.vlm.simulated import SimulatedVLM, hinted_lookalikes, make_simulated_vlm
from skillnav_core.vlm.types import (
    ALPHA_MAX,
    MAX_CANDIDATE_DISTANCE,
    ActResult,
    Candidate,
    GoalResult,
    PlanResult,
    PredictResult,
    Usage,
)

__all__ = [
    "ALPHA_MAX",
    "DEFAULT_LOOKALIKES",
    "DEFAULT_PRIORS",
    "MAX_CANDIDATE_DISTANCE",
    "ROLES",
    "TOKENS_PER_IMAGE",
    "ActResult",
    "BudgetExceededError",
    "Candidate",
    "ChatVLM",
    "GoalResult",
    "Hint",
    "PixelEngine",
    "PixelVLM",
    "PixelVLMConfig",
    "PlanResult",
    "PredictResult",
    "Role",
    "SimVLMConfig",
    "SimulatedVLM",
    "Usage",
    "VLMBackend",
    "VLMConfigError",
    "candidates_from_view",
    "draw_candidates",
    "estimate_tokens",
    "format_hints",
    "hint_categories",
    "hinted_lookalikes",
    "load_hints",
    "make_pixel_vlm",
    "make_simulated_vlm",
    "render_prompt",
]
