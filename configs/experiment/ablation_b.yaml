# @package _global_
# Paper Table 2 row (b): experience-hint memory, no skills.
skills: none
agent:
  memory: hints
