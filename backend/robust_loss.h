#pragma once

#include <array>
#include <memory>
#include <string>

#include "core/util/enum_names.h"

namespace ceres {
class LossFunction;
}

namespace stereovo {

// The robust losses of the backend options.
enum class RobustLoss { kHuber, kCauchy, kNone };
constexpr std::array<EnumName<RobustLoss>, 3> EnumNames(RobustLoss) {
  return {{{RobustLoss::kHuber, "huber"},
           {RobustLoss::kCauchy, "cauchy"},
           {RobustLoss::kNone, "none"}}};
}

// A loss on squared whitened residuals: `scale` is in sigma units (the residual norm at which
// the loss stops being quadratic). Returns nullptr for kNone (plain least squares).
std::unique_ptr<ceres::LossFunction> MakeLossFunction(RobustLoss loss, double scale);

// Robust weight w(s) = rho'(s) of the same losses, for an own Gauss-Newton (iteratively
// reweighted least squares). `squared_norm` is s = |r|^2.
double RobustWeight(RobustLoss loss, double scale, double squared_norm);
// rho(s) itself, matching the Ceres losses above (rho(s) = s for kNone).
double RobustRho(RobustLoss loss, double scale, double squared_norm);

// The same by name, for pose_only_refiner.cc, which keeps its loss as a word; remove these
// with it. An unknown name counts as "none".
bool IsKnownLossName(const std::string& name);  // "huber", "cauchy" or "none"
double RobustWeight(const std::string& name, double scale, double squared_norm);
double RobustRho(const std::string& name, double scale, double squared_norm);

}  // namespace stereovo
