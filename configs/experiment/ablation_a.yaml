# @package _global_
# Paper Table 2 row (a): no memory, no skills.
skills: none
agent:
  memory: none
