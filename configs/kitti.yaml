%YAML:1.0
# StereoVO configuration for KITTI odometry sequences. Every accepted key is listed here with
# its default; a key that is absent keeps its default, an unknown key is an error.

odometry:
  # pnp: frontend only | ba: with the sliding-window bundle adjustment
  mode: ba
  # RANSAC seed; same input + config + seed = same trajectory, bit for bit
  seed: 1
  # ba: batch bundle adjustment over all keyframes, in blocks as they leave the window
  refine: false

frontend:
  # 2: left and right features extracted in parallel (identical result to 1)
  threads: 2

features:
  # fast_orb: grid-bucketed FAST + ORB descriptors | orb: OpenCV ORB | sift
  type: fast_orb
  # per image, after bucketing
  max_features: 2000
  # image pyramid scale between levels
  scale_factor: 1.2
  # pyramid levels
  levels: 8
  # fast_orb: cascade: each level shrunk from the one before (anti-aliased) | direct: from the image
  # | auto: direct in pnp, cascade in ba (what the real clips chose)
  pyramid: auto
  # FAST corner threshold
  fast_threshold: 20
  # fast_orb: retried in grid cells where the first pass finds nothing
  min_fast_threshold: 7
  # bucketing grid, so features spread over the whole image
  grid_cols: 16
  grid_rows: 6
  # keypoints nearer the image border are dropped
  border_px: 16
  # strip the other camera does not see (left: left edge, right: right edge)
  overlap_margin_px: 32
  # keypoints only in the image rows [row_begin, row_end) (row_end 0: to the last row), e.g. to
  # leave out a vehicle's hood
  row_begin: 0
  row_end: 0

stereo:
  # sparse: row-epipolar descriptor matching | bm: StereoBM | sgbm: StereoSGBM
  method: sparse
  # sparse: |v_left - v_right| allowed (scaled by 1.2^octave)
  row_tolerance_px: 2.0
  min_disparity_px: 1.0
  max_disparity_px: 160.0
  # sparse, binary descriptors (Hamming)
  max_descriptor_distance: 60
  max_descriptor_distance_l2: 250.0   # sparse, SIFT (L2)
  # best / second best along the row
  ratio: 0.9
  # sparse: SAD patch search with a parabola fit along the row, then subpixel_method
  subpixel: true
  # align: from the parabola's column, Gauss-Newton alignment of the patches along the row
  # (Lanczos-3 interpolation), which does not lock disparities towards whole pixels as the
  # parabola does | parabola: stop at the parabola (docs/measurements.md, "Sub-pixel stereo by
  # row alignment") | auto: parabola in pnp, align in ba (what the real clips chose)
  subpixel_method: auto
  # SAD patch half size (px)
  patch_radius: 3
  # depth limit (in baselines) of points trusted for translation
  max_depth_baselines: 40.0
  # bm / sgbm block size (odd)
  dense_block_size: 9

association:
  # ransac | clique (correspondence graph, greedy consistent clique) | both
  consistency: both
  # guided search around the constant-velocity prediction
  search_radius_px: 15.0
  # retried when the narrow search finds too few matches
  wide_search_radius_px: 60.0
  # below: widen, then match descriptors over the whole image
  min_guided_matches: 200
  # then the map again around its projections with the estimated pose (scaled by 1.2^octave);
  # kept when its refinement keeps more inliers. 0: off
  rematch_radius_px: 5.0
  # Lowe's ratio test
  ratio: 0.8
  # binary descriptors
  max_hamming: 64
  max_l2: 300.0       # SIFT
  # unguided matching: mutual best matches only
  cross_check: false
  # edge if | |a_i - a_j| - |b_i - b_j| | <= abs + depth term
  clique_abs_tolerance_m: 0.05
  clique_depth_tolerance_per_m2: 0.002  # depth term: per m^2 of z_i^2 + z_j^2
  # candidates kept for the graph (nearest first)
  clique_max_nodes: 600

