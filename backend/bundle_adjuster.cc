#include "backend/bundle_adjuster.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <ceres/types.h>

#include "backend/cost_functions.h"
#include "backend/host_disparity_landmark.h"
#include "backend/robust_loss.h"
#include "core/geometry/disparity_field.h"
#include "core/geometry/stereo_triangulation.h"

namespace stereovo {
namespace {

constexpr int kPoseSize = 7;  // quaternion (x, y, z, w) followed by the translation
// DisparityOffsetTerm's profiles: the iterations of a band solve (from the solution, with one
// offset more per band), and the stereo observations through a band's offset it needs.
constexpr int kProfileIterations = 10;
constexpr int kMinProfileObservations = 30;

// The loss and the manifolds belong to the BundleRun. The blocks come from SelectObservations()
// (finite, in front of the camera) and each is added once: Ceres's own checks per
// AddResidualBlock() cost 5 % of a window solve.
ceres::Problem::Options ProblemOptions() {
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.disable_all_safety_checks = true;
  return options;
}

// An observation that takes part in the solve, with its keyframe and landmark positions.
struct ActiveObservation {
  int obs = 0;
  int kf = 0;
  int lm = 0;
  double flow = 0.0;  // du_right/dt of a stereo observation, px/ms (RightColumnFlow)
  // A stereo observation's DisparityFieldBasis when the solve has a field; else zero.
  Eigen::Vector2d field_basis = Eigen::Vector2d::Zero();
};

// One SolveBundle() call: the parameter values it optimises and the observations still in use.
class BundleRun {
 public:
  BundleRun(const StereoCamera& camera, const BundleOptions& options,
            const BundleSolveSettings& settings, WindowProblem* problem)
      : camera_(camera),
        intrinsics_(StereoIntrinsics::From(camera)),
        options_(options),
        settings_(settings),
        problem_(problem),
        loss_(MakeLossFunction(options.loss, options.loss_scale)),
        disparity_scale_(options.stereo_residual == StereoResidual::kDisparity
                             ? 1.0 / options.disparity_sigma_ratio
                             : 0.0) {}

  BundleSummary Run();

 private:
  double* Quaternion(int kf) { return &pose_params_[kPoseSize * kf]; }
  double* Translation(int kf) { return &pose_params_[kPoseSize * kf + 4]; }
  double* Point(int lm) { return &point_params_[3 * lm]; }

  void LoadParameters();
  void SelectObservations();
  // With settings_.host_disparity_landmarks: anchors every free landmark with a stereo
  // observation in its first such keyframe and converts its parameters to (u, v, ρ).
  void AnchorLandmarks();
  // A landmark's world point from its parameters (anchored or not); false when an anchored one
  // has no finite positive depth.
  bool WorldPoint(int lm, Eigen::Vector3d* p_w) const;
  // Builds and solves the Ceres problem over active_; false on a numerical failure. The steps:
  struct FreeBlocks {
    int poses = 0;
    int points = 0;
  };
  bool Solve(int max_iterations, BundleSummary* summary);
  // Which blocks the active observations use and which of those are free (pose_used_,
  // pose_free_, point_used_, point_free_, and the summary's counts).
  FreeBlocks MarkBlocks(BundleSummary* summary);
  // Adds the residuals of one observation, with `offset` as its offset block; true when they
  // involve it.
  bool AddObservation(const ActiveObservation& a, double* offset, ceres::Problem* cp);
  // DisparityOffsetTerm::profile_rows / profile_columns, after WriteBack().
  void MeasureProfiles();
  // Each landmark's band of `bands` equal bands along image axis `axis` (0: columns, 1: rows);
  // -1 without a stereo observation, or for all when the camera's image size is unknown.
  std::vector<int> LandmarkBands(int axis, int bands) const;
  // The offset of each band, with the poses shared (NaN: too few observations through it), solved
  // for from the current parameters, which it leaves as they were.
  std::vector<double> BandOffsets(const std::vector<int>& band, int bands);
  // Its blocks: constant, free or on a manifold as in the solve, each band's with `delta_only`
  // and the offset prior; adds the free ones to `free`.
  std::shared_ptr<ceres::ParameterBlockOrdering> SetBandOrdering(const std::vector<int>& through,
                                                                 ceres::Manifold* delta_only,
                                                                 double* band_params,
                                                                 ceres::Problem* cp,
                                                                 FreeBlocks* free);
  // The pose and point blocks' manifolds, constant blocks and elimination order (landmarks
  // first): those of the solve's used blocks, or with `present_only` those in `cp` (counting the
  // free ones into `free` when given).
  std::shared_ptr<ceres::ParameterBlockOrdering> OrderPosesAndPoints(bool present_only,
                                                                     ceres::Problem* cp,
                                                                     FreeBlocks* free);
  // Manifolds, constant blocks and the elimination order (landmarks first); the offset prior.
  std::shared_ptr<ceres::ParameterBlockOrdering> SetOrdering(bool offset_in_problem,
                                                             ceres::Problem* cp);
  ceres::Solver::Options SetMinimizerOptions(int max_iterations) const;
  void SetLinearSolver(const FreeBlocks& free,
                       std::shared_ptr<ceres::ParameterBlockOrdering> ordering,
                       ceres::Solver::Options* solver) const;
  // Adds the solve to the summary; false when its result is not usable.
  bool ReadResult(const ceres::Solver::Summary& result, int max_iterations,
                  BundleSummary* summary) const;
  // A stereo observation's cost function `f` (3 residuals: u_l, v, u_r) in the configured form.
  ceres::CostFunction* Stereo(ceres::CostFunction* f) const {
    return disparity_scale_ > 0.0 ? new DisparityResidualError(f, disparity_scale_) : f;
  }
  // The observation's uvu with the current disparity and time offsets and field applied to a
  // stereo u_right.
  Eigen::Vector3d CorrectedMeasurement(const ActiveObservation& a) const {
    const StereoObservation& o = problem_->observations[a.obs];
    Eigen::Vector3d uvu = FieldCorrected(a);
    if (o.IsStereo()) uvu.z() += offset_param_[0] - a.flow * offset_param_[1];
    return uvu;
  }
  // The observation's uvu with the current field applied to a stereo u_right.
  Eigen::Vector3d FieldCorrected(const ActiveObservation& a) const {
    Eigen::Vector3d uvu = problem_->observations[a.obs].uvu;
    if (field_param_) uvu.z() += a.field_basis.dot(Eigen::Map<const Eigen::Vector2d>(field_param_));
    return uvu;
  }
  // Flags active observations that fail the chi-square or depth test; returns how many.
  int Cull();
  bool Finite() const;
  void WriteBack();

