"""The plugin registry: skills, VLM backends and scenes from entry points.

Every plugin, built-in or third-party, is a module advertised in the
``skillnav`` entry-point group. The registry loads them with pluggy, calls
each plugin's ``skillnav_register_*`` hooks with a ``register`` callback that
records the providing distribution, and checks what was registered.

``SKILLNAV_LOAD_PLUGINS=dist1,dist2`` limits which third-party distributions
load; an empty value loads none. The ``skillnav`` distribution's own plugins
(the built-ins) always load. ``SKILLNAV_TRACE=1`` prints every hook call.
"""

from __future__ import annotations

import importlib.metadata as metadata
import inspect
import os
import re
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Literal

import pluggy
import pydantic

from skillnav_core import hookspecs
from skillnav_core.errors import ConfigError, DuplicateNameError, PluginError, UnknownNameError
from skillnav_core.skill import Skill, SkillParams
from skillnav_core.tiers import Tier

__all__ = [
    "BUILTIN_DISTRIBUTION",
    "ENTRY_POINT_GROUP",
    "Entry",
    "Registry",
    "get_registry",
    "load_registry",
]

ENTRY_POINT_GROUP = "skillnav"
BUILTIN_DISTRIBUTION = "skillnav"
Kind = Literal["skill", "vlm", "scene"]
_HOOKS: tuple[tuple[str, Kind], ...] = (
    ("skillnav_register_skills", "skill"),
    ("skillnav_register_vlm_backends", "vlm"),
    ("skillnav_register_scenes", "scene"),
)


def _canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


@dataclass(frozen=True)
class Entry:
    """One registered object and where it came from."""

    name: str
    kind: Kind
    obj: Any
    distribution: str
    version: str
    plugin: str

    def as_dict(self) -> dict[str, Any]:
        """The JSON form printed by ``skillnav plugins --json``."""
        out: dict[str, Any] = {"name": self.name, "kind": self.kind}
        if self.kind == "skill":
            out["tier"] = self.obj.tier.label
        out["distribution"] = self.distribution
        out["version"] = self.version
        return out


@dataclass
class Registry:
    """What the loaded plugins registered, by kind and name."""

    entries: dict[Kind, dict[str, Entry]] = field(
        default_factory=lambda: {"skill": {}, "vlm": {}, "scene": {}}
    )
    plugins: list[dict[str, str]] = field(default_factory=list)

    # -- registration ----------------------------------------------------
    def add(self, entry: Entry) -> None:
        """Record an entry; a duplicate name of the same kind is an error naming both."""
        table = self.entries[entry.kind]
        if entry.name in table:
            other = table[entry.name]
            raise DuplicateNameError(
                f"{entry.kind} {entry.name!r} is registered twice: by distribution "
                f"{other.distribution!r} (plugin {other.plugin!r}) and by distribution "
                f"{entry.distribution!r} (plugin {entry.plugin!r}). Uninstall one, or exclude "
                f"it with SKILLNAV_LOAD_PLUGINS."
            )
        table[entry.name] = entry

    # -- look-up ---------------------------------------------------------
    def names(self, kind: Kind) -> list[str]:
        """Sorted registered names of one kind."""
        return sorted(self.entries[kind])

    def get(self, kind: Kind, name: str, where: str = "") -> Entry:
        """The entry called ``name``; an unknown name lists the known ones."""
        try:
            return self.entries[kind][name]
        except KeyError:
            label = {"skill": "skill", "vlm": "VLM backend", "scene": "scene generator"}[kind]
            raise UnknownNameError(label, name, self.names(kind), where) from None

    def skill_class(self, name: str, where: str = "skills") -> type[Skill]:
        """The registered skill class called ``name``."""
        cls: type[Skill] = self.get("skill", name, where).obj
        return cls

    def vlm_backend(self, name: str, where: str = "vlm.backend") -> Callable[..., Any]:
        """The registered VLM backend factory called ``name``."""
        factory: Callable[..., Any] = self.get("vlm", name, where).obj
        return factory

    def scene(self, name: str, where: str = "benchmark.generator") -> Callable[..., Any]:
        """The registered scene generator called ``name``."""
        generator: Callable[..., Any] = self.get("scene", name, where).obj
        return generator

    def resolve_skills(self, spec: str | Sequence[str] | None, where: str = "skills") -> list[str]:
        """Turn ``all``, ``none`` or a list of names into a sorted list of skill names."""
        if spec is None or spec == "none":
            return []
        if spec == "all":
            return self.names("skill")
        if isinstance(spec, str):
            spec = [s for s in spec.split(",") if s.strip()]
        names = [str(s).strip() for s in spec]
        for i, name in enumerate(names):
            self.get("skill", name, f"{where}[{i}]")
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ConfigError(f"{where}: skill {duplicates[0]!r} is listed more than once")
        return sorted(names)

    def create_skills(
        self, names: Iterable[str], params: Mapping[str, Mapping[str, Any]] | None = None
    ) -> list[Skill]:
        """Instantiate skills with validated ``skill_params``.

        Parameters for a skill that is not registered are an error (a typo
        would otherwise be silently ignored); parameters for a registered skill
        that is not selected are validated and then unused.
        """
        params = dict(params or {})
        for name in params:
            self.get("skill", name, f"skill_params.{name}")
        for name, raw in params.items():
            self.skill_class(name).validate_params(raw)
        return [self.skill_class(n)(params.get(n)) for n in names]

    def all_entries(self) -> list[Entry]:
        """Every entry, sorted by kind then name."""
        order = {"skill": 0, "vlm": 1, "scene": 2}
        return sorted(
            (e for table in self.entries.values() for e in table.values()),
            key=lambda e: (order[e.kind], e.name),
        )


