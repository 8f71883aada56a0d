# The SkillNav agent (skillnav_core.agent.AgentConfig documents every key).
k: 6                     # panorama directions, 60 degrees apart at fixed world bearings
alpha_max: 10.0          # score ceiling (paper)
alpha_soft: 7.0          # soft-scaling ceiling (paper)
memory: hints            # hints | none: the experience prompt channel
l_max: 3                 # at most this many category hints per episode
stop_distance: 0.8       # m; STOP when the believed anchor is this close
blocked_stop_distance: 1.5  # m; or this close, when no candidate motion gets 0.25 m closer
anchor_max_separation: 1.0  # m; two confirmations closer than this form an anchor
on_skill_error: raise    # raise | disable: what a crashing skill does to the run