motion:
  # pnp: P3P RANSAC + refinement | alignment: 3D-3D RANSAC + refinement
  estimator: pnp
  # 3 dof (x, z, yaw) for ground robots
  planar: false
  # fewer: the frame is lost (constant-velocity pose, counted in lost_frames)
  min_inliers: 15
  ransac_iterations: 200
  # scaled by 1.2^octave
  ransac_threshold_px: 2.0
  # robust Gauss-Newton rounds with chi-square outlier reclassification
  refine_rounds: 4
  refine_iterations: 10
  # refinement also uses the right-image column
  use_stereo_residual: true

keyframes:
  # new keyframe when tracked < ratio * tracked at the reference
  min_tracked_ratio: 0.5
  # ... or fewer tracked inliers than this
  min_tracked: 100
  # ... or this many frames since the reference
  max_frames_between: 1
  # ... or this far from the reference
  max_distance_m: 5.0
  # every frame while the estimated disparity offset exceeds this (px; 0: off); matters only
  # with max_frames_between > 1
  every_frame_above_offset_px: 0.3

window:
  # keyframes in the sliding window
  size: 8
  # the oldest ones held fixed (the gauge)
  fixed_keyframes: 1
  # window solve after every n-th keyframe (and after tracking loss); below size
  solve_every: 4
  # the solve runs while the next frames are tracked; applied before tracking the frame this
  # many frames after its keyframe (1: the next one)
  apply_after_frames: 1

backend:
  # per window solve (warm-started), then the re-solve after outlier culling
  max_iterations: 4
  # <= 0: no time limit (a limit makes results load-dependent)
  max_solver_time_s: 0.0
  # landmarks as pixel + measured disparity in their first stereo keyframe (the disparity
  # offset then moves their depths with it) instead of world points
  host_disparity_landmarks: false
  # Estimate the right camera's disparity offset (measured minus implied disparity, px) in the
  # window solves, from motion parallax against stereo disparity; prior N(estimate so far,
  # sigma^2); a window adds to the estimate only when its keyframes travelled this many baselines
  estimate_disparity_offset: true
  # the offset at the start (px), applied in every mode: constant when not estimated, else the
  # first windows' prior centre (calib-check --write-config writes what it measured)
  disparity_offset_px: 0.0
  disparity_offset_prior_sigma_px: 2.0
  disparity_offset_min_travel_baselines: 4.0
  # Also estimate the right camera's exposure time offset against the left (ms, positive: right
  # after left), which moves the right image by the point's image motion over that time; prior
  # N(estimate so far, sigma^2)
  estimate_time_offset: false
  time_offset_prior_sigma_ms: 2.0
  # How the offset varies over the image: in every window that estimates it, this many bands of
  # rows (and of columns) read their own offsets with the poses shared, in the run report as
  # backend.disparity_offset_row_profile / _column_profile (0: none; the trajectory is the same
  # either way; calib-check measures 8 and 8 unless either is set)
  disparity_offset_profile_rows: 0
  disparity_offset_profile_columns: 0
  # A static disparity field on top of the offset: u_right + offset + rows y^2 - columns x^2, with
  # x and y a keypoint's offsets from the principal point over the half image width and height
  # (px; real KITTI rectifications read a saddle of about 0.6-1.1 and 0.7-1.4, docs/calibration.md).
  # The coefficients at the start, applied in every mode; with estimate_disparity_field (ba, with
  # the offset estimated) refined by the same windows, prior N(estimate so far, sigma^2): a static
  # field moves by about what the matching resolves per window (calib-check takes at least 1.0)
  estimate_disparity_field: true
  disparity_field_prior_sigma_px: 0.2
  disparity_field_rows_px: 0.0
  disparity_field_columns_px: 0.0
  # the third residual of a stereo observation: disparity (its own sigma, this ratio x the left
  # keypoint's) | right_column (the right image's column, as if measured independently)
  stereo_residual: disparity
  disparity_sigma_ratio: 1.0
  # huber | cauchy | none
  loss: huber
  # in sigma units (sqrt of the 95% chi-square, 3 dof)
  loss_scale: 2.7955
  # 3D alignment residual, whitened by the stereo covariance; used only for points within the
  # trusted depth (disparity >= fx / stereo.max_depth_baselines, and >= the value below)
  use_alignment_residual: false
  alignment_weight: 0.5
  alignment_min_disparity_px: 1.0
  chi2_threshold: 7.815       # stereo observations: outlier above (95%, 3 dof)
  chi2_threshold_mono: 5.991  # monocular observations (95%, 2 dof)
  outlier_rounds: 1
  refine_iterations_after_culling: 2
  num_threads: 1
  min_landmark_depth: 0.1
  max_landmark_depth: 1000.0
  # the offline refinement (odometry.refine / --refine)
  batch:
    max_iterations: 100
    loss: huber
    loss_scale: 2.7955
    use_alignment_residual: false
    alignment_weight: 0.5
    alignment_min_disparity_px: 1.0
    chi2_threshold: 7.815
    chi2_threshold_mono: 5.991
    outlier_rounds: 1
    refine_iterations_after_culling: 20
    num_threads: 1
    min_landmark_depth: 0.1
    max_landmark_depth: 200.0
    stereo_residual: disparity
    disparity_sigma_ratio: 1.0
    # refined in blocks of this many keyframes as they leave the window, so memory does not
    # grow with the drive; 0: one problem over the whole run at its end
    block_keyframes: 150
    # keyframes shared by consecutive blocks (fixed before a block, re-refined after it)
    block_overlap: 10
    # blocks with up to this many free keyframes use a dense reduced camera system (faster
    # there), larger ones a sparse one (SuiteSparse)
    dense_schur_max_keyframes: 300

