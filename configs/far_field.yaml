%YAML:1.0
# Fast driving with mostly distant points (highways), and long drives: every second frame a
# keyframe, landmarks anchored in their host keyframe so the disparity-offset estimate converges
# with fewer keyframes, every frame a keyframe while that estimate exceeds 0.3 px, and a window
# solve after every second keyframe (every 4 frames, as often as the default's solves, while the
# keyframes are every second frame).
# docs/measurements.md, "far_field: a window solve every second keyframe": on 18 replays (highway,
# street, exact and 1.3 px off) 0.825 x the default's error in geometric mean (0.79 x this file's
# before the solve interval), on the 1101-frame highway 0.478 % (default 0.695), the 4541-frame
# street 0.159 % (default 0.191), the 06 clip ATE 0.027 m (default 0.040). Not the default: on
# 51-frame highway clips 1.3 px off it converges on the offset later than the default
# (anti-aliased highway ATE 1.16 m against 0.16), and on one 100-frame street it is worse.
# These figures are with features.pyramid: direct (before the cascaded pyramid); with the
# cascade: the 600-frame highway 0.384 % exact (default 0.441), 1.3 px off 0.894 (default 0.700).
keyframes:
  max_frames_between: 2
  every_frame_above_offset_px: 0.3
backend:
  host_disparity_landmarks: true
window:
  solve_every: 2
