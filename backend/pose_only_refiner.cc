#include "backend/pose_only_refiner.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "backend/cost_functions.h"
#include "backend/robust_loss.h"
#include "core/io/config_reader.h"

namespace stereovo {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

void RequirePositive(const char* key, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    ThrowConfigError(key, "must be a positive number, got " + std::to_string(value));
  }
}

// Evaluates the robust cost of the inliers at pose T and, when H and g are given, the
// iteratively reweighted normal equations for a left perturbation T <- Exp(delta) T with
// delta = (rho, phi): d p_c / d delta = [I, -[p_c]x].
class PoseProblem {
 public:
  PoseProblem(const StereoCamera& camera, const PoseOnlyOptions& options,
              const std::vector<Eigen::Vector3d>& p_w, const std::vector<Eigen::Vector3d>& uvu,
              const std::vector<double>& sigma)
      : k_(StereoIntrinsics::From(camera)),
        o_(options),
        p_w_(p_w),
        uvu_(uvu),
        sigma_(sigma),
        scale_stereo_(options.loss_scale_factor * std::sqrt(options.chi2_threshold)),
        scale_mono_(options.loss_scale_factor * std::sqrt(options.chi2_threshold_mono)) {}

  double Sigma(size_t i) const { return sigma_.empty() ? 1.0 : sigma_[i]; }
  bool Usable(size_t i) const {
    const double s = Sigma(i);
    return p_w_[i].allFinite() && uvu_[i].allFinite() && s > 0.0 && std::isfinite(s);
  }

  // Whitened squared error of point i at T, or a negative value when it is not in front.
  double Chi2(const Pose& T, size_t i) const {
    const Eigen::Vector3d p_c = T * p_w_[i];
    if (!(p_c.z() > o_.min_depth) || p_c.z() > o_.max_depth) return -1.0;
    Eigen::Vector3d predicted;
    if (!ProjectStereoPoint(k_, p_c, &predicted, nullptr)) return -1.0;
    const Eigen::Vector3d r = (uvu_[i] - predicted) / Sigma(i);
    return IsStereo(i) ? r.squaredNorm() : r.head<2>().squaredNorm();
  }
  bool Passes(const Pose& T, size_t i) const {
    const double chi2 = Chi2(T, i);
    return chi2 >= 0.0 && chi2 <= (IsStereo(i) ? o_.chi2_threshold : o_.chi2_threshold_mono);
  }

  double Evaluate(const Pose& T, const std::vector<bool>& inlier, Matrix6d* H, Vector6d* g) const {
    if (H != nullptr) {
      H->setZero();
      g->setZero();
    }
    double cost = 0.0;
    Eigen::Vector3d predicted;
    Eigen::Matrix3d dproj;
    for (size_t i = 0; i < p_w_.size(); ++i) {
      if (!inlier[i]) continue;
      const Eigen::Vector3d p_c = T * p_w_[i];
      // A point that moved behind the camera simply drops out until re-classification.
      if (!(p_c.z() > o_.min_depth)) continue;
      if (!ProjectStereoPoint(k_, p_c, &predicted, H != nullptr ? &dproj : nullptr)) continue;
      const double inv_sigma = 1.0 / Sigma(i);
      const bool stereo = IsStereo(i);
      const int rows = stereo ? 3 : 2;
      const Eigen::Vector3d r = (uvu_[i] - predicted) * inv_sigma;
      const double s = r.head(rows).squaredNorm();
      const double scale = stereo ? scale_stereo_ : scale_mono_;
      cost += RobustRho(o_.loss, scale, s);
      if (H == nullptr) continue;
      Eigen::Matrix<double, 3, 6> dpc;
      dpc.leftCols<3>().setIdentity();
      dpc.rightCols<3>() << 0.0, p_c.z(), -p_c.y(), -p_c.z(), 0.0, p_c.x(), p_c.y(), -p_c.x(),
          0.0;  // -[p_c]x
      const Eigen::Matrix<double, 3, 6> J = -inv_sigma * dproj * dpc;
      const double w = RobustWeight(o_.loss, scale, s);
      *H += w * J.topRows(rows).transpose() * J.topRows(rows);
      *g += w * J.topRows(rows).transpose() * r.head(rows);
    }
    return cost;
  }

 private:
  bool IsStereo(size_t i) const { return uvu_[i].z() >= 0.0; }

  const StereoIntrinsics k_;
  const PoseOnlyOptions& o_;
  const std::vector<Eigen::Vector3d>& p_w_;
  const std::vector<Eigen::Vector3d>& uvu_;
  const std::vector<double>& sigma_;
  const double scale_stereo_;
  const double scale_mono_;
};

