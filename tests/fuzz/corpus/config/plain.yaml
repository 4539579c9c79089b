stereo:
  method: sgbm
  subpixel: true
motion:
  planar: false
  ransac_threshold_px: 2.0
keyframes:
  min_tracked_ratio: 0.6
  max_distance_m: 4
