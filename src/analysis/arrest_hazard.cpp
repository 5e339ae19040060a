#include "analysis/arrest_hazard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "analysis/golden.hpp"

namespace sedonset {

namespace {

/// One level: Θ, its arrests d, and the logs of its arrests' times at risk.
struct Level {
  double theta = 0.0;
  int arrests = 0;
  std::vector<double> tau;  ///< every member's time at risk (arrested or censored)
  double sum_log_arrest = 0.0;
};

double exposure(const Level& l, double k) {
  double e = 0.0;
  for (double t : l.tau)
    if (t > 0.0) e += std::pow(t, k);
  return e;
}

/// The log-linear fit at fixed k: β = (k A, k b) by Newton (Θ centred), its covariance,
/// and the log-likelihood; false when Newton does not converge.
struct AtShape {
  bool ok = false;
  double beta0 = 0.0, beta1 = 0.0, v00 = 0.0, v01 = 0.0, v11 = 0.0, ll = 0.0;
};

AtShape fit_at(const std::vector<Level>& levels, double k) {
  AtShape r;
  std::vector<double> E(levels.size());
  double x0 = 0.0, d_total = 0.0, e_total = 0.0, sum_log = 0.0;
  for (std::size_t g = 0; g < levels.size(); ++g) {
    E[g] = exposure(levels[g], k);
    x0 += levels[g].theta;
    d_total += levels[g].arrests, e_total += E[g], sum_log += levels[g].sum_log_arrest;
  }
  x0 /= static_cast<double>(levels.size());
  double a = std::log(d_total / e_total), b = 0.0;  // centred: η = a + b (Θ − x0)
  double haa = 0.0, hab = 0.0, hbb = 0.0;
  for (int it = 0; it < 200; ++it) {
    double ga = 0.0, gb = 0.0;
    haa = hab = hbb = 0.0;
    for (std::size_t g = 0; g < levels.size(); ++g) {
      const double x = levels[g].theta - x0, mu = E[g] * std::exp(a + b * x);
      ga += levels[g].arrests - mu, gb += x * (levels[g].arrests - mu);
      haa += mu, hab += x * mu, hbb += x * x * mu;
    }
    const double det = haa * hbb - hab * hab;
    if (!(det > 0.0)) return r;
    const double da = (hbb * ga - hab * gb) / det, db = (haa * gb - hab * ga) / det;
    a += da, b += db;
    if (!std::isfinite(a) || !std::isfinite(b) || std::abs(b) > 1e8) return r;
    if (std::abs(da) < 1e-12 && std::abs(db) < 1e-12 * std::max(1.0, std::abs(b))) {
      r.ok = true;
      break;
    }
  }
  if (!r.ok) return r;
  const double det = haa * hbb - hab * hab;
  const double vaa = hbb / det, vab = -hab / det, vbb = haa / det;
  // Back from the centred parameters: β0 = a − b x0.
  r.beta0 = a - b * x0, r.beta1 = b;
  r.v00 = vaa - 2.0 * x0 * vab + x0 * x0 * vbb, r.v01 = vab - x0 * vbb, r.v11 = vbb;
  r.ll = d_total * std::log(k) + (k - 1.0) * sum_log;
  for (std::size_t g = 0; g < levels.size(); ++g) {
    const double eta = r.beta0 + r.beta1 * levels[g].theta;
    r.ll += levels[g].arrests * eta - E[g] * std::exp(eta);
  }
  return r;
}

/// One rate per level at fixed k (the saturated model of the deviance): λ_g^k = d_g/E_g.
double saturated_ll(const std::vector<Level>& levels, double k) {
  double ll = 0.0;
  for (const Level& l : levels) {
    if (l.arrests == 0) continue;  // its rate → 0: nothing
    const double d = l.arrests;
    ll += d * std::log(k) + d * std::log(d / exposure(l, k)) + (k - 1.0) * l.sum_log_arrest - d;
  }
  return ll;
}

/// ln Γ(a) Q(a, x): the regularized upper incomplete gamma by its series (x < a + 1) or
/// its continued fraction (Numerical Recipes §6.2).
double gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double gln = std::lgamma(a);
  if (x < a + 1.0) {
    double ap = a, sum = 1.0 / a, del = sum;
    for (int n = 0; n < 500 && std::abs(del) > std::abs(sum) * 1e-15; ++n) ap += 1.0, del *= x / ap, sum += del;
    return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - gln) * h;
}

}  // namespace

