#include "backend/pose_graph.h"

#include <cmath>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Geometry>

#include "core/util/stage_timer.h"

namespace stereovo {
namespace {

// Residual of one edge: the translation of the measured and estimated T_a_b's difference and
// twice the vector part of its rotation's quaternion (the rotation vector for small angles),
// divided by the standard deviations.
struct RelativePoseError {
  RelativePoseError(const Pose& T_a_b, double sigma_m, double sigma_rad)
      : q_a_b(T_a_b.linear()),
        t_a_b(T_a_b.translation()),
        inv_m(1.0 / sigma_m),
        inv_rad(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* q_a_ptr, const T* t_a_ptr, const T* q_b_ptr, const T* t_b_ptr,
                  T* residual_ptr) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_a(q_a_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_a(t_a_ptr);
    const Eigen::Map<const Eigen::Quaternion<T>> q_b(q_b_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_b(t_b_ptr);
    const Eigen::Quaternion<T> q_a_inv = q_a.conjugate();
    const Eigen::Quaternion<T> q_ab = q_a_inv * q_b;
    const Eigen::Matrix<T, 3, 1> t_ab = q_a_inv * (t_b - t_a);
    const Eigen::Quaternion<T> dq = q_a_b.template cast<T>().conjugate() * q_ab;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> residual(residual_ptr);
    residual.template head<3>() = (t_ab - t_a_b.template cast<T>()) * T(inv_m);
    residual.template tail<3>() = T(2.0 * inv_rad) * dq.vec();
    return true;
  }

  Eigen::Quaterniond q_a_b;
  Eigen::Vector3d t_a_b;
  double inv_m;
  double inv_rad;
};

}  // namespace

PoseGraphSummary OptimizePoseGraph(const std::vector<PoseGraphEdge>& edges,
                                   const std::vector<bool>& fixed, double loss_scale,
                                   int max_iterations, std::vector<Pose>* T_w_c) {
  Stopwatch watch;
  PoseGraphSummary summary;
  const size_t n = T_w_c->size();
  // One array for all parameters, node after node (a quaternion x, y, z, w then a translation):
  // their memory order, which Ceres' orderings may follow, is the nodes' order on every run.
  std::vector<double> parameters(7 * n);
  auto q = [&parameters](size_t k) { return &parameters[7 * k]; };
  auto t = [&parameters](size_t k) { return &parameters[7 * k + 4]; };
  for (size_t k = 0; k < n; ++k) {
    Eigen::Map<Eigen::Quaterniond>(q(k)) = Eigen::Quaterniond((*T_w_c)[k].linear()).normalized();
    Eigen::Map<Eigen::Vector3d>(t(k)) = (*T_w_c)[k].translation();
  }

  // Declared before the problem, which refers to them until it is destroyed.
  ceres::EigenQuaternionManifold quaternion_manifold;
  // Squared for the first solve, Cauchy for the second (Reset between them).
  ceres::LossFunctionWrapper loss(new ceres::TrivialLoss, ceres::TAKE_OWNERSHIP);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const PoseGraphEdge& e : edges) {
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseError, 6, 4, 3, 4, 3>(
        new RelativePoseError(e.T_a_b, e.sigma_m, e.sigma_rad));
    const auto a = static_cast<size_t>(e.a);
    const auto b = static_cast<size_t>(e.b);
    problem.AddResidualBlock(cost, e.robust ? &loss : nullptr, q(a), t(a), q(b), t(b));
  }
  for (size_t k = 0; k < n; ++k) {
    if (!problem.HasParameterBlock(q(k))) continue;
    problem.SetManifold(q(k), &quaternion_manifold);
    if (fixed[k]) {
      problem.SetParameterBlockConstant(q(k));
      problem.SetParameterBlockConstant(t(k));
    }
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.max_num_iterations = max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary squared;
  ceres::Solve(solver, &problem, &squared);
  loss.Reset(new ceres::CauchyLoss(loss_scale), ceres::TAKE_OWNERSHIP);
  ceres::Solver::Summary robust;
  if (squared.IsSolutionUsable()) ceres::Solve(solver, &problem, &robust);

  summary.iterations = static_cast<int>(squared.iterations.size() + robust.iterations.size());
  summary.initial_cost = squared.initial_cost;
  summary.final_cost = robust.final_cost;
  bool finite = squared.IsSolutionUsable() && robust.IsSolutionUsable();
  for (const double v : parameters) finite = finite && std::isfinite(v);
  if (finite) {
    for (size_t k = 0; k < n; ++k) {
      Pose pose = Pose::Identity();
      pose.linear() = Eigen::Map<const Eigen::Quaterniond>(q(k)).normalized().toRotationMatrix();
      pose.translation() = Eigen::Map<const Eigen::Vector3d>(t(k));
      (*T_w_c)[k] = pose;
    }
  }
  summary.usable = finite;
  summary.seconds = watch.ElapsedMs() / 1000.0;
  return summary;
}

}  // namespace stereovo