# Loop closure in the offline refinement (run --refine --loops): keyframe pairs far apart in the
# drive whose refined positions lie within the drift bound are verified geometrically, accepted
# when a neighbouring pair agrees, and closed by an SE(3) pose graph over the keyframes.
loops:
  enable: false
  # candidates: at least this much path between the two keyframes
  min_path_m: 50.0
  # ... positions within min_radius_m + drift_percent % of that path, at most max_radius_m
  min_radius_m: 3.0
  drift_percent: 1.0
  max_radius_m: 30.0
  # ... optical axes within this angle (places revisited in the opposite direction: not proposed)
  max_view_angle_deg: 30.0
  # the nearest this many candidates of each keyframe are verified
  candidates_per_keyframe: 2
  # strongest features with depth kept per keyframe for verification
  max_features: 600
  # verification: descriptor ratio test (mutual matches), P3P RANSAC, robust pose refinement
  ratio: 0.8
  ransac_iterations: 300
  ransac_threshold_px: 2.0
  min_inliers: 100
  min_inlier_ratio: 0.3
  # ... and the relative pose within the drift bound of the odometry's: the radius above, and
  # max_rotation_drift_deg + rotation_drift_deg_per_100m per 100 m of path
  max_rotation_drift_deg: 2.0
  rotation_drift_deg_per_100m: 0.5
  # accepted only when a verified pair of a keyframe within this many keyframes agrees
  neighbour_keyframes: 3
  agreement_m: 0.3
  agreement_deg: 1.0
  # pose graph: odometry edges (sigma odometry_sigma_m + odometry_sigma_ratio * step length,
  # odometry_sigma_deg), loop edges (loop_sigma_m, loop_sigma_deg) under a Cauchy loss (whitened)
  odometry_sigma_m: 0.002
  odometry_sigma_ratio: 0.002
  odometry_sigma_deg: 0.01
  loop_sigma_m: 0.05
  loop_sigma_deg: 0.1
  loop_loss_scale: 2.0
  pose_graph_iterations: 100
  # then the batch refinement again from the graph's poses, with the loops' inlier matches as
  # landmarks of both keyframes (keeps every observation of the run in memory, and doubles the
  # refinement time: off)
  refine: false
  # free keyframes per block of that pass (0: one problem over the whole run)
  refine_block_keyframes: 150

# `stereovo synth --config FILE` reads synth.* keys instead; `run` rejects them, so they are not
# listed above. The one about the image files, with its default:
# synth:
#   # zlib level of the PNGs: 0 stored (no filtering, no compression) | 1 fastest (about
#   # 263 KB per 1241x376 frame) ... 9; 4-9 give about 227 KB at 2-5 times the time of 1
#   png_compression: 1