  const StereoCamera& camera_;
  const StereoIntrinsics intrinsics_;
  const BundleOptions& options_;
  const BundleSolveSettings& settings_;
  WindowProblem* problem_;
  std::unique_ptr<ceres::LossFunction> loss_;
  // sigma / sigma_d of the disparity form's third residual; 0 for the right column's.
  const double disparity_scale_;
  ceres::EigenQuaternionManifold quaternion_manifold_;

  std::vector<double> pose_params_;
  std::vector<double> point_params_;
  std::vector<int> host_;  // per landmark: its host keyframe, -1 for a world point
  // problem_->disparity_offset's value and time_offset_ms, refined when estimated, and a pad (see
  // StereoReprojectionOffsetError): the 3 entries of pose_params_ after the poses, followed by
  // the profile bands' blocks when measured. Ceres orders the blocks of an elimination group by
  // address; inside one vector that order is the same in every run, whereas a member of this
  // (stack) object against the heap varied with the thread a solve ran on, and with it the
  // summation order (1e-11 m differences between runs; so did the bands' blocks in a vector of
  // their own).
  double* offset_param_ = nullptr;
  // With DisparityOffsetTerm::field_used(): its field_rows_px, field_columns_px and a pad, the 3
  // entries after the offset block (before the bands'); else null.
  double* field_param_ = nullptr;
  std::vector<char> pose_ok_, point_ok_;
  std::vector<char> new_outlier_;  // per observation
  std::vector<ActiveObservation> active_;
  // Per solve: which blocks were used and which were free (written back at the end).
  std::vector<char> pose_used_, pose_free_, point_used_, point_free_;
};

// The prior of an estimated offset block: (δ - prior) / sigma, (τ - time prior) / time sigma
// (a unit weight at the value held when τ is not estimated: its column is then constant), and the
// pad at 0.
class OffsetPrior final : public ceres::SizedCostFunction<3, 3> {
 public:
  explicit OffsetPrior(const DisparityOffsetTerm& term)
      : OffsetPrior({term.prior, term.estimate_time ? term.time_prior_ms : term.time_offset_ms},
                    {1.0 / term.prior_sigma_px,
                     term.estimate_time ? 1.0 / term.time_prior_sigma_ms : 1.0}) {}
  // The field block's: each coefficient about its prior, the pad at 0.
  static OffsetPrior* Field(const DisparityOffsetTerm& term) {
    const double inv_sigma = 1.0 / term.field_prior_sigma_px;
    return new OffsetPrior({term.field_prior_rows_px, term.field_prior_columns_px},
                           {inv_sigma, inv_sigma});
  }
  OffsetPrior(const Eigen::Vector2d& prior, const Eigen::Vector2d& inv_sigma)
      : prior_{prior.x(), prior.y(), 0.0}, inv_sigma_{inv_sigma.x(), inv_sigma.y(), 1.0} {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    for (int i = 0; i < 3; ++i) residuals[i] = (parameters[0][i] - prior_[i]) * inv_sigma_[i];
    if (jacobians && jacobians[0]) {
      for (int i = 0; i < 9; ++i) jacobians[0][i] = 0.0;
      for (int i = 0; i < 3; ++i) jacobians[0][4 * i] = inv_sigma_[i];
    }
    return true;
  }

