// StereoRectifier: rectified rows agree, disparity gives depth, the raw-to-rectified rotation.
#include "core/io/stereo_rectifier.h"

#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace stereovo {
namespace {

// An EuRoC-like rig: 752x480, radtan lenses, 11 cm baseline, the cameras turned by about a
// degree against each other.
StereoRig EurocLikeRig() {
  StereoRig rig;
  rig.cam0 = {458.654,
              457.296,
              367.215,
              248.375,
              DistortionModel::kRadtan,
              {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05},
              752,
              480,
              20.0};
  rig.cam1 = {457.587,
              456.134,
              379.999,
              255.238,
              DistortionModel::kRadtan,
              {-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05},
              752,
              480,
              20.0};
  rig.T_cam0_cam1.linear() = ExpSO3(Eigen::Vector3d(0.004, -0.012, 0.002));
  rig.T_cam0_cam1.translation() = Eigen::Vector3d(0.1100, -0.0004, 0.0006);
  return rig;
}

// Pixel of camera `cam` (raw, distorted) seeing point p given in cam0 coordinates.
cv::Point2d ProjectRaw(const StereoRig& rig, int cam, const Eigen::Vector3d& p0) {
  const CameraCalibration& c = cam == 0 ? rig.cam0 : rig.cam1;
  const Eigen::Vector3d p = cam == 0 ? p0 : Eigen::Vector3d(rig.T_cam0_cam1.inverse() * p0);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D(c.coefficients, true);
  std::vector<cv::Point3d> in{{p.x(), p.y(), p.z()}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D.reshape(1, 1), out);
  return out[0];
}

TEST(StereoRectifier, RectifiedRowsAgreeAndDisparityGivesDepth) {
  const StereoRig rig = EurocLikeRig();
  const StereoRectifier rectifier(rig, "test rig");
  const StereoCamera& cam = rectifier.camera();
  EXPECT_NEAR(cam.baseline, rig.T_cam0_cam1.translation().norm(), 1e-9);
  EXPECT_EQ(cam.fx, cam.fy);
  EXPECT_EQ(cam.width, 752);
  EXPECT_EQ(cam.height, 480);
  // The rotation is a small one: the rectified camera looks where cam0 does, to a degree.
  EXPECT_LT(RotationAngle(rectifier.T_cam0_rect().linear()), 0.02);
  EXPECT_EQ(rectifier.T_cam0_rect().translation(), Eigen::Vector3d::Zero());

  // The rectified images are inverse maps; check them through their tables by remapping a
  // pair of images that mark single points.
  const Pose T_rect_cam0 = rectifier.T_cam0_rect().inverse();
  int checked = 0;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.3, -0.2, 2.0), Eigen::Vector3d(-1.0, 0.5, 4.0),
        Eigen::Vector3d(0.0, 0.0, 8.0), Eigen::Vector3d(1.5, 1.0, 3.0)}) {
    const cv::Point2d raw0 = ProjectRaw(rig, 0, p);
    const cv::Point2d raw1 = ProjectRaw(rig, 1, p);
    cv::Mat left = cv::Mat::zeros(480, 752, CV_8UC1), right = left.clone();
    // A small bright blob around each raw projection (bilinear remap blurs it symmetrically).
    cv::circle(left, cv::Point(cvRound(raw0.x * 16), cvRound(raw0.y * 16)), 3 * 16, 255, -1,
               cv::LINE_AA, 4);
    cv::circle(right, cv::Point(cvRound(raw1.x * 16), cvRound(raw1.y * 16)), 3 * 16, 255, -1,
               cv::LINE_AA, 4);
    cv::Mat rl, rr;
    rectifier.Rectify(left, right, &rl, &rr);
    const cv::Moments ml = cv::moments(rl), mr = cv::moments(rr);
    ASSERT_GT(ml.m00, 0.0);
    ASSERT_GT(mr.m00, 0.0);
    const double ul = ml.m10 / ml.m00, vl = ml.m01 / ml.m00;
    const double ur = mr.m10 / mr.m00, vr = mr.m01 / mr.m00;
    // Same row in both rectified images, and z = f b / d of the point in the rectified frame
    // (to 0.1 px: the lens bends the blob, so its centroid is not exactly its centre's image).
    EXPECT_NEAR(vl, vr, 0.1) << p.transpose();
    const Eigen::Vector3d pr = T_rect_cam0 * p;
    EXPECT_NEAR(ul - ur, cam.fx * cam.baseline / pr.z(), 0.1) << p.transpose();
    const Eigen::Vector2d expected = cam.Project(pr);
    EXPECT_NEAR(ul, expected.x(), 0.1);
    EXPECT_NEAR(vl, expected.y(), 0.1);
    const Eigen::Vector2d mapped = rectifier.RectifyLeftPoint(raw0.x, raw0.y);
    EXPECT_NEAR(mapped.x(), expected.x(), 0.01);
    EXPECT_NEAR(mapped.y(), expected.y(), 0.01);
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// Near the corners the lens bends most (EuRoC cam0, k1 = -0.28): five fixed-point iterations,
// cv::undistortPoints' default, leave up to 0.29 px there (at (76, 0)). Every rectified point of
// the image's border must re-distort onto the raw pixel it came from.
TEST(StereoRectifier, BorderPointsRedistortOntoTheRawPixel) {
  const StereoRig rig = EurocLikeRig();
  const StereoRectifier rectifier(rig, "test rig");
  const StereoCamera& cam = rectifier.camera();
  const double right = rig.cam0.width - 1.0, bottom = rig.cam0.height - 1.0;
  std::vector<cv::Point2d> border = {{right, 0.0}, {0.0, bottom}, {right, bottom}};
  for (double u = 0.0; u < right; u += 4.0) {
    border.emplace_back(u, 0.0);
    border.emplace_back(u, bottom);
  }
  for (double v = 4.0; v < bottom; v += 4.0) {
    border.emplace_back(0.0, v);
    border.emplace_back(right, v);
  }
  double worst_px = 0.0;
  cv::Point2d worst_at;
  for (const cv::Point2d& raw : border) {
    const Eigen::Vector2d rectified = rectifier.RectifyLeftPoint(raw.x, raw.y);
    // The ray of the rectified pixel, in cam0 coordinates, through cam0's lens.
    const Eigen::Vector3d ray =
        rectifier.T_cam0_rect() * cam.BackProject(rectified.x(), rectified.y(), 1.0);
    const double error_px = cv::norm(ProjectRaw(rig, 0, ray) - raw);
    if (error_px > worst_px) {
      worst_px = error_px;
      worst_at = raw;
    }
  }
  EXPECT_LT(worst_px, 1e-3) << "at raw pixel " << worst_at;
}

TEST(StereoRectifier, AlignedPinholePairIsLeftAlone) {
  StereoRig rig;
  rig.cam0 = {500.0, 500.0, 320.0, 240.0, DistortionModel::kNone, {}, 640, 480, 0.0};
  rig.cam1 = rig.cam0;
  rig.T_cam0_cam1.translation() = Eigen::Vector3d(0.2, 0.0, 0.0);
  const StereoRectifier rectifier(rig, "test rig");
  EXPECT_NEAR(rectifier.camera().fx, 500.0, 1e-9);
  EXPECT_NEAR(rectifier.camera().cx, 320.0, 1e-9);
  EXPECT_NEAR(rectifier.camera().cy, 240.0, 1e-9);
  EXPECT_NEAR(rectifier.camera().baseline, 0.2, 1e-12);
  EXPECT_NEAR(RotationAngle(rectifier.T_cam0_rect().linear()), 0.0, 1e-12);
}

TEST(StereoRectifier, EquidistantLensesAreRectifiedToo) {
  StereoRig rig = EurocLikeRig();
  for (CameraCalibration* c : {&rig.cam0, &rig.cam1}) {
    c->distortion = DistortionModel::kEquidistant;
    c->coefficients = {-0.01, 0.002, -0.0005, 0.0001};
  }
  const StereoRectifier rectifier(rig, "fisheye rig");
  EXPECT_GT(rectifier.camera().fx, 100.0);
  EXPECT_NEAR(rectifier.camera().baseline, rig.T_cam0_cam1.translation().norm(), 1e-9);
}

TEST(StereoRectifier, RejectsUnusableRigs) {
  auto message = [](const StereoRig& rig) -> std::string {
    try {
      StereoRectifier r(rig, "rig.yaml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  StereoRig swapped = EurocLikeRig();
  swapped.T_cam0_cam1.translation().x() = -0.11;
  EXPECT_NE(message(swapped).find("left of cam0"), std::string::npos) << message(swapped);
  StereoRig vertical = EurocLikeRig();
  vertical.T_cam0_cam1.translation() = Eigen::Vector3d(0.0, 0.11, 0.0);
  EXPECT_NE(message(vertical).find("side-by-side"), std::string::npos) << message(vertical);
  StereoRig sizes = EurocLikeRig();
  sizes.cam1.width = 640;
  EXPECT_NE(message(sizes).find("resolutions differ"), std::string::npos) << message(sizes);
  StereoRig rates = EurocLikeRig();
  rates.cam1.rate_hz = 10.0;
  EXPECT_NE(message(rates).find("rates differ"), std::string::npos) << message(rates);
  StereoRig coefficients = EurocLikeRig();
  coefficients.cam0.coefficients.resize(3);
  EXPECT_NE(message(coefficients).find("4 or 5 coefficients"), std::string::npos);
  StereoRig mixed = EurocLikeRig();
  mixed.cam1.distortion = DistortionModel::kEquidistant;
  EXPECT_NE(message(mixed).find("one model"), std::string::npos) << message(mixed);
}

}  // namespace
}  // namespace stereovo
