#include "synth/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/util/error.h"
#include "synth/materials.h"
#include "synth/pixel_rays.h"
#include "synth/procedural_texture.h"
#include "synth/view_bins.h"

namespace stereovo {

namespace {

constexpr double kTMin = 0.05;
constexpr double kTMax = 2000.0;

// Texture seed of the world's procedural materials.
uint32_t TextureSeed(const SyntheticWorld& world) {
  return static_cast<uint32_t>(HashU64(world.seed(), 0x74657874ULL));
}

// The rays of a pinhole camera at T_w_cam, row by row: pixel (u, v) sees along
// R * ((u - cx) / fx, (v - cy) / fy, 1), whose parameter is the depth, computed as the KITTI-layout
// renders always have (their images stay bit-identical).
class PinholeRowRays {
 public:
  PinholeRowRays(const StereoCamera& cam, const Pose& T_w_cam)
      : cam_(cam), R_(T_w_cam.linear()), col_x_(R_.col(0) / cam.fx), inv_focal_(1.0 / cam.fx) {}
  void SetRow(int v) {
    v_ = v;
    row_base_ = R_ * Eigen::Vector3d(-cam_.cx / cam_.fx, (v - cam_.cy) / cam_.fy, 1.0);
  }
  Eigen::Vector3d Direction(int u) const { return row_base_ + u * col_x_; }
  int BinU(int u) const { return u; }
  int BinV(int) const { return v_; }
  double AngularFootprint(int) const { return inv_focal_; }

 private:
  const StereoCamera& cam_;
  Eigen::Matrix3d R_;
  Eigen::Vector3d col_x_;
  double inv_focal_;
  Eigen::Vector3d row_base_ = Eigen::Vector3d::Zero();
  int v_ = 0;
};

// The tabulated rays of a (distorted) camera at T_w_cam: R * (x, y, 1), parameter the depth.
class TableRowRays {
 public:
  TableRowRays(const PixelRays& rays, const Pose& T_w_cam) : rays_(rays), R_(T_w_cam.linear()) {}
  void SetRow(int v) { row_ = &rays_.at(0, v); }
  Eigen::Vector3d Direction(int u) const { return R_ * Eigen::Vector3d(row_[u].x, row_[u].y, 1.0); }
  int BinU(int u) const { return row_[u].bin_u; }
  int BinV(int u) const { return row_[u].bin_v; }
  double AngularFootprint(int u) const { return row_[u].footprint; }

 private:
  const PixelRays& rays_;
  Eigen::Matrix3d R_;
  const PixelRays::Ray* row_ = nullptr;
};

// Rows v with (v / 8) % threads == thread of the radiance image; `rays` (a copy per thread) give
// each pixel's ray direction, its pixel in `bins` and its angular footprint.
template <typename RowRays>
void RenderRows(const SyntheticWorld& world, RowRays rays,
                const std::vector<ScenePrimitive>& dynamic, const SceneViewBins& bins, int thread,
                int threads, cv::Mat* out) {
  const SyntheticScene& scene = world.scene();
  const uint32_t seed = TextureSeed(world);
  constexpr int kChunk = 8;
  // A row is done in runs of pixels: all rays traced, then the footprints (independent
  // divisions and square roots that overlap in the pipeline), then the shading.
  constexpr int kRun = 64;
  SurfaceHit hits[kRun];
  bool seen[kRun];
  double lens[kRun], footprints[kRun];
  for (int v = 0; v < out->rows; ++v) {
    if ((v / kChunk) % threads != thread) continue;
    rays.SetRow(v);
    float* dst = out->ptr<float>(v);
    for (int u0 = 0; u0 < out->cols; u0 += kRun) {
      const int n = std::min(kRun, out->cols - u0);
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d d = rays.Direction(u0 + k);
        lens[k] = d.norm();
        seen[k] = bins.Trace(rays.BinU(u0 + k), rays.BinV(u0 + k), d, &hits[k]);
      }
      for (int k = 0; k < n; ++k) {
        if (!seen[k]) continue;
        const Eigen::Vector3d d = rays.Direction(u0 + k);
        const double distance = hits[k].t * lens[k];
        const double cosine = std::max(std::abs(hits[k].normal.dot(d)) / lens[k], 0.05);
        footprints[k] = distance * rays.AngularFootprint(u0 + k) / std::sqrt(cosine);
      }
      for (int k = 0; k < n; ++k) {
        if (!seen[k]) {
          const Eigen::Vector3d d = rays.Direction(u0 + k);
          dst[u0 + k] = BackgroundRadiance(d / lens[k], rays.AngularFootprint(u0 + k), seed);
          continue;
        }
        const SurfaceHit& hit = hits[k];
        const ScenePrimitive* prim = nullptr;
        if (hit.primitive >= 0) {
          prim = hit.dynamic ? &dynamic[hit.primitive] : &scene.primitives()[hit.primitive];
        }
        dst[u0 + k] = SurfaceAlbedo(scene, prim, hit, footprints[k], seed) * SunShading(hit.normal);
      }
    }
  }
}

// Renders the radiance image `out` through `rays` with `threads` threads, the moving objects at
// the time of frame `frame`.
template <typename RowRays>
void RenderImage(const SyntheticWorld& world, const RowRays& rays, const StereoCamera& bin_camera,
                 const Pose& T_w_cam, double frame, int threads, cv::Mat* out) {
  const std::vector<ScenePrimitive> dynamic = world.DynamicPrimitives(frame);
  const SceneViewBins bins(world.scene(), bin_camera, T_w_cam, dynamic.data(),
                           static_cast<int>(dynamic.size()), kTMin, kTMax);
  threads = std::max(1, threads);
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) {
    pool.emplace_back(RenderRows<RowRays>, std::cref(world), rays, std::cref(dynamic),
                      std::cref(bins), k, threads, out);
  }
  RenderRows(world, rays, dynamic, bins, 0, threads, out);
  for (std::thread& t : pool) t.join();
}

