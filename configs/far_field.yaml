%YAML:1.0
# Fast driving with mostly distant points (highways), and long drives: every second frame a
# keyframe, landmarks anchored in their host keyframe so the disparity-offset estimate converges
# with fewer keyframes, every frame a keyframe while that estimate exceeds 0.3 px, and a window
# solve after every second keyframe (every 4 frames, as often as the default's solves, while the
# keyframes are every second frame).
# docs/measurements.md, "far_field: a window solve every second keyframe" and "An anti-aliased
# pyramid": on 18 replays (highway, street, exact and 1.3 px off) 0.846 x the default's error in
# geometric mean (600-frame highway exact 0.384 %, default 0.441; 2.5 m a frame 1.3 px off 0.552 %,
# default 2.136), the 06 clip ATE 0.045 m (default 0.028). Not the default: worse on the 06 clip,
# on the 600-frame highways 1.3 px off (0.894 %, default 0.700), and in the first 51 frames of a
# highway 1.3 px off it converges on the offset later than the default. (Measured before ba
# estimated the disparity field by default; not re-measured since.)
keyframes:
  max_frames_between: 2
  every_frame_above_offset_px: 0.3
backend:
  host_disparity_landmarks: true
window:
  solve_every: 2
