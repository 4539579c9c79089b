#include "synth/flight_trajectory.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "core/util/error.h"
#include "synth/procedural_texture.h"

namespace stereovo {

namespace {

double Uniform(std::mt19937_64* rng, double a, double b) {
  return a + (b - a) * static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);
}

// Points of the loop; spacing at most 2 cm for yards up to 100 m.
constexpr int kLoopPoints = 16384;

}  // namespace

void FlightTrajectoryOptions::Validate() const {
  if (!(speed > 0.0 && speed <= 10.0)) {
    ThrowOptionError(&speed, "must be within (0, 10] m/s, got " + std::to_string(speed));
  }
  if (!(height >= 0.5 && height <= 3.0)) {
    ThrowOptionError(&height, "must be within [0.5, 3] m, got " + std::to_string(height));
  }
  if (!(frame_interval > 0.0 && frame_interval < 10.0)) {
    ThrowOptionError(&frame_interval, "the frame interval must be within (0, 10) s");
  }
}

std::vector<Eigen::Vector2d> FlightLoop(uint64_t seed, const CourtyardOptions& yard) {
  yard.Validate();
  std::mt19937_64 rng(HashU64(seed, 0x666c6967ULL));
  // An ellipse of about half the yard, its radius modulated by a few low harmonics.
  const double a = 0.26 * yard.width, b = 0.26 * yard.depth;
  double amplitude[3], phase[3];
  for (int k = 0; k < 3; ++k) {
    amplitude[k] = Uniform(&rng, -0.06, 0.06);
    phase[k] = Uniform(&rng, 0.0, 2.0 * M_PI);
  }
  std::vector<Eigen::Vector2d> loop(kLoopPoints + 1);
  for (int i = 0; i < kLoopPoints; ++i) {
    const double theta = 2.0 * M_PI * i / kLoopPoints;
    double scale = 1.0;
    for (int k = 0; k < 3; ++k) scale += amplitude[k] * std::cos((k + 2) * theta + phase[k]);
    loop[i] = {scale * a * std::cos(theta), scale * b * std::sin(theta)};
  }
  loop[kLoopPoints] = loop[0];
  return loop;
}

std::vector<Pose> GenerateFlightTrajectory(int frames, uint64_t seed, const CourtyardOptions& yard,
                                           const FlightTrajectoryOptions& options) {
  options.Validate();
  if (frames < 1) {
    throw InputError("GenerateFlightTrajectory: frames must be at least 1, got " +
                     std::to_string(frames));
  }
  const std::vector<Eigen::Vector2d> loop = FlightLoop(seed, yard);
  std::vector<double> arc(loop.size(), 0.0);
  for (size_t i = 1; i < loop.size(); ++i) arc[i] = arc[i - 1] + (loop[i] - loop[i - 1]).norm();
  const double length = arc.back();
  auto point_at = [&](double s) {
    s = std::fmod(s, length);
    if (s < 0.0) s += length;
    const size_t i = std::min<size_t>(
        static_cast<size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin()) - 1,
        loop.size() - 2);
    const double f = (s - arc[i]) / std::max(arc[i + 1] - arc[i], 1e-12);
    return Eigen::Vector2d(loop[i] + f * (loop[i + 1] - loop[i]));
  };

  std::mt19937_64 rng(HashU64(seed, 0x666c6967ULL + 1));
  const double direction = Uniform(&rng, 0.0, 1.0) < 0.5 ? 1.0 : -1.0;
  double s = Uniform(&rng, 0.0, length);
  uint32_t noise_seed[5];
  for (uint32_t& n : noise_seed) n = static_cast<uint32_t>(rng() >> 32);
  auto speed_at = [&](double t) {
    return options.speed *
           (1.0 + 0.25 * std::clamp(1.4 * ValueNoise1(t / 4.0, noise_seed[0]), -1.0, 1.0));
  };

  std::vector<Pose> poses;
  poses.reserve(frames);
  const double dt = options.frame_interval;
  for (int f = 0; f < frames; ++f) {
    const double t = f * dt;
    const Eigen::Vector2d p = point_at(s);
    // Heading along the travel, from points 0.3 m either side (smooth over the polyline).
    const Eigen::Vector2d tangent = direction * (point_at(s + 0.3) - point_at(s - 0.3));
    const double yaw =
        std::atan2(tangent.x(), tangent.y()) + 0.2 * ValueNoise1(t / 6.0, noise_seed[1]);
    const double pitch_down = 0.12 + 0.05 * ValueNoise1(t / 5.0, noise_seed[2]);
    const double roll = 0.04 * ValueNoise1(t / 4.0, noise_seed[3]);
    const double height = options.height + 0.2 * ValueNoise1(t / 7.0, noise_seed[4]);
    // Camera axes: yaw about the world's y (down) axis, then pitch about the camera's x axis
    // (forward tilted towards +y, down), then roll about its z axis.
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(-pitch_down, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    Pose T = Pose::Identity();
    T.linear() = R;
    T.translation() = Eigen::Vector3d(p.x(), -height, p.y());
    poses.push_back(T);
    s += direction * speed_at(t + 0.5 * dt) * dt;
  }
  return poses;
}

}  // namespace stereovo