// std::clamp(std::lround(value), 0, 255) without the libm call: for 0 < value the sum in double
// is exact and truncation rounds half away from zero like lround.
inline uint8_t RoundToByte(float value) {
  if (!(value > 0.0f)) return 0;
  if (value >= 255.0f) return 255;
  return static_cast<uint8_t>(static_cast<int>(static_cast<double>(value) + 0.5));
}

// Approximately Gaussian, zero mean, unit variance, from one 64-bit hash (sum of four 16-bit
// uniforms, Irwin-Hall).
inline float HashGaussian(uint64_t h) {
  const float s =
      static_cast<float>((h & 0xffff) + ((h >> 16) & 0xffff) + ((h >> 32) & 0xffff) + (h >> 48)) *
      (1.0f / 65535.0f);
  return (s - 2.0f) * 1.7320508f;  // variance of the sum is 4 / 12
}

cv::Mat FinishImage(const cv::Mat& radiance, double gain, double sigma, uint64_t noise_seed) {
  cv::Mat out(radiance.size(), CV_8UC1);
  for (int v = 0; v < radiance.rows; ++v) {
    const float* src = radiance.ptr<float>(v);
    uint8_t* dst = out.ptr<uint8_t>(v);
    const uint64_t row_seed = HashU64(noise_seed, static_cast<uint64_t>(v));
    for (int u = 0; u < radiance.cols; ++u) {
      float value = static_cast<float>(gain) * src[u];
      if (sigma > 0.0) value += static_cast<float>(sigma) * HashGaussian(HashU64(row_seed, u));
      dst[u] = RoundToByte(value);
    }
  }
  return out;
}

// The pair of frame `frame_index` of a rig at pose T (T_previous: the frame before, for motion
// blur; T_right: the rig's pose when the right image is taken, when not T) from radiance(cam,
// T_rig), the noise-free radiance of camera `cam` (0: left, 1: right) with the rig at T_rig: the
// blur's sub-frame renders, then exposure drift, gain mismatch and noise. The right camera's
// sub-frame poses are the left's moved with it from T to T_right (the same motion, later).
template <typename Radiance>
StereoImages RenderPair(uint64_t world_seed, const Pose& T, const Pose* T_previous,
                        const Pose* T_right, int frame_index, const SyntheticImageOptions& options,
                        const Radiance& radiance) {
  cv::Mat sum[2];
  const int samples = (options.motion_blur && T_previous) ? options.motion_blur_samples : 1;
  for (int k = 0; k < samples; ++k) {
    const Pose T_k =
        samples == 1 ? T : InterpolatePose(*T_previous, T, 1.0 - 0.5 * (k + 0.5) / samples);
    for (int cam = 0; cam < 2; ++cam) {
      Pose T_rig = T_k;
      if (cam == 1 && T_right) T_rig = samples == 1 ? *T_right : *T_right * (T.inverse() * T_k);
      const cv::Mat r = radiance(cam, T_rig);
      if (k == 0) {
        sum[cam] = r;
      } else {
        sum[cam] += r;
      }
    }
  }
  const uint64_t seed = HashU64(world_seed, 0x6e6f697365ULL);
  const double drift =
      options.exposure_jitter * ValueNoise1(frame_index / 20.0, static_cast<uint32_t>(seed));
  StereoImages images;
  auto finish = [&](int cam) {
    const double mismatch = (cam == 0 ? -0.5 : 0.5) * options.gain_mismatch;
    const double gain = options.brightness * (1.0 + drift) * (1.0 + mismatch) / samples;
    const uint64_t noise_seed = HashU64(HashU64(seed, static_cast<uint64_t>(frame_index)), cam);
    (cam == 0 ? images.left : images.right) =
        FinishImage(sum[cam], gain, options.noise_sigma, noise_seed);
  };
  // The noise is a hash of the pixel, so finishing both images at once gives the same bytes.
  if (options.threads > 1) {
    std::thread left(finish, 0);
    try {
      finish(1);
    } catch (...) {
      left.join();
      throw;
    }
    left.join();
  } else {
    finish(0);
    finish(1);
  }
  return images;
}

