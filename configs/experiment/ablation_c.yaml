# @package _global_
# Paper Table 2 row (c): experience-hint memory and every registered skill.
skills: all
agent:
  memory: hints
