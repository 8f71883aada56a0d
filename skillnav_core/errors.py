"""Exceptions of SkillNav.

Every error a *user* can cause (a bad config, an unknown plugin name, a bad
parameter) derives from :class:`SkillNavError`. The command line prints such
an error as one message, without a traceback, and exits with status 2.
"""

from __future__ import annotations

__all__ = [
    "ConfigError",
    "DuplicateNameError",
    "FatalRunError",
    "PluginError",
    "SkillError",
    "SkillNavError",
    "TierMismatchError",
    "UnknownNameError",
]


class SkillNavError(Exception):
    """Base class of the errors that the command line reports without a traceback."""


class FatalRunError(SkillNavError):
    """Stops the whole run, not just one episode (bad API key, budget used up).

    The runner lets it through instead of recording a crashed episode;
    episodes finished before it are kept, and ``eval.resume=true`` continues.
    """


class ConfigError(SkillNavError, ValueError):
    """A configuration value is invalid; the message starts with its dotted path."""


class UnknownNameError(SkillNavError, LookupError):
    """A skill, VLM backend or scene name is not registered; lists the known names."""

    def __init__(self, kind: str, name: str, known: list[str], where: str = "") -> None:
        self.kind, self.name, self.known = kind, name, sorted(known)
        prefix = f"{where}: " if where else ""
        listing = ", ".join(self.known) if self.known else "(none registered)"
        super().__init__(
            f"{prefix}unknown {kind} {name!r}. Known {kind}s: {listing}. "
            f"Run `skillnav plugins` to see what is installed."
        )

    def __str__(self) -> str:  # LookupError would otherwise repr() the message
        return str(self.args[0])


class DuplicateNameError(SkillNavError):
    """Two plugins registered the same name for the same kind."""


class PluginError(SkillNavError):
    """A plugin could not be loaded or registered something invalid."""


class SkillError(SkillNavError, RuntimeError):
    """A skill raised, or returned something invalid, at run time.

    The message names the skill, the step and the phase (observe/propose).
    """

    def __init__(self, skill: str, step: int, phase: str, message: str) -> None:
        self.skill, self.step, self.phase = skill, step, phase
        super().__init__(f"skill {skill!r} failed in {phase} at step {step}: {message}")


class TierMismatchError(SkillError):
    """A skill returned an intervention that does not match its declared tier."""
