# Test: procedural houses 1000..1039, 5 episodes each (200 episodes).
# Keep it untouched while tuning.
name: houses_test
generator: houses
scene_seeds: [1000, 1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012, 1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020, 1021, 1022, 1023, 1024, 1025, 1026, 1027, 1028, 1029, 1030, 1031, 1032, 1033, 1034, 1035, 1036, 1037, 1038, 1039]
episodes_per_scene: 5
distance_range: [2.0, 15.0]
max_steps: 40
episodes_file: null
