#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace stereovo {

// Collects per-frame durations of named pipeline stages, for the run report.
class StageTimes {
 public:
  void Add(const std::string& stage, double ms) { samples_[stage].push_back(ms); }
  // Appends every sample of `other`, stage by stage.
  void Merge(const StageTimes& other) {
    for (const auto& [stage, values] : other.samples_) {
      auto& mine = samples_[stage];
      mine.insert(mine.end(), values.begin(), values.end());
    }
  }
  // Percentile (0..100) of the stage's samples, by linear interpolation; 0 when none.
  double Percentile(const std::string& stage, double pct) const;
  const std::map<std::string, std::vector<double>>& samples() const { return samples_; }

 private:
  std::map<std::string, std::vector<double>> samples_;
};

// Measures wall time from construction.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double ElapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }
  void Restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Percentile of a sample (copied and sorted); 0 for an empty sample.
double Percentile(std::vector<double> values, double pct);

}  // namespace stereovo
