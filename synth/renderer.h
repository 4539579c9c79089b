#pragma once

#include <opencv2/core.hpp>

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "synth/pixel_rays.h"
#include "synth/radtan_camera.h"
#include "synth/right_camera_error.h"
#include "synth/world.h"

namespace stereovo {

// Sensor effects applied to the rendered radiance. Noise and exposure are drawn from hashes of
// (world seed, frame index, camera, pixel), so a frame renders the same whatever the order of
// frames or the number of threads.
struct SyntheticImageOptions {
  double noise_sigma = 1.5;       // Gaussian pixel noise, grey levels
  double exposure_jitter = 0.03;  // smooth per-frame gain drift amplitude
  double gain_mismatch = 0.02;    // right / left gain difference
  bool motion_blur = false;       // average sub-frame renders along the motion
  int motion_blur_samples = 3;    // sub-frame renders averaged for the motion blur
  double brightness = 215.0;      // grey level of a white surface in full sun
  int threads = 2;                // render threads over image rows
  // Rays per pixel across the row, averaged: 1 casts one ray through each pixel centre, so
  // primitive edges land on whole pixels and an edge moves in whole pixels when the camera moves
  // by a fraction of one (disparities of edge features lock to integers); n > 1 samples n evenly
  // spaced columns within the pixel (n times the render time). Pinhole pairs only.
  int antialias_samples = 1;
  // Throws OptionError naming the bad field (synth/synthetic_config.h names its key).
  void Validate() const;
};

struct StereoImages {
  cv::Mat left;   // CV_8UC1
  cv::Mat right;  // CV_8UC1
};

// The tabulated rays of a pair whose right camera has a disparity field
// (RightCameraError::HasField()): the left camera's pinhole rays and the right camera's
// (RenderedIntrinsics) bent by the field. Made once for a sequence, they spare RenderStereoPair
// making them for every frame.
struct FieldPairRays {
  FieldPairRays(const StereoCamera& camera, const RightCameraError& right_error);
  PixelRays left, right;
};

// Renders the pair seen by `camera` with the left camera at T_w_c at the time of
// `frame_index`. With motion blur on and `T_w_c_previous` given, the exposure spans the second
// half of the interval from the previous pose. The right camera is rendered with `right_error`
// applied to it (exact by default). With right_error.time_offset_ms set, the right image is
// taken that much later: from T_w_c_at_right_image (the left camera's pose then,
// RightCameraError::LeftPoseAtRightImage; required) composed with RenderedLeftToRight, with the
// moving objects as they are then (the world's frame_interval() apart), and blurred by the same
// motion as the left image. The noise and exposure stay those of frame `frame_index`. With a
// field in right_error, both cameras are rendered through tabulated rays (`field_rays`, made
// here when null), which antialiasing does not support (options.antialias_samples must be 1).
StereoImages RenderStereoPair(const SyntheticWorld& world, const StereoCamera& camera,
                              const Pose& T_w_c, int frame_index,
                              const SyntheticImageOptions& options = {},
                              const Pose* T_w_c_previous = nullptr,
                              const RightCameraError& right_error = {},
                              const Pose* T_w_c_at_right_image = nullptr,
                              const FieldPairRays* field_rays = nullptr);

// Renders the raw pair of a rig of two distorted cameras: cam0 at T_w_cam0, cam1 at
// T_w_cam0 * T_cam0_cam1, each pixel seeing along its ray (PixelRays). The sensor effects are
// those of RenderStereoPair (left = cam0), motion blur interpolating cam0's pose. A non-zero
// `cam1_time_offset_ms` takes cam1's image that much later, with cam0 then at
// T_w_cam0_at_cam1_image (required), as RenderStereoPair does with its time offset.
StereoImages RenderRigPair(const SyntheticWorld& world, const PixelRays& cam0,
                           const PixelRays& cam1, const Pose& T_cam0_cam1, const Pose& T_w_cam0,
                           int frame_index, const SyntheticImageOptions& options = {},
                           const Pose* T_w_cam0_previous = nullptr,
                           double cam1_time_offset_ms = 0.0,
                           const Pose* T_w_cam0_at_cam1_image = nullptr);

// Noise-free radiance (CV_32FC1, 1 = white surface in full sun) of one pinhole camera at T_w_cam,
// the moving objects at the time of frame `frame` (fractional: between two frames' times).
cv::Mat RenderRadiance(const SyntheticWorld& world, const StereoCamera& camera, const Pose& T_w_cam,
                       double frame, int threads);
// The same for a camera whose pixels see along `rays`.
cv::Mat RenderRadiance(const SyntheticWorld& world, const PixelRays& rays, const Pose& T_w_cam,
                       double frame, int threads);

// Exact depth (z in the left camera frame) of the surface seen through left pixel (u, v);
// +infinity for the background.
double RenderDepth(const SyntheticWorld& world, const StereoCamera& camera, const Pose& T_w_c,
                   double u, double v, int frame_index);
// The same for a distorted camera: depth along the ray camera.Undistort(u, v) (NaN where the
// distortion cannot be inverted).
double RenderDepth(const SyntheticWorld& world, const RadtanCamera& camera, const Pose& T_w_c,
                   double u, double v, int frame_index);

}  // namespace stereovo
