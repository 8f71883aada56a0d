# A quick slice of houses_val: its first two scenes (10 episodes, the same ones).
name: default
generator: houses
scene_seeds: [0, 1]
episodes_per_scene: 5
distance_range: [2.0, 15.0]
max_steps: 40
episodes_file: null
