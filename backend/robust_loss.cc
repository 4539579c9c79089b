#include "backend/robust_loss.h"

#include <cmath>

#include <ceres/loss_function.h>

namespace stereovo {

std::unique_ptr<ceres::LossFunction> MakeLossFunction(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

double RobustWeight(RobustLoss loss, double scale, double squared_norm) {
  const double b = scale * scale;
  if (loss == RobustLoss::kHuber) {
    // rho(s) = s for s <= b, 2 sqrt(b s) - b beyond: rho'(s) = sqrt(b / s).
    return squared_norm <= b ? 1.0 : std::sqrt(b / squared_norm);
  }
  if (loss == RobustLoss::kCauchy) return 1.0 / (1.0 + squared_norm / b);  // b log(1 + s / b)
  return 1.0;
}

double RobustRho(RobustLoss loss, double scale, double squared_norm) {
  const double b = scale * scale;
  if (loss == RobustLoss::kHuber) {
    return squared_norm <= b ? squared_norm : 2.0 * std::sqrt(b * squared_norm) - b;
  }
  if (loss == RobustLoss::kCauchy) return b * std::log1p(squared_norm / b);
  return squared_norm;
}

namespace {

RobustLoss LossByName(const std::string& name) {
  RobustLoss loss = RobustLoss::kNone;
  FromName(name, &loss);
  return loss;
}

}  // namespace

bool IsKnownLossName(const std::string& name) {
  RobustLoss loss;
  return FromName(name, &loss);
}

double RobustWeight(const std::string& name, double scale, double squared_norm) {
  return RobustWeight(LossByName(name), scale, squared_norm);
}

double RobustRho(const std::string& name, double scale, double squared_norm) {
  return RobustRho(LossByName(name), scale, squared_norm);
}

}  // namespace stereovo
