# Validation: procedural houses 0..19, 5 episodes each (100 episodes).
name: houses_val
generator: houses
scene_seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
episodes_per_scene: 5
distance_range: [2.0, 15.0]
max_steps: 40
episodes_file: null
