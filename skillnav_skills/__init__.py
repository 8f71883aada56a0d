"""The built-in skills of SkillNav, one plugin module each.

Each module defines one :class:`skillnav_core.Skill` and the
``skillnav_register_skills`` hook that registers it. The ``skillnav``
distribution advertises the modules as entry points, so the built-ins reach
the registry through exactly the path a third-party skill takes.

======================  =====================  ===================================
skill                   tier                   failure it fixes
======================  =====================  ===================================
``room_exhaustion``     soft                   searching an already-seen room
``target_anchor``       boost                  losing a confirmed target
``anti_stuck``          override               no progress (walls, dead ends)
``abab``                override               A-B-A-B oscillation
======================  =====================  ===================================

``docs/skills.md`` describes when each fires and why its defaults are what
they are.
"""

from skillnav_skills.abab import AbabOscillation
from skillnav_skills.anti_stuck import AntiStuck
from skillnav_skills.room_exhaustion import RoomExhaustion
from skillnav_skills.target_anchor import TargetAnchor

__all__ = ["AbabOscillation", "AntiStuck", "RoomExhaustion", "TargetAnchor"]