 private:
  double prior_[3], inv_sigma_[3];
};

void BundleRun::LoadParameters() {
  const auto& kfs = problem_->keyframes;
  const DisparityOffsetTerm& offset = problem_->disparity_offset;
  // The offset block, the field's, then those of the profile's bands (BandOffsets()).
  const int bands = offset.estimate ? std::max(offset.profile_rows, offset.profile_columns) : 0;
  const int field_blocks = offset.field_used() ? 1 : 0;
  pose_params_.assign(kPoseSize * kfs.size() + 3 * (1 + field_blocks + std::max(bands, 0)), 0.0);
  offset_param_ = &pose_params_[kPoseSize * kfs.size()];
  offset_param_[0] = std::isfinite(offset.value) ? offset.value : 0.0;
  offset_param_[1] = std::isfinite(offset.time_offset_ms) ? offset.time_offset_ms : 0.0;
  field_param_ = field_blocks > 0 ? offset_param_ + 3 : nullptr;
  if (field_param_) {
    field_param_[0] = std::isfinite(offset.field_rows_px) ? offset.field_rows_px : 0.0;
    field_param_[1] = std::isfinite(offset.field_columns_px) ? offset.field_columns_px : 0.0;
  }
  pose_ok_.assign(kfs.size(), 0);
  for (size_t i = 0; i < kfs.size(); ++i) {
    const Pose& T = kfs[i].T_c_w;
    if (!T.matrix().allFinite()) continue;
    Eigen::Quaterniond q(T.linear());
    q.normalize();
    if (!q.coeffs().allFinite()) continue;
    Eigen::Map<Eigen::Vector4d>{Quaternion(i)} = q.coeffs();
    Eigen::Map<Eigen::Vector3d>{Translation(i)} = T.translation();
    pose_ok_[i] = 1;
  }
  const auto& lms = problem_->landmarks;
  point_params_.assign(3 * lms.size(), 0.0);
  point_ok_.assign(lms.size(), 0);
  host_.assign(lms.size(), -1);
  for (size_t i = 0; i < lms.size(); ++i) {
    if (!lms[i].p_w.allFinite()) continue;
    Eigen::Map<Eigen::Vector3d>{Point(i)} = lms[i].p_w;
    point_ok_[i] = 1;
  }
}

void BundleRun::SelectObservations() {
  const auto kf_index = problem_->KeyframeIndex();
  const auto lm_index = problem_->LandmarkIndex();
  const double min_depth = std::max(options_.min_landmark_depth, kMinProjectionDepth);
  const bool time_offset_used = problem_->disparity_offset.time_used();
  new_outlier_.assign(problem_->observations.size(), 0);
  active_.clear();
  for (size_t i = 0; i < problem_->observations.size(); ++i) {
    const StereoObservation& o = problem_->observations[i];
    if (o.outlier) continue;
    const auto kf = kf_index.find(o.keyframe_id);
    const auto lm = lm_index.find(o.landmark_id);
    bool ok = kf != kf_index.end() && lm != lm_index.end() && o.uvu.allFinite() &&
              o.sigma_px > 0.0 && std::isfinite(o.sigma_px);
    if (ok) ok = pose_ok_[kf->second] && point_ok_[lm->second];
    Eigen::Vector3d p_c;
    if (ok) {
      // Only observations that can be evaluated at the initial state may enter the problem.
      TransformPoint(Quaternion(kf->second), Translation(kf->second), Point(lm->second), &p_c,
                     nullptr, nullptr);
      ok = p_c.z() > min_depth;
    }
    if (ok) {
      // The flow is taken at the initial point: its change within a solve is of second order.
      const double flow =
          time_offset_used && o.IsStereo()
              ? RightColumnFlow(intrinsics_, p_c, problem_->keyframes[kf->second].point_velocity)
              : 0.0;
      const Eigen::Vector2d field_basis = field_param_ && o.IsStereo()
                                              ? DisparityFieldBasis(camera_, o.uvu.x(), o.uvu.y())
                                              : Eigen::Vector2d::Zero();
      active_.push_back({static_cast<int>(i), kf->second, lm->second, flow, field_basis});
    } else {
      new_outlier_[i] = 1;
    }
  }
}

void BundleRun::AnchorLandmarks() {
  if (!settings_.host_disparity_landmarks || options_.alignment_used()) return;
  const auto& lms = problem_->landmarks;
  std::vector<int> host(lms.size(), -1);
  for (const ActiveObservation& a : active_) {
    if (!problem_->observations[a.obs].IsStereo() || lms[a.lm].fixed) continue;
    if (host[a.lm] < 0 || a.kf < host[a.lm]) host[a.lm] = a.kf;
  }
  for (size_t i = 0; i < lms.size(); ++i) {
    if (host[i] < 0) continue;
    Eigen::Vector3d p_h;
    TransformPoint(Quaternion(host[i]), Translation(host[i]), Point(i), &p_h, nullptr, nullptr);
    if (!(p_h.z() > kMinProjectionDepth)) continue;
    double* uvr = Point(i);
    uvr[0] = intrinsics_.fx * p_h.x() / p_h.z() + intrinsics_.cx;
    uvr[1] = intrinsics_.fy * p_h.y() / p_h.z() + intrinsics_.cy;
    uvr[2] = intrinsics_.fx_b / p_h.z() + offset_param_[0];
    host_[i] = host[i];
  }
}

bool BundleRun::WorldPoint(int lm, Eigen::Vector3d* p_w) const {
  const double* p = &point_params_[3 * lm];
  const int h = host_[lm];
  if (h < 0) {
    *p_w = Eigen::Map<const Eigen::Vector3d>(p);
    return true;
  }
  Eigen::Vector3d p_h;
  if (!HostPointFromDisparity(intrinsics_, p, offset_param_[0], &p_h)) return false;
  const double* q = &pose_params_[kPoseSize * h];
  const double* t = &pose_params_[kPoseSize * h + 4];
  const Eigen::Quaterniond R(q[3], q[0], q[1], q[2]);
  *p_w = R.conjugate() * (p_h - Eigen::Map<const Eigen::Vector3d>(t));
  return true;
}

BundleRun::FreeBlocks BundleRun::MarkBlocks(BundleSummary* summary) {
  const auto& kfs = problem_->keyframes;
  const auto& lms = problem_->landmarks;
  pose_used_.assign(kfs.size(), 0);
  point_used_.assign(lms.size(), 0);
  std::vector<int> stereo_count(lms.size(), 0);
  std::vector<int> first_kf(lms.size(), -1);
  std::vector<char> multi_view(lms.size(), 0);
  for (const ActiveObservation& a : active_) {
    pose_used_[a.kf] = 1;
    if (host_[a.lm] >= 0) pose_used_[host_[a.lm]] = 1;  // its pose places the landmark
    point_used_[a.lm] = 1;
    if (problem_->observations[a.obs].IsStereo()) ++stereo_count[a.lm];
    if (first_kf[a.lm] < 0) first_kf[a.lm] = a.kf;
    if (first_kf[a.lm] != a.kf) multi_view[a.lm] = 1;
  }
  int gauge = -1;
  bool any_fixed = false;
  for (size_t i = 0; i < kfs.size(); ++i) {
    if (!pose_used_[i]) continue;
    if (gauge < 0) gauge = static_cast<int>(i);
    any_fixed = any_fixed || kfs[i].fixed;
  }
  FreeBlocks free;
  pose_free_.assign(kfs.size(), 0);
  summary->num_keyframes = 0;
  summary->num_fixed_keyframes = 0;
  for (size_t i = 0; i < kfs.size(); ++i) {
    if (!pose_used_[i]) continue;
    const bool constant = kfs[i].fixed || (static_cast<int>(i) == gauge &&
                                           (settings_.fix_first_keyframe || !any_fixed));
    pose_free_[i] = constant ? 0 : 1;
    free.poses += pose_free_[i];
    ++summary->num_keyframes;
    summary->num_fixed_keyframes += constant ? 1 : 0;
  }
  // A landmark seen once and only monocularly has an unobservable depth: keep it constant (its
  // residual still constrains the pose). A single stereo observation does fix all 3 dof.
  point_free_.assign(lms.size(), 0);
  summary->num_landmarks = 0;
  for (size_t i = 0; i < lms.size(); ++i) {
    if (!point_used_[i]) continue;
    ++summary->num_landmarks;
    point_free_[i] = !lms[i].fixed && (stereo_count[i] > 0 || multi_view[i]);
    free.points += point_free_[i];
  }
  return free;
}

bool BundleRun::AddObservation(const ActiveObservation& a, double* offset, ceres::Problem* cp) {
  const StereoObservation& o = problem_->observations[a.obs];
  double* q = Quaternion(a.kf);
  double* t = Translation(a.kf);
  double* p = Point(a.lm);
  const int h = host_[a.lm];
  // Hosted observations take the field as a constant (it is estimated from the others).
  if (h == a.kf) {
    cp->AddResidualBlock(Stereo(new HostStereoObservationError(FieldCorrected(a), o.sigma_px)),
                         loss_.get(), p);
    return false;
  }
  if (h >= 0) {
    ceres::CostFunction* hosted =
        NewHostedObservationError(intrinsics_, FieldCorrected(a), o.sigma_px, o.IsStereo());
    cp->AddResidualBlock(o.IsStereo() ? Stereo(hosted) : hosted, loss_.get(), Quaternion(h),
                         Translation(h), q, t, p, offset);
    return true;
  }
  if (!o.IsStereo()) {
    cp->AddResidualBlock(new MonoReprojectionError(camera_, o.uvu.head<2>(), o.sigma_px),
                         loss_.get(), q, t, p);
    return false;
  }
  const bool with_offset = problem_->disparity_offset.used() || field_param_;
  if (field_param_) {
    cp->AddResidualBlock(
        Stereo(new StereoReprojectionFieldError(camera_, o.uvu, o.sigma_px, a.flow, a.field_basis)),
        loss_.get(), q, t, p, offset, field_param_);
  } else if (with_offset) {
    cp->AddResidualBlock(
        Stereo(new StereoReprojectionOffsetError(camera_, o.uvu, o.sigma_px, a.flow)), loss_.get(),
        q, t, p, offset);
  } else {
    cp->AddResidualBlock(Stereo(new StereoReprojectionError(camera_, o.uvu, o.sigma_px)),
                         loss_.get(), q, t, p);
  }
  TriangulatedPoint tp;
  if (options_.alignment_used() &&
      TriangulateStereoObservation(camera_, CorrectedMeasurement(a), o.sigma_px,
                                   options_.alignment_min_disparity_px, &tp)) {
    cp->AddResidualBlock(
        new StereoAlignmentError(tp.p_c, tp.sqrt_information, options_.alignment_weight),
        loss_.get(), q, t, p);
  }
  return with_offset;
}

std::shared_ptr<ceres::ParameterBlockOrdering> BundleRun::OrderPosesAndPoints(bool present_only,
                                                                              ceres::Problem* cp,
                                                                              FreeBlocks* free) {
  // Landmarks are eliminated first (Schur complement), then the poses are solved for.
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (size_t i = 0; i < pose_used_.size(); ++i) {
    if (present_only ? !cp->HasParameterBlock(Quaternion(i)) : !pose_used_[i]) continue;
    cp->SetManifold(Quaternion(i), &quaternion_manifold_);
    if (!pose_free_[i]) {
      cp->SetParameterBlockConstant(Quaternion(i));
      cp->SetParameterBlockConstant(Translation(i));
    } else if (free) {
      ++free->poses;
    }
    ordering->AddElementToGroup(Quaternion(i), 1);
    ordering->AddElementToGroup(Translation(i), 1);
  }
  for (size_t i = 0; i < point_used_.size(); ++i) {
    if (present_only ? !cp->HasParameterBlock(Point(i)) : !point_used_[i]) continue;
    if (!point_free_[i]) cp->SetParameterBlockConstant(Point(i));
    if (free) free->points += point_free_[i];
    ordering->AddElementToGroup(Point(i), 0);
  }
  return ordering;
}

std::shared_ptr<ceres::ParameterBlockOrdering> BundleRun::SetOrdering(bool offset_in_problem,
                                                                      ceres::Problem* cp) {
  auto ordering = OrderPosesAndPoints(false, cp, nullptr);
  if (offset_in_problem) {
    const DisparityOffsetTerm& offset = problem_->disparity_offset;
    ordering->AddElementToGroup(offset_param_, 1);
    if (offset.estimate) {
      cp->AddResidualBlock(new OffsetPrior(offset), nullptr, offset_param_);
    } else {
      cp->SetParameterBlockConstant(offset_param_);
    }
    if (cp->HasParameterBlock(field_param_)) {
      ordering->AddElementToGroup(field_param_, 1);
      if (offset.estimate_field) {
        cp->AddResidualBlock(OffsetPrior::Field(offset), nullptr, field_param_);
      } else {
        cp->SetParameterBlockConstant(field_param_);
      }
    }
  }
  return ordering;
}

ceres::Solver::Options BundleRun::SetMinimizerOptions(int max_iterations) const {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.max_num_iterations = max_iterations;
  if (settings_.max_solver_time_s > 0.0) {
    solver.max_solver_time_in_seconds = settings_.max_solver_time_s;
  }
  solver.num_threads = options_.num_threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  return solver;
}

void BundleRun::SetLinearSolver(const FreeBlocks& free,
                                std::shared_ptr<ceres::ParameterBlockOrdering> ordering,
                                ceres::Solver::Options* solver) const {
  if (free.points > 0 && free.poses > 0) {
    // Schur elimination needs both a non-empty landmark group and something left to solve.
    const bool dense = settings_.linear_solver == SchurSolver::kDenseSchur ||
                       (settings_.linear_solver == SchurSolver::kAuto &&
                        free.poses <= settings_.dense_schur_max_poses);
    if (dense) {
      solver->linear_solver_type = ceres::DENSE_SCHUR;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      solver->linear_solver_type = ceres::SPARSE_SCHUR;
      solver->sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      solver->linear_solver_type = ceres::SPARSE_SCHUR;
      solver->sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    } else {
      solver->linear_solver_type = ceres::DENSE_SCHUR;
    }
    solver->linear_solver_ordering = std::move(ordering);
    return;
  }
  // Only points (independent 3x3 blocks) or only poses: no elimination to exploit.
  solver->linear_solver_type = free.points > 0 ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) &&
      !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    solver->linear_solver_type = ceres::DENSE_QR;
  } else if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    solver->sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  }
}

