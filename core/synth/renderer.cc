#include "core/synth/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "core/synth/materials.h"
#include "core/synth/procedural_texture.h"
#include "core/synth/view_bins.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

constexpr double kTMin = 0.05;
constexpr double kTMax = 2000.0;

// Texture seed of the world's procedural materials.
uint32_t TextureSeed(const SyntheticWorld& world) {
  return static_cast<uint32_t>(HashU64(world.seed(), 0x74657874ULL));
}

void RenderRows(const SyntheticWorld& world, const StereoCamera& cam, const Pose& T_w_cam,
                const std::vector<ScenePrimitive>& dynamic, const SceneViewBins& bins, int thread,
                int threads, cv::Mat* out) {
  const SyntheticScene& scene = world.scene();
  const Eigen::Matrix3d R = T_w_cam.linear();
  const Eigen::Vector3d col_x = R.col(0) / cam.fx;
  const double inv_focal = 1.0 / cam.fx;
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
    // Ray of pixel (u, v): R * ((u - cx) / fx, (v - cy) / fy, 1); its parameter is the depth.
    const Eigen::Vector3d row_base =
        R * Eigen::Vector3d(-cam.cx / cam.fx, (v - cam.cy) / cam.fy, 1.0);
    float* dst = out->ptr<float>(v);
    for (int u0 = 0; u0 < out->cols; u0 += kRun) {
      const int n = std::min(kRun, out->cols - u0);
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d d = row_base + (u0 + k) * col_x;
        lens[k] = d.norm();
        seen[k] = bins.Trace(u0 + k, v, d, &hits[k]);
      }
      for (int k = 0; k < n; ++k) {
        if (!seen[k]) continue;
        const Eigen::Vector3d d = row_base + (u0 + k) * col_x;
        const double distance = hits[k].t * lens[k];
        const double cosine = std::max(std::abs(hits[k].normal.dot(d)) / lens[k], 0.05);
        footprints[k] = distance * inv_focal / std::sqrt(cosine);
      }
      for (int k = 0; k < n; ++k) {
        if (!seen[k]) {
          const Eigen::Vector3d d = row_base + (u0 + k) * col_x;
          dst[u0 + k] = BackgroundRadiance(d / lens[k], inv_focal, seed);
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

}  // namespace

void SyntheticImageOptions::Validate() const {
  if (!(noise_sigma >= 0.0 && noise_sigma <= 100.0)) {
    ThrowConfigError("synth.noise_sigma",
                     "must be within [0, 100] grey levels, got " + std::to_string(noise_sigma));
  }
  if (!(exposure_jitter >= 0.0 && exposure_jitter < 1.0)) {
    ThrowConfigError("synth.exposure_jitter",
                     "must be within [0, 1), got " + std::to_string(exposure_jitter));
  }
  if (!(gain_mismatch > -1.0 && gain_mismatch < 1.0)) {
    ThrowConfigError("synth.gain_mismatch",
                     "must be within (-1, 1), got " + std::to_string(gain_mismatch));
  }
  if (motion_blur_samples < 1 || motion_blur_samples > 64) {
    ThrowConfigError("synth.motion_blur_samples",
                     "must be within [1, 64], got " + std::to_string(motion_blur_samples));
  }
  if (!(brightness > 0.0 && brightness <= 1000.0)) {
    ThrowConfigError("synth.brightness",
                     "must be within (0, 1000], got " + std::to_string(brightness));
  }
  if (threads < 1 || threads > 256) {
    ThrowConfigError("synth.threads", "must be within [1, 256], got " + std::to_string(threads));
  }
}

cv::Mat RenderRadiance(const SyntheticWorld& world, const StereoCamera& camera, const Pose& T_w_cam,
                       int frame_index, int threads) {
  camera.Validate("synthetic camera");
  if (camera.width <= 0 || camera.height <= 0) {
    ThrowInputError("synthetic camera", 0, "the image size must be positive");
  }
  cv::Mat out(camera.height, camera.width, CV_32FC1);
  const std::vector<ScenePrimitive> dynamic = world.DynamicPrimitives(frame_index);
  const SceneViewBins bins(world.scene(), camera, T_w_cam, dynamic.data(),
                           static_cast<int>(dynamic.size()), kTMin, kTMax);
  threads = std::max(1, threads);
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) {
    pool.emplace_back(RenderRows, std::cref(world), std::cref(camera), std::cref(T_w_cam),
                      std::cref(dynamic), std::cref(bins), k, threads, &out);
  }
  RenderRows(world, camera, T_w_cam, dynamic, bins, 0, threads, &out);
  for (std::thread& t : pool) t.join();
  return out;
}

StereoImages RenderStereoPair(const SyntheticWorld& world, const StereoCamera& camera,
                              const Pose& T_w_c, int frame_index,
                              const SyntheticImageOptions& options, const Pose* T_w_c_previous) {
  options.Validate();
  Pose right_offset = Pose::Identity();
  right_offset.translation() = Eigen::Vector3d(camera.baseline, 0.0, 0.0);
  cv::Mat radiance[2];
  const int samples = (options.motion_blur && T_w_c_previous) ? options.motion_blur_samples : 1;
  for (int k = 0; k < samples; ++k) {
    const Pose T = samples == 1
                       ? T_w_c
                       : InterpolatePose(*T_w_c_previous, T_w_c, 1.0 - 0.5 * (k + 0.5) / samples);
    for (int cam = 0; cam < 2; ++cam) {
      const cv::Mat r = RenderRadiance(world, camera, cam == 0 ? T : T * right_offset, frame_index,
                                       options.threads);
      if (k == 0) {
        radiance[cam] = r;
      } else {
        radiance[cam] += r;
      }
    }
  }
  const uint64_t seed = HashU64(world.seed(), 0x6e6f697365ULL);
  const double drift =
      options.exposure_jitter * ValueNoise1(frame_index / 20.0, static_cast<uint32_t>(seed));
  StereoImages images;
  auto finish = [&](int cam) {
    const double mismatch = (cam == 0 ? -0.5 : 0.5) * options.gain_mismatch;
    const double gain = options.brightness * (1.0 + drift) * (1.0 + mismatch) / samples;
    const uint64_t noise_seed = HashU64(HashU64(seed, static_cast<uint64_t>(frame_index)), cam);
    (cam == 0 ? images.left : images.right) =
        FinishImage(radiance[cam], gain, options.noise_sigma, noise_seed);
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

double RenderDepth(const SyntheticWorld& world, const StereoCamera& camera, const Pose& T_w_c,
                   double u, double v, int frame_index) {
  const std::vector<ScenePrimitive> dynamic = world.DynamicPrimitives(frame_index);
  const Eigen::Vector3d d = T_w_c.linear() * Eigen::Vector3d((u - camera.cx) / camera.fx,
                                                             (v - camera.cy) / camera.fy, 1.0);
  SurfaceHit hit;
  if (!world.scene().Trace(T_w_c.translation(), d, kTMin, kTMax, dynamic.data(),
                           static_cast<int>(dynamic.size()), &hit)) {
    return std::numeric_limits<double>::infinity();
  }
  return hit.t;
}

}  // namespace stereovo
