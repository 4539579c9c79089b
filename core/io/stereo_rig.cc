#include "core/io/stereo_rig.h"

#include <cmath>
#include <cstdio>

#include "core/util/error.h"

namespace stereovo {

namespace {

std::string Number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

}  // namespace

bool ParseDistortionModel(const std::string& name, DistortionModel* model) {
  if (name == "radial-tangential" || name == "radtan" || name == "plumb_bob") {
    *model = DistortionModel::kRadtan;
  } else if (name == "equidistant" || name == "fisheye") {
    *model = DistortionModel::kEquidistant;
  } else if (name == "none") {
    *model = DistortionModel::kNone;
  } else {
    return false;
  }
  return true;
}

void CameraCalibration::Validate(const std::string& source) const {
  for (const double v : {fx, fy, cx, cy}) {
    if (!std::isfinite(v)) ThrowInputError(source, 0, "intrinsics must be finite numbers");
  }
  if (fx <= 0.0 || fy <= 0.0) {
    ThrowInputError(
        source, 0,
        "intrinsics: focal lengths must be positive, got " + Number(fx) + ", " + Number(fy));
  }
  if (width < 16 || height < 16 || width > 20000 || height > 20000) {
    ThrowInputError(source, 0,
                    "resolution " + std::to_string(width) + "x" + std::to_string(height) +
                        " is not a usable image size");
  }
  if (cx < 0.0 || cy < 0.0 || cx > width || cy > height) {
    ThrowInputError(source, 0,
                    "intrinsics: principal point (" + Number(cx) + ", " + Number(cy) +
                        ") lies outside the " + std::to_string(width) + "x" +
                        std::to_string(height) + " image");
  }
  for (const double k : coefficients) {
    if (!std::isfinite(k)) ThrowInputError(source, 0, "distortion coefficients must be finite");
  }
  const size_t n = coefficients.size();
  switch (distortion) {
    case DistortionModel::kNone:
      if (n != 0) {
        for (const double k : coefficients) {
          if (k != 0.0)
            ThrowInputError(source, 0, "distortion model none with nonzero coefficients");
        }
      }
      break;
    case DistortionModel::kRadtan:
      if (n != 4 && n != 5) {
        ThrowInputError(source, 0,
                        "radial-tangential distortion needs 4 or 5 coefficients (k1 k2 p1 p2 "
                        "[k3]), got " +
                            std::to_string(n));
      }
      break;
    case DistortionModel::kEquidistant:
      if (n != 4) {
        ThrowInputError(
            source, 0,
            "equidistant distortion needs 4 coefficients (k1 k2 k3 k4), got " + std::to_string(n));
      }
      break;
  }
  if (!(rate_hz >= 0.0) || !std::isfinite(rate_hz)) {
    ThrowInputError(source, 0, "rate_hz must be a positive number");
  }
}

void StereoRig::Validate(const std::string& source) const {
  cam0.Validate(source + " (cam0)");
  cam1.Validate(source + " (cam1)");
  if (cam0.width != cam1.width || cam0.height != cam1.height) {
    ThrowInputError(source, 0,
                    "the cameras' resolutions differ: cam0 " + std::to_string(cam0.width) + "x" +
                        std::to_string(cam0.height) + ", cam1 " + std::to_string(cam1.width) + "x" +
                        std::to_string(cam1.height));
  }
  if (cam0.rate_hz > 0.0 && cam1.rate_hz > 0.0 && cam0.rate_hz != cam1.rate_hz) {
    ThrowInputError(source, 0,
                    "the cameras' rates differ: cam0 " + Number(cam0.rate_hz) + " Hz, cam1 " +
                        Number(cam1.rate_hz) + " Hz");
  }
  const Eigen::Matrix3d R = T_cam0_cam1.linear();
  if (!T_cam0_cam1.matrix().allFinite() ||
      (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0.0) {
    ThrowInputError(source, 0, "the cam0-cam1 transform is not a rotation and a translation");
  }
  const Eigen::Vector3d t = T_cam0_cam1.translation();
  const double baseline = t.norm();
  if (!(baseline > 1e-4)) {
    ThrowInputError(source, 0,
                    "the cameras are at the same place (baseline " + Number(baseline) + " m)");
  }
  if (std::abs(t.x()) < 0.7 * baseline) {
    ThrowInputError(source, 0,
                    "the baseline (" + Number(t.x()) + ", " + Number(t.y()) + ", " + Number(t.z()) +
                        ") m is not along the cameras' x axis: only side-by-side rigs are "
                        "supported");
  }
  if (t.x() < 0.0) {
    ThrowInputError(source, 0,
                    "cam1 sits left of cam0 (baseline x = " + Number(t.x()) +
                        " m): cam0 must be the left camera; swap the two");
  }
  if (RotationAngle(R) > 0.35) {
    ThrowInputError(source, 0,
                    "the cameras' axes differ by " + Number(RotationAngle(R) * 57.29577951308232) +
                        " deg: too far apart for stereo rectification here (at most 20 deg)");
  }
}

StereoCamera PublishedCamera(const PublishedRectification& r, const std::string& source) {
  StereoCamera cam;
  cam.fx = r.P_left(0, 0);
  cam.fy = r.P_left(1, 1);
  cam.cx = r.P_left(0, 2);
  cam.cy = r.P_left(1, 2);
  // P_xx = K_rect [I | t_xx] with t_xx the camera's offset in the reference frame: the right
  // camera sits b = (t_left - t_right).x metres to the right of the left one.
  cam.baseline = r.P_left(0, 3) / r.P_left(0, 0) - r.P_right(0, 3) / r.P_right(0, 0);
  if (!(cam.baseline > 0.0)) {
    ThrowInputError(source, 0,
                    "the rectified right camera is not to the right of the left one (baseline " +
                        std::to_string(cam.baseline) + " m)");
  }
  cam.right_cx_offset = r.P_right(0, 2) - r.P_left(0, 2);
  cam.width = r.width;
  cam.height = r.height;
  cam.Validate(source);
  return cam;
}

Pose PublishedLeftToFirst(const PublishedRectification& rectification) {
  const Eigen::Matrix3d K = rectification.P_left.leftCols<3>();
  Pose T = Pose::Identity();
  T.translation() = -K.inverse() * rectification.P_left.col(3);
  return T;
}

}  // namespace stereovo