double TraceDepth(const SyntheticWorld& world, const Pose& T_w_c, const Eigen::Vector3d& ray,
                  int frame_index) {
  const std::vector<ScenePrimitive> dynamic = world.DynamicPrimitives(frame_index);
  SurfaceHit hit;
  if (!world.scene().Trace(T_w_c.translation(), T_w_c.linear() * ray, kTMin, kTMax, dynamic.data(),
                           static_cast<int>(dynamic.size()), &hit)) {
    return std::numeric_limits<double>::infinity();
  }
  return hit.t;
}

}  // namespace

void SyntheticImageOptions::Validate() const {
  if (!(noise_sigma >= 0.0 && noise_sigma <= 100.0)) {
    ThrowOptionError(&noise_sigma,
                     "must be within [0, 100] grey levels, got " + std::to_string(noise_sigma));
  }
  if (!(exposure_jitter >= 0.0 && exposure_jitter < 1.0)) {
    ThrowOptionError(&exposure_jitter,
                     "must be within [0, 1), got " + std::to_string(exposure_jitter));
  }
  if (!(gain_mismatch > -1.0 && gain_mismatch < 1.0)) {
    ThrowOptionError(&gain_mismatch,
                     "must be within (-1, 1), got " + std::to_string(gain_mismatch));
  }
  if (motion_blur_samples < 1 || motion_blur_samples > 64) {
    ThrowOptionError(&motion_blur_samples,
                     "must be within [1, 64], got " + std::to_string(motion_blur_samples));
  }
  if (!(brightness > 0.0 && brightness <= 1000.0)) {
    ThrowOptionError(&brightness, "must be within (0, 1000], got " + std::to_string(brightness));
  }
  if (threads < 1 || threads > 256) {
    ThrowOptionError(&threads, "must be within [1, 256], got " + std::to_string(threads));
  }
  if (antialias_samples < 1 || antialias_samples > 8) {
    ThrowOptionError(&antialias_samples,
                     "must be within [1, 8], got " + std::to_string(antialias_samples));
  }
}

cv::Mat RenderRadiance(const SyntheticWorld& world, const StereoCamera& camera, const Pose& T_w_cam,
                       double frame, int threads) {
  camera.Validate("synthetic camera");
  if (camera.width <= 0 || camera.height <= 0) {
    ThrowInputError("synthetic camera", 0, "the image size must be positive");
  }
  cv::Mat out(camera.height, camera.width, CV_32FC1);
  RenderImage(world, PinholeRowRays(camera, T_w_cam), camera, T_w_cam, frame, threads, &out);
  return out;
}

cv::Mat RenderRadiance(const SyntheticWorld& world, const PixelRays& rays, const Pose& T_w_cam,
                       double frame, int threads) {
  cv::Mat out(rays.camera().height, rays.camera().width, CV_32FC1);
  RenderImage(world, TableRowRays(rays, T_w_cam), rays.bin_camera(), T_w_cam, frame, threads, &out);
  return out;
}

namespace {

// The radiance through `camera` with n rays per pixel across the row: rendered n times as wide
// (pixel u's samples at u + (k - (n - 1) / 2) / n), then each n columns averaged.
cv::Mat RenderRadianceAcross(const SyntheticWorld& world, const StereoCamera& camera,
                             const Pose& T_w_cam, double frame, int threads, int n) {
  if (n == 1) return RenderRadiance(world, camera, T_w_cam, frame, threads);
  StereoCamera wide = camera;
  wide.fx = n * camera.fx;
  wide.cx = n * camera.cx + 0.5 * (n - 1);
  wide.width = n * camera.width;
  const cv::Mat hi = RenderRadiance(world, wide, T_w_cam, frame, threads);
  cv::Mat out(camera.height, camera.width, CV_32FC1);
  const float scale = 1.0f / static_cast<float>(n);
  for (int v = 0; v < camera.height; ++v) {
    const float* src = hi.ptr<float>(v);
    float* dst = out.ptr<float>(v);
    for (int u = 0; u < camera.width; ++u) {
      float sum = 0.0f;
      for (int k = 0; k < n; ++k) sum += src[n * u + k];
      dst[u] = sum * scale;
    }
  }
  return out;
}

// The pose of the rig when the right image is taken `offset_ms` after the left (nullptr: when
// the left one is, offset 0), and that time in frames for the moving objects.
const Pose* RigAtRightImage(const SyntheticWorld& world, double offset_ms, int frame_index,
                            const Pose* T_w_left_at_right_image, double* right_frame) {
  *right_frame = frame_index;
  if (offset_ms == 0.0) return nullptr;
  if (!std::isfinite(offset_ms)) {
    throw InputError("synth.right_time_offset_ms: must be finite, got " +
                     std::to_string(offset_ms));
  }
  if (!T_w_left_at_right_image) {
    throw InputError(
        "synth.right_time_offset_ms: the renderer needs the left camera's pose at the right "
        "image's time");
  }
  *right_frame = frame_index + 1e-3 * offset_ms / world.frame_interval();
  return T_w_left_at_right_image;
}

}  // namespace