bool BundleRun::ReadResult(const ceres::Solver::Summary& result, int max_iterations,
                           BundleSummary* summary) const {
  if (summary->num_solves == 0) summary->initial_cost = result.initial_cost;
  ++summary->num_solves;
  const int steps = result.num_successful_steps + result.num_unsuccessful_steps;
  summary->iterations += steps;
  summary->final_cost = result.final_cost;
  summary->converged = result.termination_type == ceres::CONVERGENCE;
  if (result.termination_type == ceres::NO_CONVERGENCE && steps < max_iterations) {
    summary->hit_time_limit = true;
  }
  if (result.termination_type == ceres::FAILURE || result.termination_type == ceres::USER_FAILURE) {
    summary->message = "ceres failed: " + result.message;
    return false;
  }
  if (!std::isfinite(result.final_cost) || !Finite()) {
    summary->message = "solution is not finite";
    return false;
  }
  // Levenberg-Marquardt only accepts decreasing steps; anything else means a broken problem.
  if (result.final_cost > result.initial_cost * (1.0 + 1e-12)) {
    summary->message = "cost increased";
    return false;
  }
  return true;
}

bool BundleRun::Solve(int max_iterations, BundleSummary* summary) {
  const FreeBlocks free = MarkBlocks(summary);
  if (active_.empty() || (free.poses == 0 && free.points == 0)) return true;

  ceres::Problem cp(ProblemOptions());
  bool offset_in_problem = false;
  for (const ActiveObservation& a : active_) {
    if (AddObservation(a, offset_param_, &cp)) offset_in_problem = true;
  }
  ceres::Solver::Options solver = SetMinimizerOptions(max_iterations);
  SetLinearSolver(free, SetOrdering(offset_in_problem, &cp), &solver);

  ceres::Solver::Summary result;
  ceres::Solve(solver, &cp, &result);
  return ReadResult(result, max_iterations, summary);
}

