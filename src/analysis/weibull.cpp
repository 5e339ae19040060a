#include "analysis/weibull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/golden.hpp"
#include "core/rng.hpp"

namespace sedonset {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// ln mean_i exp(a·l_i), without overflow.
double log_mean_exp(const std::vector<double>& l, double a) {
  double top = -std::numeric_limits<double>::infinity();
  for (double v : l) top = std::max(top, a * v);
  double s = 0.0;
  for (double v : l) s += std::exp(a * v - top);
  return top + std::log(s / static_cast<double>(l.size()));
}

/// Logs of the excesses x = Θ_f − c per size; false if one is not positive.
bool log_excess(const std::vector<std::vector<double>>& samples, double c, std::vector<std::vector<double>>& logs) {
  logs.resize(samples.size());
  for (std::size_t g = 0; g < samples.size(); ++g) {
    logs[g].resize(samples[g].size());
    for (std::size_t i = 0; i < samples[g].size(); ++i) {
      const double x = samples[g][i] - c;
      if (!(x > 0.0)) return false;
      logs[g][i] = std::log(x);
    }
  }
  return true;
}

/// Profile log-likelihood at (c, α), the β_g eliminated:
/// L = N ln α − Σ_g n_g ln mean_g(x^α) + (α − 1) Σ ln x − N.
double profile(const std::vector<std::vector<double>>& logs, double alpha) {
  double L = 0.0;
  for (const auto& l : logs) {
    const double n = static_cast<double>(l.size());
    double sum_log = 0.0;
    for (double v : l) sum_log += v;
    L += n * std::log(alpha) - n * log_mean_exp(l, alpha) + (alpha - 1.0) * sum_log - n;
  }
  return L;
}

/// Best α at fixed c and its likelihood. L is concave in α (dL/dα = N/α + Σ ln x −
/// Σ_g n_g ⟨ln x⟩_w, d²L/dα² = −N/α² − Σ_g n_g Var_w(ln x), weights w ∝ x^α), so Newton
/// from α = 1, kept positive by halving, converges in a few steps.
double best_alpha(const std::vector<std::vector<double>>& logs, double* L) {
  double alpha = 1.0;
  for (int it = 0; it < 100; ++it) {
    double d1 = 0.0, d2 = 0.0;
    for (const auto& l : logs) {
      const double n = static_cast<double>(l.size());
      double top = -std::numeric_limits<double>::infinity();
      for (double v : l) top = std::max(top, alpha * v);
      double w = 0.0, wl = 0.0, wll = 0.0, sum_log = 0.0;
      for (double v : l) {
        const double e = std::exp(alpha * v - top);
        w += e, wl += e * v, wll += e * v * v, sum_log += v;
      }
      const double mean = wl / w, var = std::max(0.0, wll / w - mean * mean);
      d1 += n / alpha + sum_log - n * mean;
      d2 += -n / (alpha * alpha) - n * var;
    }
    double step = -d1 / d2;
    while (alpha + step <= 0.0) step *= 0.5;
    alpha += step;
    if (std::abs(step) < 1e-12 * alpha) break;
  }
  if (L) *L = profile(logs, alpha);
  return alpha;
}

double fit_slope(const std::vector<double>& sizes, const std::vector<double>& mean_excess) {
  std::vector<double> x, y;
  for (std::size_t g = 0; g < sizes.size(); ++g)
    if (mean_excess[g] > 0.0) x.push_back(std::log(sizes[g])), y.push_back(std::log(mean_excess[g]));
  if (x.size() < 2) return kNaN;
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
  mx /= static_cast<double>(x.size()), my /= static_cast<double>(x.size());
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
  return sxx > 0 ? sxy / sxx : kNaN;
}

std::vector<double> mean_excess_of(const std::vector<std::vector<double>>& samples, double c) {
  std::vector<double> m;
  for (const auto& s : samples) {
    double sum = 0.0;
    for (double v : s) sum += v;
    m.push_back(sum / static_cast<double>(s.size()) - c);
  }
  return m;
}

Interval percentile(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return {kNaN, kNaN};
  std::sort(v.begin(), v.end());
  auto at = [&](double p) {
    const double pos = p * static_cast<double>(v.size() - 1);
    const std::size_t k = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(k);
    return k + 1 < v.size() ? v[k] * (1 - f) + v[k + 1] * f : v[k];
  };
  return {at(0.025), at(0.975)};
}

}  // namespace

