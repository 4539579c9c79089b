// The synthetic EuRoC rig end to end: `stereovo synth --format euroc` renders the same flight
// through radtan and through pinhole lenses, `stereovo run` rectifies the raw images on load,
// and `stereovo eval` scores the body-frame TUM output against the layout's own data.csv. The
// lenses must cost little: ATE(radtan) <= 1.25 ATE(none) + 0.01 m, as on the 200-frame drive
// (docs/measurements.md, "EuRoC-like rig").
#include <string>

#include <gtest/gtest.h>

#include "test_support.h"

namespace stereovo {
namespace {

constexpr int kFrames = 30;

struct Outcome {
  double ate_m = 0.0;
  int lost = -1;
  double row_offset_abs_px = 1e9;
  double baseline_m = 0.0;
};

Outcome RenderRunEvaluate(const test::TempDir& dir, const std::string& distortion) {
  Outcome o;
  const std::string root = dir / distortion;
  const std::string seq = root + "/synthetic_euroc";
  const std::string bin = test::StereovoBinary();
  std::string out;
  EXPECT_EQ(test::RunShell(bin + " synth --format euroc --distortion " + distortion + " --frames " +
                               std::to_string(kFrames) + " --seed 4 --output " + root,
                           &out),
            0)
      << out;
  const std::string est = dir / (distortion + ".tum");
  const std::string report = dir / (distortion + ".json");
  EXPECT_EQ(test::RunShell(bin + " run --quiet --mode ba --frame body --format tum --sequence " +
                               seq + " --output " + est + " --report " + report,
                           &out),
            0)
      << out;
  const std::string eval_json = dir / (distortion + ".eval.json");
  EXPECT_EQ(
      test::RunShell(bin + " eval --gt " + seq + " --est " + est + " --json " + eval_json, &out), 0)
      << out;
  const nlohmann::ordered_json run = test::ReadJsonFile(report);
  const nlohmann::ordered_json eval = test::ReadJsonFile(eval_json);
  if (run.is_null() || eval.is_null()) return o;
  o.lost = run["lost_frames"].get<int>();
  o.row_offset_abs_px = run["rectification"]["row_offset"]["median_abs_px"].get<double>();
  o.baseline_m = run["rectification"]["baseline_m"].get<double>();
  EXPECT_EQ(eval["paired_by"], "time");
  EXPECT_EQ(eval["associated_poses"], kFrames);
  o.ate_m = eval["ate_rmse_m"].get<double>();
  return o;
}

TEST(EurocSyntheticRig, DistortedLensesCostLittleAfterRectification) {
  test::TempDir dir;
  const Outcome radtan = RenderRunEvaluate(dir, "radtan");
  const Outcome none = RenderRunEvaluate(dir, "none");
  for (const Outcome* o : {&radtan, &none}) {
    EXPECT_EQ(o->lost, 0);
    EXPECT_NEAR(o->baseline_m, 0.110, 0.001);
    // Exact calibration: the rectified rows agree up to the tracker's noise.
    EXPECT_LT(o->row_offset_abs_px, 0.1);
    EXPECT_LT(o->ate_m, 0.03);
  }
  EXPECT_LE(radtan.ate_m, 1.25 * none.ate_m + 0.01)
      << "radtan " << radtan.ate_m << " m, none " << none.ate_m << " m";
  std::printf("synthetic EuRoC, %d frames: ATE radtan %.4f m, none %.4f m\n", kFrames, radtan.ate_m,
              none.ate_m);
}

}  // namespace
}  // namespace stereovo