void BundleRun::MeasureProfiles() {
  DisparityOffsetTerm& term = problem_->disparity_offset;
  if (!term.estimate) return;
  if (term.profile_rows > 0) {
    term.row_profile = BandOffsets(LandmarkBands(1, term.profile_rows), term.profile_rows);
  }
  if (term.profile_columns > 0) {
    term.column_profile = BandOffsets(LandmarkBands(0, term.profile_columns), term.profile_columns);
  }
}

std::vector<int> BundleRun::LandmarkBands(int axis, int bands) const {
  const double extent = axis == 0 ? camera_.width : camera_.height;
  std::vector<int> band(problem_->landmarks.size(), -1);
  if (!(extent > 0.0)) return band;  // the image size unknown: no bands
  std::vector<int> band_kf(problem_->landmarks.size(), -1);
  for (const ActiveObservation& a : active_) {
    const StereoObservation& o = problem_->observations[a.obs];
    if (!o.IsStereo() || (band_kf[a.lm] >= 0 && band_kf[a.lm] <= a.kf)) continue;
    band_kf[a.lm] = a.kf;
    const double b = std::floor(o.uvu[axis] / extent * bands);
    band[a.lm] = static_cast<int>(std::clamp(b, 0.0, bands - 1.0));
  }
  return band;
}

