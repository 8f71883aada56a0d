"""Hydra configs shipped by this package (``pkg://skillnav_revisit_penalty.configs``).

Hydra reads ``pkg://`` sources through the import system, so this directory
must be a package; the YAML files sit beside this file, grouped as in
SkillNav's own ``configs/`` (here: ``experiment/``).
"""
