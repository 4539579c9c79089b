#include "synth/trajectory.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <random>
#include <string>

#include "core/util/error.h"
#include "synth/procedural_texture.h"

namespace stereovo {

namespace {

struct PathPiece {
  double length = 0.0;
  double curvature = 0.0;  // 1 / radius, signed: positive turns right (towards +x)
};

double Uniform(std::mt19937_64* rng, double a, double b) {
  return a + (b - a) * static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);
}

void CheckPositive(const double& v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    ThrowOptionError(&v, "must be positive, got " + std::to_string(v));
  }
}

}  // namespace

void SyntheticTrajectoryOptions::Validate() const {
  for (const double* v : {&min_speed, &max_speed, &turn_speed, &min_turn_radius, &max_turn_radius,
                          &min_straight, &max_straight}) {
    CheckPositive(*v);
  }
  if (!(frame_interval > 0.0) || !std::isfinite(frame_interval)) {
    ThrowOptionError(&frame_interval,
                     "the frame interval must be positive, got " + std::to_string(frame_interval));
  }
  if (max_speed < min_speed) ThrowOptionError(&max_speed, "must be >= {other}", &min_speed);
  if (max_turn_radius < min_turn_radius) {
    ThrowOptionError(&max_turn_radius, "must be >= {other}", &min_turn_radius);
  }
  if (max_straight < min_straight) {
    ThrowOptionError(&max_straight, "must be >= {other}", &min_straight);
  }
  if (!(slope >= 0.0 && slope < 0.3)) {
    ThrowOptionError(&slope, "must be within [0, 0.3), got " + std::to_string(slope));
  }
}

namespace {

// Straights and quarter turns, starting with a straight, until they are `needed` m long;
// *total: their length.
std::vector<PathPiece> LayOutPath(std::mt19937_64* rng, const SyntheticTrajectoryOptions& options,
                                  double needed, double* total) {
  std::vector<PathPiece> pieces;
  *total = 0.0;
  while (*total < needed) {
    PathPiece straight;
    straight.length = Uniform(rng, options.min_straight, options.max_straight);
    if (pieces.empty()) straight.length = std::max(straight.length, 40.0);
    pieces.push_back(straight);
    *total += straight.length;
    const double radius = Uniform(rng, options.min_turn_radius, options.max_turn_radius);
    PathPiece turn;
    turn.curvature = (Uniform(rng, 0.0, 1.0) < 0.5 ? 1.0 : -1.0) / radius;
    turn.length = 0.5 * M_PI * radius;
    pieces.push_back(turn);
    *total += turn.length;
  }
  return pieces;
}

// Heading and position along the path every ds of arc length, and the distance to the nearest
// turn (0 inside one) for the speed limit.
struct PathTable {
  static constexpr double ds = 0.05;
  int n = 0;
  std::vector<double> xs, zs, headings, turn_distance;

  // v at arc length s, interpolated linearly (clamped to the table).
  double Sample(const std::vector<double>& v, double s) const {
    const double f = std::clamp(s / ds, 0.0, n - 1.0001);
    const int i = static_cast<int>(f);
    return v[i] + (f - i) * (v[i + 1] - v[i]);
  }
};

PathTable TabulatePath(const std::vector<PathPiece>& pieces, double total) {
  constexpr double ds = PathTable::ds;
  PathTable table;
  const int n = table.n = static_cast<int>(std::ceil(total / ds)) + 2;
  table.xs.resize(n);
  table.zs.resize(n);
  table.headings.resize(n);
  table.turn_distance.assign(n, 1e9);
  double x = 0.0, z = 0.0, heading = 0.0, s_piece = 0.0;
  size_t piece = 0;
  for (int i = 0; i < n; ++i) {
    table.xs[i] = x;
    table.zs[i] = z;
    table.headings[i] = heading;
    while (piece + 1 < pieces.size() && s_piece >= pieces[piece].length) {
      s_piece -= pieces[piece].length;
      ++piece;
    }
    const double k = pieces[piece].curvature;
    const double mid = heading + 0.5 * k * ds;
    x += std::sin(mid) * ds;
    z += std::cos(mid) * ds;
    heading += k * ds;
    s_piece += ds;
  }
  double s0 = 0.0;
  for (const PathPiece& p : pieces) {
    if (p.curvature != 0.0) {
      const int a = static_cast<int>(s0 / ds), b = static_cast<int>((s0 + p.length) / ds);
      for (int i = 0; i < n; ++i) {
        const double d = i < a ? (a - i) * ds : (i > b ? (i - b) * ds : 0.0);
        table.turn_distance[i] = std::min(table.turn_distance[i], d);
      }
    }
    s0 += p.length;
  }
  return table;
}

// The road's height along the path: a sum of two raised cosines (zero height and grade at the
// start), the largest grade about `slope`.
struct HeightProfile {
  double wl[2], amps[2];

