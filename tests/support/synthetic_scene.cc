#include "support/synthetic_scene.h"

#include <cmath>
#include <random>

#include "core/geometry/se3.h"

namespace stereovo::test {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Vector3d RandomUnit(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Draw3(&n, rng).normalized();
}

Pose PerturbWith(const Pose& T, double meters, double degrees, std::mt19937* rng) {
  Pose out = T;
  out.linear() = ExpSO3(RandomUnit(rng) * degrees * kDegToRad) * T.linear();
  // Move the camera centre by `meters`: c = -R^T t.
  const Eigen::Vector3d c = -T.linear().transpose() * T.translation() + RandomUnit(rng) * meters;
  out.translation() = -out.linear() * c;
  return out;
}

}  // namespace

cv::Mat MakeTexture(cv::Size size, uint64_t seed, double blur_sigma) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 255.0f);
  cv::Mat noise(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    float* row = noise.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) row[x] = uniform(rng);
  }
  cv::Mat blurred;
  cv::GaussianBlur(noise, blurred, cv::Size(0, 0), blur_sigma);
  cv::Mat out;
  cv::normalize(blurred, out, 0.0, 255.0, cv::NORM_MINMAX, CV_8U);
  return out;
}

cv::Mat ShiftX(const cv::Mat& src, double dx, int width, int interpolation) {
  const cv::Matx23d M(1.0, 0.0, dx, 0.0, 1.0, 0.0);
  cv::Mat warped;
  cv::warpAffine(src, warped, M, src.size(), interpolation, cv::BORDER_REFLECT101);
  return warped(cv::Rect(0, 0, width, src.rows)).clone();
}

StereoCamera MakeCamera(int width, int height, double f, double baseline) {
  StereoCamera cam;
  cam.fx = f;
  cam.fy = f;
  cam.cx = (width - 1) / 2.0;
  cam.cy = (height - 1) / 2.0;
  cam.baseline = baseline;
  cam.width = width;
  cam.height = height;
  return cam;
}

StereoCamera TestCamera() {
  StereoCamera cam;
  cam.fx = 718.856;
  cam.fy = 718.856;
  cam.cx = 607.1928;
  cam.cy = 185.2157;
  cam.baseline = 0.5372;
  cam.width = 1241;
  cam.height = 376;
  return cam;
}

Pose Perturb(const Pose& T, double meters, double degrees, uint32_t seed) {
  std::mt19937 rng(seed);
  return PerturbWith(T, meters, degrees, &rng);
}

Scene MakeScene(const SceneSpec& spec) {
  std::mt19937 rng(spec.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Scene scene;
  scene.camera = TestCamera();
  const StereoCamera& cam = scene.camera;

  // Camera k looks along +z of the world, moving forward with a slow yaw and small wobble.
  for (int k = 0; k < spec.keyframes; ++k) {
    Pose T_w_c = Pose::Identity();
    const double yaw = k * spec.yaw_step_deg * kDegToRad;
    const double pitch = 0.003 * gauss(rng);
    const double roll = 0.003 * gauss(rng);
    T_w_c.linear() = ExpSO3(Eigen::Vector3d(pitch, yaw, roll));
    T_w_c.translation() =
        Eigen::Vector3d(0.05 * std::sin(0.7 * k), 0.02 * std::cos(0.5 * k), k * spec.step_m);
    scene.truth.keyframes.push_back({k, T_w_c.inverse(), k == 0});
  }

  for (int j = 0; j < spec.landmarks; ++j) {
    const int anchor = static_cast<int>(uniform(rng) * spec.keyframes) % spec.keyframes;
    const double u = 10.0 + uniform(rng) * (cam.width - 20.0);
    const double v = 10.0 + uniform(rng) * (cam.height - 20.0);
    const double depth = spec.min_depth_m + uniform(rng) * (spec.max_depth_m - spec.min_depth_m);
    const Eigen::Vector3d p_w =
        scene.truth.keyframes[anchor].T_c_w.inverse() * cam.BackProject(u, v, depth);
    scene.truth.landmarks.push_back({j, p_w, false});

    Eigen::Vector3d p_perturbed = p_w + RandomUnit(&rng) * spec.landmark_noise_fraction * depth;
    scene.initial.landmarks.push_back({j, p_perturbed, false});

    for (const WindowKeyframe& kf : scene.truth.keyframes) {
      const Eigen::Vector3d p_c = kf.T_c_w * p_w;
      if (p_c.z() < 1.0) continue;
      const Eigen::Vector3d uvu = cam.ProjectStereo(p_c);
      if (!cam.InImage(uvu.x(), uvu.y()) || uvu.z() < 0.0) continue;
      const int octaves = spec.max_octave + 1;
      const int octave = static_cast<int>(uniform(rng) * octaves) % octaves;
      const double scale = std::pow(1.2, octave);
      StereoObservation o;
      o.keyframe_id = kf.id;
      o.landmark_id = j;
      o.sigma_px = scale;
      o.uvu = uvu + spec.noise_px * scale * Draw3(&gauss, &rng);
      const bool gross = uniform(rng) < spec.outlier_fraction;
      if (gross) o.uvu += RandomUnit(&rng) * (20.0 + 30.0 * uniform(rng));
      scene.truth.observations.push_back(o);
      scene.gross.push_back(gross);
    }
  }
  scene.initial.observations = scene.truth.observations;
  for (const WindowKeyframe& kf : scene.truth.keyframes) {
    WindowKeyframe init = kf;
    if (!kf.fixed) init.T_c_w = PerturbWith(kf.T_c_w, spec.pose_noise_m, spec.pose_noise_deg, &rng);
    scene.initial.keyframes.push_back(init);
  }
  return scene;
}

double PositionError(const Pose& estimate, const Pose& truth) {
  const Eigen::Vector3d c_est = -estimate.linear().transpose() * estimate.translation();
  const Eigen::Vector3d c_true = -truth.linear().transpose() * truth.translation();
  return (c_est - c_true).norm();
}

double TranslationError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

double RotationErrorDeg(const Pose& estimate, const Pose& truth) {
  return RotationAngle(estimate.linear() * truth.linear().transpose()) / kDegToRad;
}

}  // namespace stereovo::test
