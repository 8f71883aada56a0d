# The primary config of `skillnav eval`. Every group below can be overridden on
# the command line, e.g. `skillnav eval benchmark=houses_val vlm=sim skills=none`.
defaults:
  - _self_
  - benchmark: default
  - world: default
  - vlm: sim
  - agent: default
  - eval: default
  - optional experiment: null

# Which skills run: `all` (every registered skill), `none`, or a list of names,
# e.g. `skills=[anti_stuck,abab]`. Resolved by the plugin registry, so a
# third-party skill needs no YAML of ours.
skills: all
# Per-skill parameters, validated by each skill's Params model:
# `skill_params.anti_stuck.tau_move=0.05`.
skill_params: {}

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
