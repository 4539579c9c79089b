#include "backend/robust_loss.h"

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

}  // namespace stereovo
