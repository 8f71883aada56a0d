# vlm=sim: the simulated VLM (skillnav_core.vlm.SimulatedVLM), the default backend.
# Every knob of SimVLMConfig is here, with its default; docs/vlm.md explains them.
# Defaults were set before any skill was tuned; calibrate them against the
# skills-off baseline only (paper: SR ~70, FP ~10, MS ~20).
backend: sim
seed: 0                           # mixed into every draw, besides the episode seed

# perception shared by the roles
detect_range: 5.0                 # m; object pixels farther than this are unseen
min_fraction: 1.0e-4              # share of the image an object needs to be seen at all

# Predict: score = base + w_t*target + w_c*context + w_o*open + N(0, sigma), clipped to [0, 10]
predict_base: 2.0
predict_target_weight: 7.0
predict_target_saturation: 0.01   # target share of the image giving full target evidence
predict_context_weight: 3.0
predict_context_saturation: 0.02  # share of the image giving a context object full strength
predict_open_weight: 1.5
predict_open_saturation: 4.0      # m; median mid-band depth counted as fully open
predict_noise_sigma: 1.0
predict_confusion: 0.35           # P(a look-alike in view counts as the target)

# Plan: P(detect) = plan_recall * size; P(false detection) = plan_confusion * size
plan_recall: 0.9
plan_saturation: 0.01             # size = min(1, sqrt(share / saturation))
plan_confusion: 0.3
plan_false_alarm: 0.02            # P(detection with nothing there)

# Goal: P(confirm target) = goal_recall * size; P(confirm look-alike) = goal_confusion * size
goal_recall: 0.85
goal_saturation: 0.005
goal_confusion: 0.3
goal_pixel_sigma: 4.0             # px; Gaussian noise on the returned pixel

# Act
act_error: 0.1                    # P(another candidate than the aimed one)
act_stop_distance: 0.8            # m; STOP when the confirmed pixel is this close (0: never)

# Experience hints: a confusion rate is multiplied by hint_factor when a hint names the look-alike
hint_factor: 0.3
hint_roles: [predict, plan]       # the roles whose prompts carry the hints (as in the paper)

# target -> categories the model may take for it
lookalikes:
  chair: [stool]
  sofa: [bench, ottoman, bed]
  bed: [sofa]
  tv_monitor: [picture_frame, mirror]
  plant: []
  toilet: []

# target -> {category seen: weight in [-1, 1]}; "*" applies to every target
priors:
  "*": {door: 0.3}
  chair: {table: 1.0, desk: 1.0, counter: 0.4, coffee_table: 0.4, sofa: 0.3, bookshelf: 0.3,
          lamp: 0.2, bathtub: -0.5, toilet: -0.3}
  bed: {nightstand: 1.0, wardrobe: 0.8, lamp: 0.3, fridge: -0.5, counter: -0.4, bathtub: -0.5,
        toilet: -0.5}
  plant: {sofa: 0.3, coffee_table: 0.3, bookshelf: 0.3, table: 0.3, tv_stand: 0.2, lamp: 0.2,
          desk: 0.2}
  toilet: {sink: 1.0, bathtub: 1.0, bed: -0.5, sofa: -0.5, fridge: -0.5, counter: -0.3}
  tv_monitor: {tv_stand: 1.0, sofa: 0.7, coffee_table: 0.6, desk: 0.5, bathtub: -0.5,
               toilet: -0.5}
  sofa: {coffee_table: 1.0, tv_stand: 0.7, tv_monitor: 0.5, lamp: 0.3, bookshelf: 0.2,
         bathtub: -0.5, toilet: -0.5}
