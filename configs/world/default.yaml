# The simulated body, its motion and its camera (skillnav_core.sim.WorldConfig).
agent_radius: 0.18       # m, cylinder body
max_move: 1.7            # m, longest polar primitive
substep: 0.05            # m, motion is collision-checked in increments of this
slide: false             # slide along a wall after contact instead of stopping
renderer: tiny           # tiny (pybullet's CPU TinyRenderer) | egl (when available)
sensor:
  width: 256
  height: 192
  hfov_deg: 79.0
  camera_height: 0.88    # m
  pitch: -0.25           # rad, slight downward tilt (WMNav's value)
  max_depth: 10.0        # m; farther pixels read max_depth
  near: 0.05
  directions: 6          # K views per panorama