  HeightProfile(std::mt19937_64* rng, double slope)
      : wl{Uniform(rng, 250.0, 500.0), Uniform(rng, 100.0, 200.0)} {
    const double share = Uniform(rng, 0.5, 0.8);
    amps[0] = slope * share * wl[0] / (2.0 * M_PI);
    amps[1] = slope * (1.0 - share) * wl[1] / (2.0 * M_PI);
  }
  double Height(double s) const {
    return amps[0] * (1.0 - std::cos(2 * M_PI * s / wl[0])) +
           amps[1] * (1.0 - std::cos(2 * M_PI * s / wl[1]));
  }
  double Grade(double s) const {
    return amps[0] * 2 * M_PI / wl[0] * std::sin(2 * M_PI * s / wl[0]) +
           amps[1] * 2 * M_PI / wl[1] * std::sin(2 * M_PI * s / wl[1]);
  }
};

// The camera looking along `heading` (about y, from z towards x) and up the grade, y down.
Pose CameraAlongRoad(double heading, double pitch, const Eigen::Vector3d& position) {
  const Eigen::Vector3d down(0.0, 1.0, 0.0);
  const Eigen::Vector3d forward(std::sin(heading) * std::cos(pitch), -std::sin(pitch),
                                std::cos(heading) * std::cos(pitch));
  const Eigen::Vector3d right = down.cross(forward).normalized();
  const Eigen::Vector3d camera_down = forward.cross(right);
  Pose T = Pose::Identity();
  T.linear().col(0) = right;
  T.linear().col(1) = camera_down;
  T.linear().col(2) = forward;
  T.translation() = position;
  return T;
}

}  // namespace

std::vector<Pose> GenerateSyntheticTrajectory(int frames, uint64_t seed,
                                              const SyntheticTrajectoryOptions& options) {
  options.Validate();
  if (frames < 1) {
    throw InputError("GenerateSyntheticTrajectory: frames must be at least 1, got " +
                     std::to_string(frames));
  }
  std::mt19937_64 rng(HashU64(seed, 0x7472616aULL));
  const double needed = options.max_speed * options.frame_interval * frames + 50.0;
  double total = 0.0;
  const std::vector<PathPiece> pieces = LayOutPath(&rng, options, needed, &total);
  const PathTable path = TabulatePath(pieces, total);

  // Smooth cruise speed, limited before and in turns (comfortable deceleration).
  const uint32_t speed_seed = static_cast<uint32_t>(rng());
  const double mid = 0.5 * (options.min_speed + options.max_speed);
  const double amp = 0.5 * (options.max_speed - options.min_speed);
  const double decel = 1.5;  // m/s^2
  auto speed_at = [&](double s) {
    const double cruise =
        mid + amp * std::clamp(1.4 * ValueNoise1(s / 180.0, speed_seed), -1.0, 1.0);
    const double d = path.Sample(path.turn_distance, s);
    const double limit = std::sqrt(options.turn_speed * options.turn_speed + 2.0 * decel * d);
    return std::clamp(std::min(cruise, limit), options.min_speed, options.max_speed);
  };
  const HeightProfile road(&rng, options.slope);

  std::vector<Pose> poses;
  poses.reserve(frames);
  double s = 0.0;
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d position(path.Sample(path.xs, s), -road.Height(s),
                                   path.Sample(path.zs, s));
    poses.push_back(
        CameraAlongRoad(path.Sample(path.headings, s), std::atan(road.Grade(s)), position));
    // Midpoint integration of the speed.
    const double v0 = speed_at(s);
    s += speed_at(s + 0.5 * v0 * options.frame_interval) * options.frame_interval;
  }
  return poses;
}

}  // namespace stereovo
