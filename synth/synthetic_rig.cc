#include "synth/synthetic_rig.h"

#include <cmath>

#include "core/util/error.h"

namespace stereovo {

namespace {

// A rigid transform from a row-major 3x4 [R | t] whose R is nearly orthonormal.
Pose RigidFromRows(const double (&m)[12]) {
  Pose T = PoseFromRowMajor3x4(m);
  T.linear() = NearestRotation(T.linear());
  return T;
}

}  // namespace

SyntheticRig SyntheticRig::EurocLike() {
  SyntheticRig rig;
  RadtanCamera& c0 = rig.cam0;
  c0.width = 752;
  c0.height = 480;
  c0.fx = 458.654;
  c0.fy = 457.296;
  c0.cx = 367.215;
  c0.cy = 248.375;
  c0.k1 = -0.28340811;
  c0.k2 = 0.07395907;
  c0.p1 = 0.00019359;
  c0.p2 = 1.76187114e-05;
  RadtanCamera& c1 = rig.cam1;
  c1.width = 752;
  c1.height = 480;
  c1.fx = 457.587;
  c1.fy = 456.134;
  c1.cx = 379.999;
  c1.cy = 255.238;
  c1.k1 = -0.28368365;
  c1.k2 = 0.07451284;
  c1.p1 = -0.00010473;
  c1.p2 = -3.55590700e-05;
  const double T0[12] = {0.0148655429818,  -0.999880929698,  0.00414029679422, -0.0216401454975,
                         0.999557249008,   0.0149672133247,  0.025715529948,   -0.064676986768,
                         -0.0257744366974, 0.00375618835797, 0.999660727178,   0.00981073058949};
  const double T1[12] = {0.0125552670891,  -0.999755099723, 0.0182237714554, -0.0198435579556,
                         0.999598781151,   0.0130119051815, 0.0251588363115, 0.0453689425024,
                         -0.0253898008918, 0.0179005838253, 0.999517347078,  0.00786212447038};
  rig.T_body_cam0 = RigidFromRows(T0);
  rig.T_body_cam1 = RigidFromRows(T1);
  return rig;
}

SyntheticRig SyntheticRig::WithDistortion(SyntheticDistortion distortion) const {
  SyntheticRig rig = *this;
  if (distortion == SyntheticDistortion::kNone) {
    rig.cam0 = cam0.WithoutDistortion();
    rig.cam1 = cam1.WithoutDistortion();
  }
  return rig;
}

void SyntheticRig::Validate() const {
  cam0.Validate("synthetic rig cam0");
  cam1.Validate("synthetic rig cam1");
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) {
    ThrowInputError("synthetic rig", 0, "the frame rate must be within (0, 1000] Hz");
  }
  if (!(baseline() > 1e-3)) ThrowInputError("synthetic rig", 0, "the cameras must not coincide");
}

}  // namespace stereovo
