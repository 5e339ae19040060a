#include "analysis/shields_fits.hpp"

#include <fmt/format.h>

#include <cmath>

namespace sedonset {

double paphitis_re_star(double r) { return 0.188 / (1.0 + r) + 0.0475 * (1.0 - 0.699 * std::exp(-0.015 * r)); }

double paphitis_d_star(double d) { return 0.273 / (1.0 + 1.2 * d) + 0.046 * (1.0 - 0.576 * std::exp(-0.02 * d)); }

// The exponent is negative; a "0.5 ×" variant in circulation is a typo (REFERENCES.md).
double soulsby_whitehouse(double d) { return 0.30 / (1.0 + 1.2 * d) + 0.055 * (1.0 - std::exp(-0.020 * d)); }

// Not the "−0.9 / exp(−17.77…)" variant, which is wrong (REFERENCES.md).
double brownlie(double re_p) {
  const double x = std::pow(re_p, -0.6);
  return 0.22 * x + 0.06 * std::pow(10.0, -7.7 * x);
}

double cao_pender_meng(double re_p) {
  if (re_p < 6.61) return 0.1414 * std::pow(re_p, -0.2306);
  if (re_p <= 282.84)
    return std::pow(1.0 + std::pow(0.0223 * re_p, 2.8358), 0.3542) / (3.0946 * std::pow(re_p, 0.6769));
  return 0.045;
}

double van_rijn(double d) {
  if (d <= 4.0) return 0.24 / d;
  if (d <= 10.0) return 0.14 * std::pow(d, -0.64);
  if (d <= 20.0) return 0.04 * std::pow(d, -0.10);
  if (d <= 150.0) return 0.013 * std::pow(d, 0.29);
  return 0.055;
}

const std::vector<ShieldsFit>& shields_fits() {
  constexpr double kAll = 1e300;
  static const std::vector<ShieldsFit> fits = {
      {"paphitis2001", "Paphitis (2001), Re* form", FitVariable::kReStar, 0.01, 1e4, false, paphitis_re_star},
      {"paphitis2001_dstar", "Paphitis (2001), D* form", FitVariable::kDStar, 0.1, 1e4, true, paphitis_d_star},
      {"soulsby1997", "Soulsby & Whitehouse (1997)", FitVariable::kDStar, 0.0, kAll, false, soulsby_whitehouse},
      {"cao2006", "Cao, Pender & Meng (2006)", FitVariable::kReP, 0.0, kAll, false, cao_pender_meng},
      {"brownlie1981", "Brownlie (1981)", FitVariable::kReP, 3.0, 9000.0, false, brownlie},
      {"vanrijn1984", "van Rijn (1984)", FitVariable::kDStar, 0.0, kAll, false, van_rijn},
  };
  return fits;
}

std::vector<CurvePoint> shields_curve(const ShieldsFit& fit, double re_min, double re_max, int points) {
  std::vector<CurvePoint> out;
  // Sample the fit's own variable over a range wide enough to cover [re_min, re_max]:
  // Re* ≈ D*/2 at small D* and Re* ≈ 0.23 D*^1.5 at large D* for every fit here.
  double lo = 0.0, hi = 0.0;
  if (fit.variable == FitVariable::kReStar) {
    lo = re_min, hi = re_max;
  } else {
    const double d_lo = 0.5 * re_min, d_hi = 20.0 * std::pow(re_max, 2.0 / 3.0) + 10.0;
    lo = fit.variable == FitVariable::kDStar ? d_lo : std::pow(d_lo, 1.5);
    hi = fit.variable == FitVariable::kDStar ? d_hi : std::pow(d_hi, 1.5);
  }
  if (!fit.range_in_re_star) lo = std::max(lo, fit.valid_lo), hi = std::min(hi, fit.valid_hi);
  if (!(lo > 0.0) || !(hi > lo)) return out;
  const int samples = 8 * points;  // dense in the variable; thinned to ~points in Re*
  double last_log_re = -1e300;
  const double step = (std::log(re_max) - std::log(re_min)) / points;
  for (int k = 0; k <= samples; ++k) {
    const double x = lo * std::pow(hi / lo, static_cast<double>(k) / samples);
    const double theta = fit.theta_c(x);
    double re = x;
    if (fit.variable == FitVariable::kDStar) re = std::sqrt(theta) * std::pow(x, 1.5);
    if (fit.variable == FitVariable::kReP) re = std::sqrt(theta) * x;  // Re_p = D*^(3/2)
    if (re < re_min || re > re_max) continue;
    if (fit.range_in_re_star && (re < fit.valid_lo || re > fit.valid_hi)) continue;
    if (std::log(re) - last_log_re < step && k != samples) continue;
    out.push_back({re, theta});
    last_log_re = std::log(re);
  }
  return out;
}

std::string shields_fits_csv(double re_min, double re_max) {
  std::string out = "fit,label,re_star,theta_c\n";
  for (const ShieldsFit& f : shields_fits())
    for (const CurvePoint& p : shields_curve(f, re_min, re_max))
      out += fmt::format("{},\"{}\",{:.8g},{:.8g}\n", f.id, f.label, p.re_star, p.theta_c);
  return out;
}

}  // namespace sedonset
