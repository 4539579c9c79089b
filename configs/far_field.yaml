%YAML:1.0
# Fast driving with mostly distant points (highways), and long drives: every second frame a
# keyframe, landmarks anchored in their host keyframe so the disparity-offset estimate converges
# with fewer keyframes, and every frame a keyframe while that estimate exceeds 0.3 px.
# docs/measurements.md, "Keyframes by the calibration": better than the default on the synthetic
# highway (exact and 1.3 px off), the 06 clip and the 4541-frame street replay; worse on
# 100-frame street drives.
keyframes:
  max_frames_between: 2
  every_frame_above_offset_px: 0.3
backend:
  host_disparity_landmarks: true