// At most `iterations` Levenberg-Marquardt steps on the current inliers.
void MinimizeRound(const PoseProblem& problem, const std::vector<bool>& inlier, int iterations,
                   Pose* T) {
  Matrix6d H;
  Vector6d g;
  double lambda = 1e-4;
  double cost = problem.Evaluate(*T, inlier, &H, &g);
  for (int it = 0; it < iterations; ++it) {
    Matrix6d A = H;
    A.diagonal() += lambda * H.diagonal().cwiseMax(1e-9);
    const Vector6d delta = A.ldlt().solve(-g);
    if (!delta.allFinite()) return;
    const Pose candidate = ExpSE3(delta) * *T;
    const double new_cost = problem.Evaluate(candidate, inlier, nullptr, nullptr);
    if (std::isfinite(new_cost) && new_cost <= cost) {
      *T = candidate;
      lambda = std::max(lambda * 0.1, 1e-9);
      if (delta.squaredNorm() < 1e-16) return;  // converged to machine precision
      cost = problem.Evaluate(*T, inlier, &H, &g);
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) return;
    }
  }
}

}  // namespace

void PoseOnlyOptions::Validate() const {
  if (rounds < 1) ThrowConfigError("backend.pose_only.rounds", "must be at least 1");
  if (iterations_per_round < 1) {
    ThrowConfigError("backend.pose_only.iterations_per_round", "must be at least 1");
  }
  if (!IsKnownLossName(loss)) {
    ThrowConfigError("backend.pose_only.loss", "must be huber, cauchy or none, got '" + loss + "'");
  }
  RequirePositive("backend.pose_only.chi2_threshold", chi2_threshold);
  RequirePositive("backend.pose_only.chi2_threshold_mono", chi2_threshold_mono);
  RequirePositive("backend.pose_only.loss_scale_factor", loss_scale_factor);
  if (min_inliers < 3) ThrowConfigError("backend.pose_only.min_inliers", "must be at least 3");
  RequirePositive("backend.pose_only.min_depth", min_depth);
  RequirePositive("backend.pose_only.max_depth", max_depth);
  if (max_depth <= min_depth) {
    ThrowConfigError("backend.pose_only.max_depth", "must exceed backend.pose_only.min_depth");
  }
}

void PoseOnlyOptions::Read(ConfigReader* config) {
  config->Get("backend.pose_only.rounds", &rounds);
  config->Get("backend.pose_only.iterations_per_round", &iterations_per_round);
  config->GetChoice("backend.pose_only.loss", {"huber", "cauchy", "none"}, &loss);
  config->Get("backend.pose_only.chi2_threshold", &chi2_threshold);
  config->Get("backend.pose_only.chi2_threshold_mono", &chi2_threshold_mono);
  config->Get("backend.pose_only.loss_scale_factor", &loss_scale_factor);
  config->Get("backend.pose_only.min_inliers", &min_inliers);
  config->Get("backend.pose_only.min_depth", &min_depth);
  config->Get("backend.pose_only.max_depth", &max_depth);
  Validate();
}

bool RefinePoseOnly(const StereoCamera& camera, const PoseOnlyOptions& options,
                    const std::vector<Eigen::Vector3d>& p_w,
                    const std::vector<Eigen::Vector3d>& uvu, const std::vector<double>& sigma,
                    Pose* T_c_w, std::vector<bool>* inlier) {
  options.Validate();
  if (uvu.size() != p_w.size() || (!sigma.empty() && sigma.size() != p_w.size())) {
    throw std::invalid_argument("RefinePoseOnly: p_w, uvu and sigma sizes differ");
  }
  const PoseProblem problem(camera, options, p_w, uvu, sigma);
  inlier->assign(p_w.size(), false);
  if (!T_c_w->matrix().allFinite()) return false;
  std::vector<bool> usable(p_w.size());
  for (size_t i = 0; i < p_w.size(); ++i) {
    usable[i] = problem.Usable(i);
    (*inlier)[i] = usable[i];
  }
  Pose T = *T_c_w;
  for (int round = 0; round < options.rounds; ++round) {
    MinimizeRound(problem, *inlier, options.iterations_per_round, &T);
    int count = 0;
    for (size_t i = 0; i < p_w.size(); ++i) {
      (*inlier)[i] = usable[i] && problem.Passes(T, i);
      count += (*inlier)[i] ? 1 : 0;
    }
    if (count < options.min_inliers) break;
  }
  int count = 0;
  for (size_t i = 0; i < p_w.size(); ++i) count += (*inlier)[i] ? 1 : 0;
  // Re-orthonormalise: the composition of many small exponentials drifts slowly.
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  if (count < options.min_inliers || !T.matrix().allFinite()) return false;
  *T_c_w = T;
  return true;
}

}  // namespace stereovo
