#include "core/geometry/camera.h"

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

TEST(StereoCamera, ProjectionRoundTrip) {
  StereoCamera cam;
  cam.fx = 700;
  cam.fy = 710;
  cam.cx = 600;
  cam.cy = 180;
  cam.baseline = 0.54;
  cam.width = 1241;
  cam.height = 376;
  const Eigen::Vector3d p(1.5, -0.3, 12.0);
  const Eigen::Vector3d uvu = cam.ProjectStereo(p);
  EXPECT_NEAR(uvu.x() - uvu.z(), cam.fx * cam.baseline / p.z(), 1e-12);
  const Eigen::Vector3d back = cam.Triangulate(uvu.x(), uvu.y(), uvu.x() - uvu.z());
  EXPECT_LT((back - p).norm(), 1e-9);
  cam.cx = 2000;
  EXPECT_THROW(cam.Validate("test"), InputError);
}

}  // namespace
}  // namespace stereovo
