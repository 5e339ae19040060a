#include "core/asperity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/contact_law.hpp"

namespace sedonset {

namespace {

// 16-point Gauss–Legendre nodes and weights on [−1, 1] (positive half).
constexpr double kGaussX[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                               0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
constexpr double kGaussW[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
                               0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};

/// ∫ (x³ dy − y³ dx)/3 along the arc c + ρ(cos t, sin t), t from t0 to t1.
double arc_moment(const Vec<2>& c, double rho, double t0, double t1) {
  // Pieces of at most π/8: 16 Gauss points then integrate the degree-4 trigonometric
  // integrand to round-off.
  const int pieces = std::max(1, static_cast<int>(std::ceil((t1 - t0) / (kPi / 8))));
  if (pieces > 1) {
    double s = 0.0;
    for (int k = 0; k < pieces; ++k)
      s += arc_moment(c, rho, t0 + (t1 - t0) * k / pieces, t0 + (t1 - t0) * (k + 1) / pieces);
    return s;
  }
  const double mid = 0.5 * (t0 + t1), half = 0.5 * (t1 - t0);
  auto f = [&](double t) {
    const double ct = std::cos(t), st = std::sin(t);
    const double x = c[0] + rho * ct, y = c[1] + rho * st;
    return (x * x * x * rho * ct + y * y * y * rho * st) / 3.0;  // dy = ρ cos t dt, dx = −ρ sin t dt
  };
  double s = 0.0;
  for (int k = 0; k < 8; ++k) s += kGaussW[k] * (f(mid + half * kGaussX[k]) + f(mid - half * kGaussX[k]));
  return s * half;
}

/// ∫ (x dy − y dx)/2 along the same arc, in closed form.
double arc_area(const Vec<2>& c, double rho, double t0, double t1) {
  return 0.5 *
         (rho * rho * (t1 - t0) + rho * (c[0] * (std::sin(t1) - std::sin(t0)) - c[1] * (std::cos(t1) - std::cos(t0))));
}

}  // namespace

UnionMoments union_of_disks(const std::vector<Vec<2>>& centres, double rho) {
  constexpr double two_pi = 2.0 * kPi;
  UnionMoments m{0.0, 0.0};
  for (std::size_t k = 0; k < centres.size(); ++k) {
    // Angular intervals of circle k covered by the other disks, as [lo, hi] in [0, 2π).
    std::vector<std::pair<double, double>> covered;
    bool inside_duplicate = false;
    for (std::size_t o = 0; o < centres.size(); ++o) {
      if (o == k) continue;
      const Vec<2> d = centres[o] - centres[k];
      const double dist = norm(d);
      if (dist >= 2.0 * rho) continue;
      if (dist == 0.0) {  // coincident disks: the lower index keeps the boundary
        if (o < k) inside_duplicate = true;
        continue;
      }
      const double centre = std::atan2(d[1], d[0]);
      const double half = std::acos(dist / (2.0 * rho));
      double lo = std::fmod(centre - half + 2.0 * two_pi, two_pi), hi = lo + 2.0 * half;
      if (hi > two_pi) {
        covered.push_back({lo, two_pi});
        covered.push_back({0.0, hi - two_pi});
      } else {
        covered.push_back({lo, hi});
      }
    }
    if (inside_duplicate) continue;
    std::sort(covered.begin(), covered.end());
    // Walk around the circle; the gaps between covered intervals are boundary arcs.
    double t = 0.0;
    auto add_arc = [&](double t0, double t1) {
      if (t1 <= t0) return;
      m.area += arc_area(centres[k], rho, t0, t1);
      m.polar_moment += arc_moment(centres[k], rho, t0, t1);
    };
    for (const auto& [lo, hi] : covered) {
      add_arc(t, lo);
      t = std::max(t, hi);
    }
    add_arc(t, two_pi);
  }
  return m;
}

std::vector<Vec<2>> asperity_centres(int n, double a) {
  std::vector<Vec<2>> c;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * k / n;
    c.push_back(Vec<2>{{a * std::cos(t), a * std::sin(t)}});
  }
  return c;
}

ClusterShape cluster_shape(int n, double a_over_d) {
  if (n < 2 || n > 5) throw std::invalid_argument(fmt::format("grain.asperities = {}: must be 2, 3, 4 or 5", n));
  if (!(a_over_d >= 0.0 && a_over_d <= 10.0))
    throw std::invalid_argument(fmt::format("grain.a_over_d = {:g}: must be in [0, 10]", a_over_d));
  // The union of the d = 1 cluster, then scale lengths by s so that its area is π/4.
  const UnionMoments u = union_of_disks(asperity_centres(n, a_over_d), 0.5);
  const double s = std::sqrt(0.25 * kPi / u.area);
  return {n, a_over_d, s, a_over_d * s, 0.25 * kPi, u.polar_moment / u.area * s * s};
}

namespace {
/// tan of the angle between B1→P and (contact point → centre), and its cosine's sign.
double groove_ratio(int n, double a_over_d, double* cos_sign = nullptr) {
  const double phi = kPi / n, d = 1.0, a = a_over_d;
  const double s = a * std::sin(phi);
  const double h = a * std::cos(phi) + std::sqrt(d * d - s * s);
  const Vec<2> b1{{a * std::cos(phi), -s}}, p{{h, 0.0}};
  const Vec<2> force = p - b1, contact = (p + b1) * 0.5;  // outward normal: from the centre to the contact
  const double c = cross(force, contact), dt = dot(force, contact);
  if (cos_sign) *cos_sign = dt;
  return std::abs(c) / dt;
}
}  // namespace

double max_a_over_d(int n) {
  if (n < 2 || n > 5) throw std::invalid_argument(fmt::format("--n {}: must be 2, 3, 4 or 5", n));
  // Bisect for the a/d where the angle reaches 90° (cosine zero) or P stops touching both.
  const double geometric = 1.0 / std::sin(kPi / n) * (1.0 - 1e-12);
  double lo = 0.0, hi = geometric;
  double sign = 0.0;
  groove_ratio(n, hi, &sign);
  if (sign > 0.0) return hi;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    groove_ratio(n, mid, &sign);
    (sign > 0.0 ? lo : hi) = mid;
  }
  return lo;
}

double mu_eff(int n, double a_over_d) {
  const double hi = max_a_over_d(n);
  if (!(a_over_d > 0.0 && a_over_d < hi))
    throw std::invalid_argument(
        fmt::format("--a-over-d {:g}: for n = {} the groove holds only for a/d in (0, {:.6g}) (μ_eff from 0 to ∞)",
                    a_over_d, n, hi));
  return groove_ratio(n, a_over_d);
}

double a_over_d_for_mu_eff(int n, double mu) {
  const double top = max_a_over_d(n);
  if (!(mu > 0.0 && std::isfinite(mu)))
    throw std::invalid_argument(fmt::format("--mu-eff {:g}: must be in (0, ∞)", mu));
  double lo = 0.0, hi = top;
  for (int it = 0; it < 200; ++it) {  // μ_eff rises monotonically from 0 to ∞ on (0, top)
    const double mid = 0.5 * (lo + hi);
    (groove_ratio(n, mid) < mu ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace sedonset
