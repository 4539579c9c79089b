#pragma once

#include <memory>
#include <string>

namespace ceres {
class LossFunction;
}

namespace stereovo {

// The robust loss names accepted by the backend options.
bool IsKnownLossName(const std::string& name);  // "huber", "cauchy" or "none"

// A loss on squared whitened residuals: `scale` is in sigma units (the residual norm at which
// the loss stops being quadratic). Returns nullptr for "none" (plain least squares).
// Throws std::invalid_argument for an unknown name; Validate() the options first.
std::unique_ptr<ceres::LossFunction> MakeLossFunction(const std::string& name, double scale);

}  // namespace stereovo