std::vector<double> BundleRun::BandOffsets(const std::vector<int>& band, int bands) {
  std::vector<double> offsets(bands, std::numeric_limits<double>::quiet_NaN());
  const std::vector<double> poses = pose_params_, points = point_params_;
  // One offset block per band, from the solve's, after it in pose_params_ (one vector: Ceres
  // orders a group's blocks by address, and so the same in every run).
  double* band_params = offset_param_ + (field_param_ ? 6 : 3);
  for (int b = 0; b < bands; ++b) std::copy(offset_param_, offset_param_ + 3, band_params + 3 * b);
  ceres::Problem cp(ProblemOptions());
  std::vector<int> through(bands, 0);
  for (const ActiveObservation& a : active_) {
    const int b = band[a.lm];
    if (AddObservation(a, b >= 0 ? band_params + 3 * b : offset_param_, &cp) && b >= 0) {
      ++through[b];
    }
  }
  ceres::SubsetManifold delta_only(3, {1, 2});
  FreeBlocks free;
  auto ordering = SetBandOrdering(through, &delta_only, band_params, &cp, &free);
  const bool any_band = std::any_of(through.begin(), through.end(), [](int n) { return n > 0; });
  if (any_band && free.points > 0 && free.poses > 0) {
    ceres::Solver::Options solver = SetMinimizerOptions(kProfileIterations);
    SetLinearSolver(free, ordering, &solver);
    ceres::Solver::Summary result;
    ceres::Solve(solver, &cp, &result);
    const bool usable = result.termination_type != ceres::FAILURE &&
                        result.termination_type != ceres::USER_FAILURE &&
                        std::isfinite(result.final_cost);
    for (int b = 0; usable && b < bands; ++b) {
      if (through[b] >= kMinProfileObservations && std::isfinite(band_params[3 * b])) {
        offsets[b] = band_params[3 * b];
      }
    }
  }
  std::copy(poses.begin(), poses.end(), pose_params_.begin());  // offset_param_ points into it
  std::copy(points.begin(), points.end(), point_params_.begin());
  return offsets;
}

