# @package _global_
# Revisit penalty with the two override skills that keep the agent moving.
# Select with `skillnav eval +experiment=revisit_penalty` (or `experiment=...`
# when the primary config has an `experiment` default).
skills: [revisit_penalty, anti_stuck, abab]
skill_params:
  revisit_penalty:
    strength: 0.5