FieldPairRays::FieldPairRays(const StereoCamera& camera, const RightCameraError& right_error)
    : left(PixelRays::Pinhole(camera)),
      right(PixelRays::Pinhole(right_error.RenderedIntrinsics(camera)), right_error.field_rows_px,
            right_error.field_columns_px) {}

StereoImages RenderStereoPair(const SyntheticWorld& world, const StereoCamera& camera,
                              const Pose& T_w_c, int frame_index,
                              const SyntheticImageOptions& options, const Pose* T_w_c_previous,
                              const RightCameraError& right_error, const Pose* T_w_c_at_right_image,
                              const FieldPairRays* field_rays) {
  options.Validate();
  right_error.Validate(camera);
  const StereoCamera right_camera = right_error.RenderedIntrinsics(camera);
  const Pose right_offset = right_error.RenderedLeftToRight(camera);
  double right_frame = 0.0;
  const Pose* T_right = RigAtRightImage(world, right_error.time_offset_ms, frame_index,
                                        T_w_c_at_right_image, &right_frame);
  const int n = options.antialias_samples;
  if (right_error.HasField()) {
    if (n != 1) {
      ThrowOptionError(&options.antialias_samples,
                       "must be 1 with a right camera field (synth.right_field_rows_px, "
                       "_columns_px), got " +
                           std::to_string(n));
    }
    std::unique_ptr<FieldPairRays> made;
    if (!field_rays) {
      made = std::make_unique<FieldPairRays>(camera, right_error);
      field_rays = made.get();
    }
    const FieldPairRays& rays = *field_rays;
    return RenderPair(world.seed(), T_w_c, T_w_c_previous, T_right, frame_index, options,
                      [&](int cam, const Pose& T) {
                        return cam == 0 ? RenderRadiance(world, rays.left, T, frame_index,
                                                         options.threads)
                                        : RenderRadiance(world, rays.right, T * right_offset,
                                                         right_frame, options.threads);
                      });
  }
  return RenderPair(world.seed(), T_w_c, T_w_c_previous, T_right, frame_index, options,
                    [&](int cam, const Pose& T) {
                      return cam == 0 ? RenderRadianceAcross(world, camera, T, frame_index,
                                                             options.threads, n)
                                      : RenderRadianceAcross(world, right_camera, T * right_offset,
                                                             right_frame, options.threads, n);
                    });
}

StereoImages RenderRigPair(const SyntheticWorld& world, const PixelRays& cam0,
                           const PixelRays& cam1, const Pose& T_cam0_cam1, const Pose& T_w_cam0,
                           int frame_index, const SyntheticImageOptions& options,
                           const Pose* T_w_cam0_previous, double cam1_time_offset_ms,
                           const Pose* T_w_cam0_at_cam1_image) {
  options.Validate();
  double cam1_frame = 0.0;
  const Pose* T_cam1_rig =
      RigAtRightImage(world, cam1_time_offset_ms, frame_index, T_w_cam0_at_cam1_image, &cam1_frame);
  return RenderPair(world.seed(), T_w_cam0, T_w_cam0_previous, T_cam1_rig, frame_index, options,
                    [&](int cam, const Pose& T) {
                      return cam == 0 ? RenderRadiance(world, cam0, T, frame_index, options.threads)
                                      : RenderRadiance(world, cam1, T * T_cam0_cam1, cam1_frame,
                                                       options.threads);
                    });
}

double RenderDepth(const SyntheticWorld& world, const StereoCamera& camera, const Pose& T_w_c,
                   double u, double v, int frame_index) {
  return TraceDepth(world, T_w_c,
                    Eigen::Vector3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0),
                    frame_index);
}

double RenderDepth(const SyntheticWorld& world, const RadtanCamera& camera, const Pose& T_w_c,
                   double u, double v, int frame_index) {
  Eigen::Vector2d xy;
  if (!camera.Undistort(u, v, &xy)) return std::numeric_limits<double>::quiet_NaN();
  return TraceDepth(world, T_w_c, Eigen::Vector3d(xy.x(), xy.y(), 1.0), frame_index);
}

}  // namespace stereovo
