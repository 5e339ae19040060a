#include "protocol/onset.hpp"

#include <cmath>

namespace sedonset {

std::string to_string(OnsetStatus s) {
  switch (s) {
    case OnsetStatus::kMobilised:
      return "mobilised";
    case OnsetStatus::kStatic:
      return "static";
    case OnsetStatus::kFailed:
      return "failed";
    case OnsetStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

double mobilisation_time(const std::vector<double>& t, const std::vector<double>& q, double t_hold, double steady_from,
                         double fraction, double* steady_mean) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= steady_from) sum += q[k], ++count;
  const double mean = count > 0 ? sum / count : NAN;
  if (steady_mean) *steady_mean = mean;
  if (!(mean > 0.0)) return NAN;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_hold && q[k] >= fraction * mean) return t[k] - t_hold;
  return NAN;
}

std::vector<double> ramp_levels(const OnsetSettings& s) {
  std::vector<double> out;
  const double start = s.theta_start > 0.0 ? s.theta_start : s.theta_prep;
  // Θ_k = Θ_start (1 + step)^k, computed from k (no accumulated round-off).
  for (int k = 0;; ++k) {
    const double theta = start * std::pow(1.0 + s.step, k);
    if (theta > s.theta_max * (1.0 + 1e-12)) break;
    out.push_back(theta);
  }
  return out;
}

}  // namespace sedonset