std::shared_ptr<ceres::ParameterBlockOrdering> BundleRun::SetBandOrdering(
    const std::vector<int>& through, ceres::Manifold* delta_only, double* band_params,
    ceres::Problem* cp, FreeBlocks* free) {
  // The blocks as in the solve; the last Cull() may have left some without observations.
  auto ordering = OrderPosesAndPoints(true, cp, free);
  // The solve's own block, for the landmarks without a band, is held, and so is the field.
  for (double* held : {offset_param_, field_param_}) {
    if (held == nullptr || !cp->HasParameterBlock(held)) continue;
    cp->SetParameterBlockConstant(held);
    ordering->AddElementToGroup(held, 1);
  }
  // In a band's block only the offset is free: the time offset is held and the pad unused.
  for (size_t b = 0; b < through.size(); ++b) {
    if (through[b] == 0) continue;
    double* block = band_params + 3 * b;
    cp->SetManifold(block, delta_only);
    cp->AddResidualBlock(new OffsetPrior(problem_->disparity_offset), nullptr, block);
    ordering->AddElementToGroup(block, 1);
    ++free->poses;  // a block solved for beside the poses
  }
  return ordering;
}

int BundleRun::Cull() {
  const double min_depth = std::max(options_.min_landmark_depth, kMinProjectionDepth);
  int culled = 0;
  std::vector<ActiveObservation> kept;
  kept.reserve(active_.size());
  for (const ActiveObservation& a : active_) {
    const StereoObservation& o = problem_->observations[a.obs];
    Eigen::Vector3d p_w, p_c;
    bool inlier = WorldPoint(a.lm, &p_w);
    if (inlier) {
      TransformPoint(Quaternion(a.kf), Translation(a.kf), p_w.data(), &p_c, nullptr, nullptr);
      inlier = p_c.z() > min_depth && p_c.z() <= options_.max_landmark_depth;
    }
    Eigen::Vector3d predicted;
    if (inlier && ProjectStereoPoint(intrinsics_, p_c, &predicted, nullptr)) {
      Eigen::Vector3d r = (CorrectedMeasurement(a) - predicted) / o.sigma_px;
      if (o.IsStereo()) {
        if (disparity_scale_ > 0.0) ToDisparityResidual(disparity_scale_, r.data());
        inlier = r.squaredNorm() <= options_.chi2_threshold;
      } else {
        inlier = r.head<2>().squaredNorm() <= options_.chi2_threshold_mono;
      }
    } else {
      inlier = false;
    }
    if (inlier) {
      kept.push_back(a);
    } else {
      new_outlier_[a.obs] = 1;
      ++culled;
    }
  }
  active_.swap(kept);
  return culled;
}