double chi2_upper(double x, int dof) { return dof <= 0 ? 1.0 : gamma_q(0.5 * dof, 0.5 * x); }

ArrestHazardFit fit_arrest_hazard(const std::vector<ArrestObservation>& obs, double delay) {
  ArrestHazardFit f;
  f.delay = delay;
  std::map<double, Level> by_theta;
  double first_arrest = std::numeric_limits<double>::infinity();
  for (const ArrestObservation& o : obs) {
    Level& l = by_theta[o.theta];
    l.theta = o.theta;
    l.tau.push_back(o.time - delay);
    if (o.arrested) {
      ++l.arrests;
      first_arrest = std::min(first_arrest, o.time);
      if (o.time > delay) l.sum_log_arrest += std::log(o.time - delay);
    }
  }
  std::vector<Level> levels;
  int with_arrests = 0;
  for (auto& [theta, l] : by_theta) {
    levels.push_back(l);
    f.members += static_cast<int>(l.tau.size());
    f.arrests += l.arrests;
    with_arrests += l.arrests > 0 ? 1 : 0;
  }
  f.levels = static_cast<int>(levels.size());
  if (first_arrest <= delay) {
    f.why = "a member arrested within the settling delay (every bed of such a level stops while it settles)";
    return f;
  }
  if (f.arrests < 5 || with_arrests < 2) {
    f.why = "too few arrests to fit a rate (fewer than 5, or all on one level)";
    return f;
  }
  double best = 0.0;
  const auto profile = [&](double u) {
    const AtShape r = fit_at(levels, std::exp(u));
    return r.ok ? r.ll : -std::numeric_limits<double>::infinity();
  };
  const double u = golden_max(profile, std::log(0.05), std::log(20.0), 120, &best);
  const double k = std::exp(u);
  const AtShape r = fit_at(levels, k);
  if (!r.ok) {
    f.why = "the rate's fit did not converge (the arrests all at one end of the levels)";
    return f;
  }
  f.ok = true;
  f.k = k;
  f.A = r.beta0 / k, f.b = r.beta1 / k;
  f.se_A = std::sqrt(r.v00) / k, f.se_b = std::sqrt(r.v11) / k, f.cov_Ab = r.v01 / (k * k);
  f.log_likelihood = r.ll;
  // k's error from the profile's curvature in k.
  const double h = 1e-3 * k;
  const double c2 = (fit_at(levels, k + h).ll - 2.0 * r.ll + fit_at(levels, k - h).ll) / (h * h);
  f.se_k = c2 < 0.0 ? 1.0 / std::sqrt(-c2) : std::numeric_limits<double>::infinity();
  double sat = 0.0;
  golden_max([&](double v) { return saturated_ll(levels, std::exp(v)); }, std::log(0.05), std::log(20.0), 120, &sat);
  f.deviance = std::max(0.0, 2.0 * (sat - r.ll));
  f.dof = f.levels - 2;
  f.p_value = chi2_upper(f.deviance, f.dof);
  f.rejected = f.dof > 0 && f.p_value < 0.05;
  return f;
}

ThetaAtTime theta_at_time(const ArrestHazardFit& f, double T) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!f.ok || T <= f.delay || f.b == 0.0) return {nan, nan};
  const double theta = (std::log(std::log(2.0)) / f.k - std::log(T - f.delay) - f.A) / f.b;
  const double var = (f.se_A * f.se_A + theta * theta * f.se_b * f.se_b + 2.0 * theta * f.cov_Ab) / (f.b * f.b);
  return {theta, std::sqrt(std::max(var, 0.0))};
}

}  // namespace sedonset