def _check_skill_class(cls: Any, plugin: str) -> None:
    where = f"plugin {plugin!r}"
    if not (inspect.isclass(cls) and issubclass(cls, Skill)):
        raise PluginError(
            f"{where} registered {cls!r}, which is not a subclass of skillnav_core.Skill"
        )
    name = getattr(cls, "name", None)
    if not isinstance(name, str) or not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise PluginError(
            f"{where}: skill class {cls.__name__} needs a `name` in lower_snake_case, got {name!r}"
        )
    if not isinstance(getattr(cls, "tier", None), Tier):
        raise PluginError(f"{where}: skill {name!r} must declare `tier` as a skillnav_core.Tier")
    params = getattr(cls, "Params", None)
    if not (inspect.isclass(params) and issubclass(params, pydantic.BaseModel)):
        raise PluginError(f"{where}: skill {name!r} needs a pydantic `Params` model")
    if params.model_config.get("extra") != "forbid" and not issubclass(params, SkillParams):
        raise PluginError(f"{where}: skill {name!r}: Params must set extra='forbid'")
    if inspect.isabstract(cls):
        raise PluginError(f"{where}: skill {name!r} does not implement propose()")


def _allowlist(env: Mapping[str, str]) -> set[str] | None:
    raw = env.get("SKILLNAV_LOAD_PLUGINS")
    if raw is None:
        return None
    return {_canonical(p.strip()) for p in raw.split(",") if p.strip()}


def load_registry(
    *,
    entry_points: bool = True,
    extra_plugins: Iterable[tuple[object, str, str]] = (),
    env: Mapping[str, str] | None = None,
) -> Registry:
    """Load plugins and collect what they register.

    ``extra_plugins`` are ``(plugin, distribution, version)`` triples
    registered after the entry points (tests use it to add plugins without
    installing them). ``env`` defaults to ``os.environ``.
    """
    env = os.environ if env is None else env
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs)
    if env.get("SKILLNAV_TRACE") == "1":
        pm.add_hookcall_monitoring(
            lambda name, impls, kwargs: print(
                f"[skillnav trace] hook {name} -> {[i.plugin_name for i in impls]}", file=sys.stderr
            ),
            lambda outcome, name, impls, kwargs: None,
        )
    origin: dict[str, tuple[str, str]] = {}
    registry = Registry()
    allow = _allowlist(env)
    if entry_points:
        for ep in sorted(metadata.entry_points(group=ENTRY_POINT_GROUP), key=lambda e: e.name):
            dist = ep.dist.name if ep.dist is not None else "unknown"
            version = ep.dist.version if ep.dist is not None else "unknown"
            if (
                _canonical(dist) != BUILTIN_DISTRIBUTION
                and allow is not None
                and (_canonical(dist) not in allow)
            ):
                continue
            plugin_name = f"{dist}:{ep.name}"
            if pm.has_plugin(plugin_name):
                continue  # the same distribution seen twice on sys.path
            try:
                plugin = ep.load()
            except Exception as exc:
                raise PluginError(
                    f"could not load plugin {ep.name!r} ({ep.value}) from distribution {dist!r}: "
                    f"{type(exc).__name__}: {exc}. Fix or uninstall it, or exclude it with "
                    f"SKILLNAV_LOAD_PLUGINS."
                ) from exc
            pm.register(plugin, name=plugin_name)
            origin[plugin_name] = (dist, version)
            registry.plugins.append(
                {"plugin": plugin_name, "distribution": dist, "version": version}
            )
    for plugin, dist, version in extra_plugins:
        plugin_name = f"{dist}:{getattr(plugin, '__name__', type(plugin).__name__)}"
        pm.register(plugin, name=plugin_name)
        origin[plugin_name] = (dist, version)
        registry.plugins.append({"plugin": plugin_name, "distribution": dist, "version": version})
    try:
        pm.check_pending()
    except pluggy.PluginValidationError as exc:
        raise PluginError(f"a plugin implements an unknown hook: {exc}") from None

    for plugin_name, (dist, version) in origin.items():
        plugin = pm.get_plugin(plugin_name)
        others = [p for p in pm.get_plugins() if p is not plugin]

        for hook, kind in _HOOKS:
            caller = pm.subset_hook_caller(hook, remove_plugins=others)
            caller(register=_register_callback(registry, kind, plugin_name, dist, version))
    return registry


def _register_callback(
    registry: Registry, kind: Kind, plugin_name: str, dist: str, version: str
) -> Callable[..., None]:
    """The ``register`` callback handed to one plugin's hook, recording its origin."""

    def register(*args: Any) -> None:
        if kind == "skill":
            if len(args) != 1:
                raise PluginError(f"plugin {plugin_name!r}: register(SkillClass) takes one class")
            cls = args[0]
            _check_skill_class(cls, plugin_name)
            name, obj = cls.name, cls
        else:
            if len(args) != 2 or not isinstance(args[0], str) or not callable(args[1]):
                raise PluginError(
                    f"plugin {plugin_name!r}: register(name, factory) expects a name and "
                    f"a callable, got {args!r}"
                )
            name, obj = args
        registry.add(Entry(name, kind, obj, dist, version, plugin_name))

    return register


@lru_cache(maxsize=1)
def _cached(allow: str | None) -> Registry:
    return load_registry()


def get_registry() -> Registry:
    """The process-wide registry, loaded once per ``SKILLNAV_LOAD_PLUGINS`` value."""
    return _cached(os.environ.get("SKILLNAV_LOAD_PLUGINS"))