bool BundleRun::Finite() const {
  if (!std::isfinite(offset_param_[0]) || !std::isfinite(offset_param_[1])) return false;
  if (field_param_ && (!std::isfinite(field_param_[0]) || !std::isfinite(field_param_[1]))) {
    return false;
  }
  for (size_t i = 0; i < pose_used_.size(); ++i) {
    if (!pose_used_[i]) continue;
    for (int j = 0; j < kPoseSize; ++j) {
      if (!std::isfinite(pose_params_[kPoseSize * i + j])) return false;
    }
  }
  for (size_t i = 0; i < point_free_.size(); ++i) {
    if (!point_free_[i]) continue;
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(point_params_[3 * i + j])) return false;
    }
  }
  return true;
}

void BundleRun::WriteBack() {
  for (size_t i = 0; i < problem_->keyframes.size(); ++i) {
    if (!pose_used_[i] || !pose_free_[i]) continue;
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(Quaternion(i))).normalized();
    Pose& T = problem_->keyframes[i].T_c_w;
    T.linear() = q.toRotationMatrix();
    T.translation() = Eigen::Map<const Eigen::Vector3d>(Translation(i));
  }
  for (size_t i = 0; i < problem_->landmarks.size(); ++i) {
    Eigen::Vector3d p_w;
    if (point_free_[i] && WorldPoint(static_cast<int>(i), &p_w)) problem_->landmarks[i].p_w = p_w;
  }
  for (size_t i = 0; i < new_outlier_.size(); ++i) {
    if (new_outlier_[i]) problem_->observations[i].outlier = true;
  }
  DisparityOffsetTerm& offset = problem_->disparity_offset;
  if (offset.estimate) offset.value = offset_param_[0];
  if (offset.estimate_time) offset.time_offset_ms = offset_param_[1];
  if (field_param_ && offset.estimate_field) {
    offset.field_rows_px = field_param_[0];
    offset.field_columns_px = field_param_[1];
  }
}

BundleSummary BundleRun::Run() {
  BundleSummary summary;
  LoadParameters();
  SelectObservations();
  AnchorLandmarks();
  summary.num_rejected_input =
      static_cast<int>(std::count(new_outlier_.begin(), new_outlier_.end(), static_cast<char>(1)));

  bool ok = Solve(options_.max_iterations, &summary);
  // After a solve cut short by the time budget the estimate may be far from converged, and the
  // chi-square gate would flag good observations; then no further culling is done.
  for (int round = 0; ok && !summary.hit_time_limit && round < options_.outlier_rounds; ++round) {
    const int culled = Cull();
    summary.num_new_outliers += culled;
    if (culled == 0 || options_.refine_iterations_after_culling <= 0) break;
    ok = Solve(options_.refine_iterations_after_culling, &summary);
  }
  if (ok) {
    // Flags always describe the returned solution, also after the last re-solve. The block
    // bookkeeping of the last Solve() stays valid: culling only removes observations, and a
    // landmark that lost them all is simply not changed by WriteBack() any more than by Solve().
    if (!summary.hit_time_limit) summary.num_new_outliers += Cull();
    summary.num_observations_used = static_cast<int>(active_.size());
    WriteBack();
    MeasureProfiles();
    summary.usable = true;
    if (summary.message.empty()) summary.message = "ok";
  }
  return summary;
}

}  // namespace

BundleSummary SolveBundle(const StereoCamera& camera, const BundleOptions& options,
                          const BundleSolveSettings& settings, WindowProblem* problem) {
  const auto start = std::chrono::steady_clock::now();
  BundleRun run(camera, options, settings, problem);
  BundleSummary summary = run.Run();
  summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace stereovo
