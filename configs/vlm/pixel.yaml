# vlm=pixel: the pixel-only VLM (skillnav_core.vlm.pixel), in-process. It sees
# only the RGB images a chat VLM would get and answers with colour/shape cues;
# honest and weak by design (docs/vlm-backends.md lists its cues and failures).
backend: pixel
image_format: png               # png: lossless, so no JPEG artefacts disturb the colour cues
jpeg_quality: 90
image_width: null               # resize views to this width; null: as rendered
engine:
  min_share: 0.002              # smallest blob (share of the image) that counts as a sighting
  evidence_saturation: 0.01     # blob share giving full target evidence in Predict
  stop_share: 0.12              # Act answers STOP when the target blob is at least this big
  base_score: 2.0               # Predict: base + target_weight*evidence + open_weight*openness
  target_weight: 7.0
  open_weight: 1.5