WeibullModel fit_weibull(const std::vector<std::vector<double>>& samples, std::optional<double> theta_c) {
  WeibullModel m;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : samples) {
    if (s.size() < 3) return m;
    for (double v : s) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (samples.empty() || !(hi > lo)) return m;
  std::vector<std::vector<double>> logs;
  auto at_c = [&](double c, double* alpha) {
    double L = -std::numeric_limits<double>::infinity();
    if (!log_excess(samples, c, logs)) return L;
    *alpha = best_alpha(logs, &L);
    return L;
  };
  double c = 0.0, alpha = 0.0, L = 0.0;
  if (theta_c) {
    c = *theta_c;
    L = at_c(c, &alpha);
    if (!std::isfinite(L)) return m;
  } else {
    // Θc below the smallest Θ_f: search u = ln(min − c) on a grid, then refine.
    const double range = hi - lo;
    const double u_lo = std::log(1e-6 * range), u_hi = std::log(std::max(lo, 2e-6 * range));
    constexpr int kGrid = 40;
    double best_u = u_lo, best_L = -std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kGrid; ++k) {
      const double u = u_lo + (u_hi - u_lo) * k / kGrid;
      double a;
      const double Lk = at_c(lo - std::exp(u), &a);
      if (Lk > best_L) best_L = Lk, best_u = u;
    }
    const double du = (u_hi - u_lo) / kGrid;
    const double u = golden_max(
        [&](double uu) {
          double a;
          return at_c(lo - std::exp(uu), &a);
        },
        std::max(u_lo, best_u - du), std::min(u_hi, best_u + du), 40);
    c = lo - std::exp(u);
    L = at_c(c, &alpha);
  }
  log_excess(samples, c, logs);
  m.alpha = alpha;
  m.theta_c = c;
  for (const auto& l : logs) m.beta.push_back(std::exp(log_mean_exp(l, alpha) / alpha));
  m.log_likelihood = L;
  m.ok = std::isfinite(L);
  return m;
}

double ks_distance(std::vector<double> s, double c, double alpha, double beta) {
  std::sort(s.begin(), s.end());
  const double n = static_cast<double>(s.size());
  double d = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double x = s[i] - c;
    const double F = x > 0 ? -std::expm1(-std::pow(x / beta, alpha)) : 0.0;
    d = std::max({d, static_cast<double>(i + 1) / n - F, F - static_cast<double>(i) / n});
  }
  return d;
}

WeibullAnalysis analyse_weibull(const std::vector<std::vector<double>>& samples, const std::vector<double>& sizes,
                                std::optional<double> theta_c, int b, std::uint64_t seed) {
  WeibullAnalysis a;
  a.bootstrap = b;
  a.fit = fit_weibull(samples, theta_c);
  if (!a.fit.ok) return a;
  const WeibullModel& f = a.fit;
  const std::size_t G = samples.size();
  a.mean_excess = mean_excess_of(samples, f.theta_c);
  a.slope = fit_slope(sizes, a.mean_excess);
  for (std::size_t g = 0; g < G; ++g) a.ks.push_back(ks_distance(samples[g], f.theta_c, f.alpha, f.beta[g]));

  // Nonparametric bootstrap: resample within each size, refit.
  Rng rng(seed);
  std::vector<double> alphas, cs, slopes;
  std::vector<std::vector<double>> betas(G);
  std::vector<std::vector<double>> draw(G);
  for (int k = 0; k < b; ++k) {
    for (std::size_t g = 0; g < G; ++g) {
      draw[g].resize(samples[g].size());
      for (double& v : draw[g]) v = samples[g][rng.below(samples[g].size())];
    }
    const WeibullModel bf = fit_weibull(draw, theta_c);
    if (!bf.ok) continue;
    alphas.push_back(bf.alpha);
    cs.push_back(bf.theta_c);
    for (std::size_t g = 0; g < G; ++g) betas[g].push_back(bf.beta[g]);
    slopes.push_back(fit_slope(sizes, mean_excess_of(draw, bf.theta_c)));
  }
  a.alpha = percentile(alphas);
  a.theta_c = theta_c ? Interval{*theta_c, *theta_c} : percentile(cs);
  for (std::size_t g = 0; g < G; ++g) a.beta.push_back(percentile(betas[g]));
  a.slope_ci = percentile(slopes);

  // Parametric bootstrap of the KS distances (parameters re-estimated on every draw).
  std::vector<int> exceed(G, 0);
  int valid = 0;
  for (int k = 0; k < b; ++k) {
    for (std::size_t g = 0; g < G; ++g) {
      draw[g].resize(samples[g].size());
      for (double& v : draw[g])
        v = weibull_quantile(rng.uniform() * (1.0 - 1e-16) + 1e-17, f.theta_c, f.alpha, f.beta[g]);
    }
    const WeibullModel bf = fit_weibull(draw, theta_c);
    if (!bf.ok) continue;
    ++valid;
    for (std::size_t g = 0; g < G; ++g)
      if (ks_distance(draw[g], bf.theta_c, bf.alpha, bf.beta[g]) >= a.ks[g]) ++exceed[g];
  }
  for (std::size_t g = 0; g < G; ++g) a.ks_p.push_back((1.0 + exceed[g]) / (1.0 + valid));
  return a;
}

}  // namespace sedonset
