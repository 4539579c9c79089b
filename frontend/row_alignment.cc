#include "frontend/row_alignment.h"

#include <cmath>
#include <vector>

namespace stereovo {
namespace {

constexpr double kMinGradientEnergy = 1.0;  // per pixel, (grey levels / px)^2
constexpr double kStepTolerancePx = 1e-3;

// Any interpolator low-passes a patch by an amount that depends on the fractional shift, which
// biases an alignment towards the shifts it smooths most (with both patches interpolated at
// +-s/2, linear and cubic interpolation left +-0.05 px towards half pixels on waves of 3 to 12 px;
// Lanczos-3 0.01 px, and 0.003 px with the left patch at its pixel as here;
// tests/frontend/row_alignment_test.cc).
constexpr int kTaps = 3;  // Lanczos-3: 2 * kTaps samples

// sinc(x) sinc(x / 3) and its derivative.
void Lanczos(double x, double* k, double* dk) {
  if (std::abs(x) < 1e-9) {
    *k = 1.0;
    *dk = 0.0;
    return;
  }
  const double px = M_PI * x, px3 = px / kTaps;
  const double s1 = std::sin(px), c1 = std::cos(px), s3 = std::sin(px3), c3 = std::cos(px3);
  const double f = s1 / px, g = s3 / px3;
  const double df = M_PI * (c1 * px - s1) / (px * px);
  const double dg = M_PI / kTaps * (c3 * px3 - s3) / (px3 * px3);
  *k = f * g;
  *dk = df * g + f * dg;
}

// Samples the (2r+1)^2 patch centred on (u, v) with u real, mean removed, and (unless
// `gradients` is null) its derivative along u, mean removed; false when it leaves the image.
bool SamplePatch(const cv::Mat& image, double u, int v, int r, std::vector<double>* values,
                 std::vector<double>* gradients) {
  const double floor_u = std::floor(u);
  const int x0 = static_cast<int>(floor_u);
  const double a = u - floor_u;
  if (v - r < 0 || v + r >= image.rows || x0 - r + 1 - kTaps < 0 || x0 + r + kTaps >= image.cols) {
    return false;
  }
  // The same fractional position for every pixel of the patch: one set of weights. They are
  // normalised (a Lanczos kernel's samples do not sum to exactly 1), and the derivative weights
  // are those of the normalised ratio.
  double k[2 * kTaps], dk[2 * kTaps], sum_k = 0.0, sum_dk = 0.0;
  for (int i = 0; i < 2 * kTaps; ++i) {
    Lanczos(a - (i + 1 - kTaps), &k[i], &dk[i]);
    sum_k += k[i];
    sum_dk += dk[i];
  }
  for (int i = 0; i < 2 * kTaps; ++i) {
    dk[i] = (dk[i] * sum_k - k[i] * sum_dk) / (sum_k * sum_k);
    k[i] /= sum_k;
  }
  values->clear();
  if (gradients) gradients->clear();
  double mean_v = 0.0, mean_g = 0.0;
  for (int dy = -r; dy <= r; ++dy) {
    const uchar* p = image.ptr<uchar>(v + dy);
    for (int dx = -r; dx <= r; ++dx) {
      const uchar* q = p + x0 + dx + 1 - kTaps;
      double value = 0.0;
      for (int i = 0; i < 2 * kTaps; ++i) value += k[i] * q[i];
      values->push_back(value);
      mean_v += value;
      if (!gradients) continue;
      double gradient = 0.0;
      for (int i = 0; i < 2 * kTaps; ++i) gradient += dk[i] * q[i];
      gradients->push_back(gradient);
      mean_g += gradient;
    }
  }
  const double n = static_cast<double>(values->size());
  for (double& x : *values) x -= mean_v / n;  // robust to a gain offset between the cameras
  if (gradients) {
    for (double& g : *gradients) g -= mean_g / n;
  }
  return true;
}

}  // namespace

bool AlignAlongRow(const cv::Mat& left, const cv::Mat& right, int u_left, int v,
                   const RowAlignmentOptions& options, float* u_right) {
  CV_Assert(left.type() == CV_8UC1 && right.type() == CV_8UC1);
  const double start = *u_right;
  if (!std::isfinite(start)) return false;
  const double base = std::round(start);
  // The left pixel u_left is matched with right column base + s.
  double s = start - base;
  const int r = options.patch_radius;
  std::vector<double> lv, lg, rv;
  // Inverse compositional: the left patch and its gradient stay at the integer pixel, so the
  // Gauss-Newton normal equation is the same every iteration; only the right patch is
  // resampled. e_i = R_i(s) - L_i, step = -sum(gL_i e_i) / sum(gL_i^2).
  if (!SamplePatch(left, u_left, v, r, &lv, &lg)) return false;
  double jtj = 0.0;
  for (double g : lg) jtj += g * g;
  if (!(jtj > kMinGradientEnergy * static_cast<double>(lv.size()))) return false;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (!SamplePatch(right, base + s, v, r, &rv, nullptr)) return false;
    double gte = 0.0;
    for (size_t i = 0; i < lv.size(); ++i) gte += lg[i] * (rv[i] - lv[i]);
    const double step = -gte / jtj;
    s += step;
    if (!(std::abs(base + s - start) <= options.max_shift_px)) return false;
    if (std::abs(step) < kStepTolerancePx) break;
  }
  *u_right = static_cast<float>(base + s);
  return true;
}

}  // namespace stereovo
