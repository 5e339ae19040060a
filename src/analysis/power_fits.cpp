#include "analysis/power_fits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/rng.hpp"

namespace sedonset {

namespace {

struct Level {
  double theta;
  std::vector<double> values;
};

std::vector<Level> group(const std::vector<LevelValue>& runs) {
  std::map<double, std::vector<double>> by;
  for (const LevelValue& r : runs)
    if (std::isfinite(r.value)) by[r.theta].push_back(r.value);
  std::vector<Level> out;
  for (auto& [t, v] : by) out.push_back({t, std::move(v)});
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

/// Least squares y = a + b x; returns the residual sum of squares.
double line_fit(const std::vector<double>& x, const std::vector<double>& y, double& a, double& b) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double det = n * sxx - sx * sx;
  if (!(std::abs(det) > 1e-300)) return std::numeric_limits<double>::infinity();
  b = (n * sxy - sx * sy) / det;
  a = (sy - b * sx) / n;
  double ssr = 0;
  for (std::size_t i = 0; i < x.size(); ++i) ssr += (y[i] - a - b * x[i]) * (y[i] - a - b * x[i]);
  return ssr;
}

/// Minimises f over u in [lo, hi] (log-spaced grid, then golden section in log u).
template <class F>
double minimise_log(F&& f, double lo, double hi, int grid, double& best_f, bool& at_edge) {
  double best_u = lo;
  best_f = std::numeric_limits<double>::infinity();
  int best_k = 0;
  for (int k = 0; k <= grid; ++k) {
    const double u = lo * std::pow(hi / lo, static_cast<double>(k) / grid);
    const double v = f(u);
    if (v < best_f) best_f = v, best_u = u, best_k = k;
  }
  at_edge = best_k == 0 || best_k == grid;
  double a = std::log(lo * std::pow(hi / lo, static_cast<double>(std::max(best_k - 1, 0)) / grid));
  double b = std::log(lo * std::pow(hi / lo, static_cast<double>(std::min(best_k + 1, grid)) / grid));
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(std::exp(c)), fd = f(std::exp(d));
  for (int it = 0; it < 60; ++it) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(std::exp(c));
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(std::exp(d));
    }
  }
  const double u = std::exp(0.5 * (a + b)), fu = f(u);
  if (fu < best_f) best_f = fu, best_u = u;
  return best_u;
}

struct FluxPoint {
  double theta_c, beta, log_a;
  bool ok, at_edge;
};

FluxPoint flux_point(const std::vector<double>& theta, const std::vector<double>& q) {
  const double tmin = *std::min_element(theta.begin(), theta.end());
  std::vector<double> y(q.size()), x(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) y[i] = std::log(q[i]);
  double a = 0, b = 0;
  auto ssr = [&](double u) {  // u = min Θ − Θc
    const double tc = tmin - u;
    for (std::size_t i = 0; i < theta.size(); ++i) x[i] = std::log(theta[i] - tc);
    return line_fit(x, y, a, b);
  };
  double f = 0;
  bool edge = false;
  const double u = minimise_log(ssr, 1e-5 * tmin, tmin * (1.0 - 1e-9), 300, f, edge);
  ssr(u);
  return {tmin - u, b, a, std::isfinite(f) && b > 0.0, edge};
}

struct StopPoint {
  double theta_c, gamma, amp, offset;
  bool ok, at_edge;
};

StopPoint stop_point(const std::vector<double>& theta, const std::vector<double>& ts) {
  const double tmax = *std::max_element(theta.begin(), theta.end());
  std::vector<double> x(ts.size());
  double a = 0, b = 0;
  // For fixed (Θc, γ): t = t_s0 + A x with x = (Θc − Θ)^(−γ), linear in (t_s0, A).
  auto ssr_g = [&](double tc, double gamma) {
    for (std::size_t i = 0; i < theta.size(); ++i) x[i] = std::pow(tc - theta[i], -gamma);
    const double r = line_fit(x, ts, a, b);
    return b > 0.0 ? r : std::numeric_limits<double>::infinity();
  };
  bool edge_g = false;
  auto best_gamma = [&](double tc, double& f) {
    return minimise_log([&](double g) { return ssr_g(tc, g); }, 0.1, 10.0, 40, f, edge_g);
  };
  auto profile = [&](double u) {
    double f = 0;
    best_gamma(tmax + u, f);
    return f;
  };
  double f = 0;
  bool edge = false;
  const double u = minimise_log(profile, 1e-5 * tmax, tmax, 60, f, edge);
  double fg = 0;
  const double gamma = best_gamma(tmax + u, fg);
  ssr_g(tmax + u, gamma);
  return {tmax + u, gamma, b, a, std::isfinite(f), edge || edge_g};
}

template <class Point, class Fit>
PowerFit fit_with_bootstrap(const std::vector<Level>& levels, int bootstrap, std::uint64_t seed, Fit&& fit) {
  std::vector<double> theta, value;
  for (const Level& l : levels) theta.push_back(l.theta), value.push_back(mean(l.values));
  const Point best = fit(theta, value);
  PowerFit out;
  out.levels = static_cast<int>(levels.size());
  if (!best.ok) {
    out.why = "no fit with a positive amplitude and exponent";
    return out;
  }
  if (best.at_edge) {
    out.why = "the best Θc lies at the edge of the search range: the data do not pin it";
    return out;
  }
  out.ok = true;
  out.theta_c = best.theta_c;
  Rng rng(seed);
  double s = 0, ss = 0;
  int n = 0;
  for (int b = 0; b < bootstrap; ++b) {
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const auto& v = levels[k].values;
      double sum = 0;
      for (std::size_t i = 0; i < v.size(); ++i) sum += v[rng.below(v.size())];
      value[k] = sum / static_cast<double>(v.size());
    }
    const Point p = fit(theta, value);
    if (!p.ok) continue;
    s += p.theta_c, ss += p.theta_c * p.theta_c, ++n;
  }
  out.theta_c_err = n > 1 ? std::sqrt(std::max(0.0, (ss - s * s / n) / (n - 1))) : 0.0;
  if constexpr (std::is_same_v<Point, FluxPoint>) {
    out.exponent = best.beta;
    out.amplitude = std::exp(best.log_a);
  } else {
    out.exponent = best.gamma;
    out.amplitude = best.amp;
    out.offset = best.offset;
  }
  return out;
}

}  // namespace

PowerFit fit_flux_vanishing(const std::vector<LevelValue>& runs, int bootstrap, std::uint64_t seed) {
  std::vector<LevelValue> positive;
  for (const LevelValue& r : runs)
    if (r.value > 0.0) positive.push_back(r);
  const std::vector<Level> levels = group(positive);
  if (levels.size() < 4) {
    PowerFit f;
    f.levels = static_cast<int>(levels.size());
    f.why = "fewer than 4 mobile levels (study.fit_levels adds levels for the fits)";
    return f;
  }
  return fit_with_bootstrap<FluxPoint>(levels, bootstrap, seed, flux_point);
}

PowerFit fit_stopping_divergence(const std::vector<LevelValue>& runs, int bootstrap, std::uint64_t seed) {
  const std::vector<Level> levels = group(runs);
  if (levels.size() < 5) {
    PowerFit f;
    f.levels = static_cast<int>(levels.size());
    f.why = "fewer than 5 static levels (study.fit_levels adds levels for the fits)";
    return f;
  }
  return fit_with_bootstrap<StopPoint>(levels, bootstrap, seed, stop_point);
}

}  // namespace sedonset
