%YAML:1.0
# `stereovo synth --config FILE`: every accepted key with its default; a key that is absent keeps
# its default, an unknown key is an error, and so is a key of the other format, scene or path
# set away from its default. --format and --distortion are flags only.

synth:
  # kitti format: street (buildings, trees, parked cars) | highway (open country, fast traffic)
  scene: street
  # frames to render; -1: 300, or the whole file of synth.trajectory
  frames: -1
  # sequence folder name; empty: 00 for kitti, synthetic_euroc for euroc
  name: ""
  # KITTI pose file to replay; empty: the built-in drive (kitti) or flight (euroc)
  trajectory: ""
  # with synth.trajectory: replay the drive flat (height, pitch and roll 0), so that a place the
  # ground truth revisits at another height is one place (kitti-gt/09); the ground truth is the flat drive
  flatten_height: false
  # zlib level of the PNGs, 0..9: 0 stores them, 1 is the fastest
  png_compression: 1
  # seed of the world, the drive, the noise and everything else drawn at random
  seed: 1

  # kitti camera (written to calib.txt): image size in pixels
  width: 1241
  # a width or height other than the default moves the default principal point to the centre
  height: 376
  # focal length, px
  fx: 718.856
  # px; defaults to synth.fx
  fy: 718.856
  # principal point, px
  cx: 607.1928
  # px
  cy: 185.2157
  # m
  baseline: 0.54

  # kitti: the rendered right camera's principal point minus calib.txt's, px (|x| <= 50)
  right_cx_offset: 0
  # px (|x| <= 50): rows of the right image shifted
  right_cy_offset: 0
  # deg (|x| <= 5), pitch of the right camera: rows shift
  right_rotation_x_deg: 0
  # deg (|x| <= 5), yaw: disparities shift
  right_rotation_y_deg: 0
  # deg (|x| <= 5), roll: rows shift across the image
  right_rotation_z_deg: 0
  # rendered baseline minus calib.txt's, m (within half the baseline): a pure scale error
  baseline_error_m: 0
  # ms (|x| <= 50), both formats: the right image taken this long after the left one
  right_time_offset_ms: 0
  # kitti: the right image's columns bent by a static saddle, right pixel (u, v) seeing column
  # u + rows y^2 - columns x^2 (x, y from the principal point over the half image), px (|x| <= 50)
  right_field_rows_px: 0
  right_field_columns_px: 0

  # Gaussian pixel noise, grey levels
  noise_sigma: 1.5
  # amplitude of the smooth per-frame gain drift
  exposure_jitter: 0.03
  # right / left gain difference
  gain_mismatch: 0.02
  # average sub-frame renders along the motion
  motion_blur: false
  # sub-frame renders of the motion blur
  motion_blur_samples: 3
  # grey level of a white surface in full sun
  brightness: 215
  # render threads over image rows (the same images for any number)
  threads: 2
  # kitti: rays per pixel across the row (1: edges land on whole pixels)
  antialias_samples: 1

  # the street (kitti, and euroc with synth.trajectory): camera height above the road, m
  camera_height: 1.65
  # street: cars driving on the road
  moving_objects: 2
  # street: the road continues this far beyond the path's ends, m
  road_extension: 120
  # street: nothing static closer than this to the path, m
  object_clearance: 4
  # street: share of the roadside lots with a building
  building_probability: 0.6
  # street: probability of a car in each 6 m parking slot
  parked_car_probability: 0.3
  # street: the roadside (buildings, walls, trees, lamps, parked cars, their textures and the
  # ground's) repeats every this many metres of road, so that places that far apart look alike;
  # 0: off, else >= 20
  repeat_roadside_m: 0
  # cell of the ray tracer's grid, m
  cell_size: 8
  # street: ground and grid extend this far beyond the content, m
  margin: 150

  # highway: lanes per direction, 2..5
  lanes: 3
  # highway: vehicles per km and direction
  traffic_per_km: 5
  # highway: m
  lane_width: 3.75
  # highway: sharper curves of the path are drawn as ramps, m
  ramp_radius: 250

  # the built-in kitti drive: speed on the straights, m/s, from
  min_speed: 5
  # to, m/s
  max_speed: 15
  # speed through the turns, m/s
  turn_speed: 6
  # radius of the turns, m, from
  min_turn_radius: 10
  # to, m
  max_turn_radius: 20
  # length of the straights, m, from
  min_straight: 50
  # to, m
  max_straight: 200
  # largest grade of the road
  slope: 0.03

  # the built-in euroc flight: mean speed, m/s (varies by +-25 %)
  flight_speed: 0.8
  # mean height above the ground, m (varies by +-0.2 m)
  flight_height: 1.4
  # the courtyard, along x, m
  courtyard_width: 14
  # along z, m
  courtyard_depth: 10
