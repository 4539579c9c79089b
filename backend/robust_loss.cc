#include "backend/robust_loss.h"

#include <cmath>
#include <stdexcept>

#include <ceres/loss_function.h>

namespace stereovo {

bool IsKnownLossName(const std::string& name) {
  return name == "huber" || name == "cauchy" || name == "none";
}

std::unique_ptr<ceres::LossFunction> MakeLossFunction(const std::string& name, double scale) {
  if (name == "huber") return std::make_unique<ceres::HuberLoss>(scale);
  if (name == "cauchy") return std::make_unique<ceres::CauchyLoss>(scale);
  if (name == "none") return nullptr;
  throw std::invalid_argument("unknown robust loss '" + name + "'");
}

double RobustWeight(const std::string& name, double scale, double squared_norm) {
  const double b = scale * scale;
  if (name == "huber") {
    // rho(s) = s for s <= b, 2 sqrt(b s) - b beyond: rho'(s) = sqrt(b / s).
    return squared_norm <= b ? 1.0 : std::sqrt(b / squared_norm);
  }
  if (name == "cauchy") return 1.0 / (1.0 + squared_norm / b);  // rho(s) = b log(1 + s / b)
  return 1.0;
}

double RobustRho(const std::string& name, double scale, double squared_norm) {
  const double b = scale * scale;
  if (name == "huber") {
    return squared_norm <= b ? squared_norm : 2.0 * std::sqrt(b * squared_norm) - b;
  }
  if (name == "cauchy") return b * std::log1p(squared_norm / b);
  return squared_norm;
}

}  // namespace stereovo
