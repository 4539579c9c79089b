#include "backend/pose_only_refiner.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "synthetic_scene.h"

namespace stereovo {
namespace {

struct PoseOnlyCase {
  StereoCamera camera;
  Pose truth;
  std::vector<Eigen::Vector3d> p_w;
  std::vector<Eigen::Vector3d> uvu;
  std::vector<double> sigma;
  std::vector<bool> gross;
};

// `n` points at 3-60 m in view, noise 0.5 * 1.2^octave px with sigma 1.2^octave, a fraction of
// gross outliers (20-50 px) and of monocular observations (u_right = -1).
PoseOnlyCase MakeCase(int n, double outlier_fraction, double mono_fraction, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  PoseOnlyCase c;
  c.camera = test::TestCamera();
  c.truth = Pose::Identity();
  c.truth.linear() = ExpSO3(Eigen::Vector3d(0.02, 0.3, -0.01));
  c.truth.translation() = Eigen::Vector3d(1.0, -0.2, 5.0);
  const Pose T_w_c = c.truth.inverse();
  for (int i = 0; i < n; ++i) {
    const double u = uniform(rng) * (c.camera.width - 1);
    const double v = uniform(rng) * (c.camera.height - 1);
    const double depth = 3.0 + 57.0 * uniform(rng);
    const Eigen::Vector3d p_c = c.camera.BackProject(u, v, depth);
    const double scale = std::pow(1.2, static_cast<int>(uniform(rng) * 4));
    const Eigen::Vector3d noise = test::Draw3(&gauss, &rng);
    Eigen::Vector3d uvu = c.camera.ProjectStereo(p_c) + 0.5 * scale * noise;
    const bool gross = uniform(rng) < outlier_fraction;
    if (gross) {
      const double angle = 2.0 * M_PI * uniform(rng);
      const double shift = 20.0 + 30.0 * uniform(rng);
      uvu += Eigen::Vector3d(std::cos(angle), std::sin(angle), std::cos(angle)) * shift;
    }
    if (uniform(rng) < mono_fraction) uvu.z() = -1.0;
    c.p_w.push_back(T_w_c * p_c);
    c.uvu.push_back(uvu);
    c.sigma.push_back(scale);
    c.gross.push_back(gross);
  }
  return c;
}

TEST(RefinePoseOnly, ConvergesFromPerturbedPoseAndFlagsOutliers) {
  const PoseOnlyCase c = MakeCase(300, 0.10, 0.10, 3);
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    Pose T = test::Perturb(c.truth, 0.2, 2.0, seed);
    std::vector<bool> inlier;
    ASSERT_TRUE(RefinePoseOnly(c.camera, PoseOnlyOptions(), c.p_w, c.uvu, c.sigma, &T, &inlier));
    int gross = 0, gross_flagged = 0, clean = 0, clean_flagged = 0;
    for (size_t i = 0; i < c.p_w.size(); ++i) {
      if (c.gross[i]) {
        ++gross;
        gross_flagged += inlier[i] ? 0 : 1;
      } else {
        ++clean;
        clean_flagged += inlier[i] ? 0 : 1;
      }
    }
    const double position = test::PositionError(T, c.truth);
    const double rotation = test::RotationErrorDeg(T, c.truth);
    std::printf(
        "pose-only seed %u: position %.4f m, rotation %.4f deg, recall %d/%d, clean "
        "flagged %d/%d\n",
        seed, position, rotation, gross_flagged, gross, clean_flagged, clean);
    // Measured 0.0008 m / 0.006 deg from every start.
    EXPECT_LT(position, 0.005);
    EXPECT_LT(rotation, 0.02);
    EXPECT_GE(gross_flagged, 0.95 * gross);
    EXPECT_LE(clean_flagged, 0.02 * clean);
  }
}

TEST(RefinePoseOnly, ConvergesFromALargerPerturbation) {
  const PoseOnlyCase c = MakeCase(300, 0.10, 0.10, 3);
  Pose T = test::Perturb(c.truth, 0.5, 5.0, 11);
  std::vector<bool> inlier;
  ASSERT_TRUE(RefinePoseOnly(c.camera, PoseOnlyOptions(), c.p_w, c.uvu, c.sigma, &T, &inlier));
  EXPECT_LT(test::PositionError(T, c.truth), 0.005);
  EXPECT_LT(test::RotationErrorDeg(T, c.truth), 0.02);
}

TEST(RefinePoseOnly, MonocularOnlyObservationsSuffice) {
  const PoseOnlyCase c = MakeCase(200, 0.05, 1.0, 4);
  Pose T = test::Perturb(c.truth, 0.1, 1.0, 9);
  std::vector<bool> inlier;
  std::vector<double> no_sigma;  // empty: 1 px everywhere
  ASSERT_TRUE(RefinePoseOnly(c.camera, PoseOnlyOptions(), c.p_w, c.uvu, no_sigma, &T, &inlier));
  EXPECT_LT(test::PositionError(T, c.truth), 0.05);
  EXPECT_LT(test::RotationErrorDeg(T, c.truth), 0.1);
}

TEST(RefinePoseOnly, BadInputFailsWithoutTouchingThePose) {
  PoseOnlyCase c = MakeCase(30, 0.0, 0.0, 5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.p_w[0].x() = nan;
  c.uvu[1].y() = nan;
  c.sigma[2] = -1.0;
  c.p_w[3] = c.truth.inverse() * Eigen::Vector3d(0.0, 0.0, -4.0);  // behind the camera
  Pose T = test::Perturb(c.truth, 0.05, 0.5, 1);
  std::vector<bool> inlier;
  ASSERT_TRUE(RefinePoseOnly(c.camera, PoseOnlyOptions(), c.p_w, c.uvu, c.sigma, &T, &inlier));
  EXPECT_TRUE(T.matrix().allFinite());
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(inlier[i]) << i;

  // Too few points: false, pose unchanged.
  PoseOnlyCase few = MakeCase(5, 0.0, 0.0, 6);
  const Pose start = test::Perturb(few.truth, 0.05, 0.5, 2);
  Pose T2 = start;
  EXPECT_FALSE(
      RefinePoseOnly(few.camera, PoseOnlyOptions(), few.p_w, few.uvu, few.sigma, &T2, &inlier));
  EXPECT_EQ(T2.matrix(), start.matrix());
  // A non-finite starting pose: false, no NaN spreading.
  Pose T3 = start;
  T3.translation().x() = nan;
  EXPECT_FALSE(RefinePoseOnly(c.camera, PoseOnlyOptions(), c.p_w, c.uvu, c.sigma, &T3, &inlier));
  // Mismatched sizes are a programming error.
  std::vector<double> short_sigma(3, 1.0);
  EXPECT_THROW(RefinePoseOnly(c.camera, PoseOnlyOptions(), c.p_w, c.uvu, short_sigma, &T, &inlier),
               std::invalid_argument);
}

TEST(PoseOnlyOptions, ValidateNamesTheKey) {
  PoseOnlyOptions options;
  EXPECT_NO_THROW(options.Validate());
  options.rounds = 0;
  try {
    options.Validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("backend.pose_only.rounds"), std::string::npos);
  }
}

}  // namespace
}  // namespace stereovo
