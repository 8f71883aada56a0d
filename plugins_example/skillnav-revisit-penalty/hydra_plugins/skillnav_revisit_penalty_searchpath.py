"""Hydra search-path plugin: lets Hydra find the configs shipped in this package.

Hydra imports every module of the ``hydra_plugins`` namespace package at
start-up and runs each :class:`SearchPathPlugin` it finds. Ours appends
``pkg://skillnav_revisit_penalty.configs``, so ``+experiment=revisit_penalty``
resolves to the YAML inside the installed package. The module imports only
Hydra, since every Hydra program on the machine imports it.
"""

from __future__ import annotations

from hydra.core.config_search_path import ConfigSearchPath
from hydra.plugins.search_path_plugin import SearchPathPlugin

PROVIDER = "skillnav-revisit-penalty"
CONFIGS = "pkg://skillnav_revisit_penalty.configs"


class RevisitPenaltySearchPathPlugin(SearchPathPlugin):
    """Append this package's config directory to Hydra's config search path."""

    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        """Add ``pkg://skillnav_revisit_penalty.configs`` after the existing sources."""
        search_path.append(provider=PROVIDER, path=CONFIGS)
