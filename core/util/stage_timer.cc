#include "core/util/stage_timer.h"

#include <algorithm>
#include <cmath>

namespace stereovo {

double Percentile(std::vector<double> values, double pct) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(pct, 0.0, 100.0) / 100.0 * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return values[lo] * (1.0 - frac) + values[hi] * frac;
}

double StageTimes::Percentile(const std::string& stage, double pct) const {
  const auto it = samples_.find(stage);
  return it == samples_.end() ? 0.0 : stereovo::Percentile(it->second, pct);
}

}  // namespace stereovo
