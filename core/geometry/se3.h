#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stereovo {

// Rigid transform. Throughout the project `T_a_b` maps points from frame b into frame a.
using Pose = Eigen::Isometry3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// so(3) exponential and logarithm (axis-angle vector).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& omega);
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);

// SE(3) exponential and logarithm; the tangent vector is (rho, phi): translation part first.
Pose ExpSE3(const Vector6d& xi);
Vector6d LogSE3(const Pose& T);

// Rotation angle in radians, robust near 0 and pi.
double RotationAngle(const Eigen::Matrix3d& R);

// Geodesic interpolation between poses: t = 0 gives a, t = 1 gives b (rotation by slerp,
// translation linear, which is what trajectory resampling needs).
Pose InterpolatePose(const Pose& a, const Pose& b, double t);

// Projects a nearly orthonormal matrix onto SO(3).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M);

// Builds a pose from a row-major 3x4 matrix (12 numbers).
Pose PoseFromRowMajor3x4(const double* m);

}  // namespace stereovo
