#pragma once

#include <array>
#include <memory>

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

}  // namespace stereovo
