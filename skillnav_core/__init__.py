"""SkillNav: score-level skill intervention for zero-shot object-goal navigation.

The minimal core (this package's top level) defines the tier protocol, the
composer, the skill base class, the Refinement Layer, the hook specs and the
plugin registry, plus the observation and state types that every other layer
shares. It depends on numpy, pluggy and pydantic only. The runtime around it
lives in the sub-packages ``mapping``, ``vlm``, ``sim``, ``eval`` and ``cli``.
"""

from skillnav_core.composer import CANONICAL_ORDER, compose
from skillnav_core.errors import (
    ConfigError,
    DuplicateNameError,
    FatalRunError,
    PluginError,
    SkillError,
    SkillNavError,
    TierMismatchError,
    UnknownNameError,
)
from skillnav_core.hookspecs import hookimpl
from skillnav_core.refinement import Refinement, RefinementLayer, SkillFailure, SkillTrace
from skillnav_core.registry import Registry, get_registry, load_registry
from skillnav_core.skill import Skill, SkillParams, StepContext
from skillnav_core.state import (
    STOP,
    Action,
    Anchor,
    CameraIntrinsics,
    Confirmation,
    Env,
    EpisodeSpec,
    History,
    MoveAction,
    Observation,
    Panorama,
    Pose,
    StepFeedback,
    Stop,
    Surroundings,
    View,
    anchor_from_confirmations,
    camera_pose,
    direction_bearings,
    wrap_angle,
)
from skillnav_core.tiers import (
    ALPHA_MAX,
    ALPHA_SOFT,
    Disk,
    HardOverride,
    Intervention,
    LowerBoundBoost,
    SoftScaling,
    Tier,
)

__version__ = "0.1.0"

__all__ = [
    "ALPHA_MAX",
    "ALPHA_SOFT",
    "CANONICAL_ORDER",
    "STOP",
    "Action",
    "Anchor",
    "CameraIntrinsics",
    "ConfigError",
    "Confirmation",
    "Disk",
    "DuplicateNameError",
    "Env",
    "EpisodeSpec",
    "FatalRunError",
    "HardOverride",
    "History",
    "Intervention",
    "LowerBoundBoost",
    "MoveAction",
    "Observation",
    "Panorama",
    "PluginError",
    "Pose",
    "Refinement",
    "RefinementLayer",
    "Registry",
    "Skill",
    "SkillError",
    "SkillFailure",
    "SkillNavError",
    "SkillParams",
    "SkillTrace",
    "SoftScaling",
    "StepContext",
    "StepFeedback",
    "Stop",
    "Surroundings",
    "Tier",
    "TierMismatchError",
    "UnknownNameError",
    "View",
    "__version__",
    "anchor_from_confirmations",
    "camera_pose",
    "compose",
    "direction_bearings",
    "get_registry",
    "hookimpl",
    "load_registry",
    "wrap_angle",
]
