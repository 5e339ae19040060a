#include "fluid/wall_law.hpp"

#include <algorithm>
#include <cmath>

#include "fluid/geometry.hpp"  // kPi

namespace sedonset {

namespace {
// 16-point Gauss–Legendre nodes and weights on [−1, 1] (the positive half; symmetric).
constexpr double kNode[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                             0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
constexpr double kWeight[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
                               0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
}  // namespace

double WallLaw::smooth(double z_plus) const {
  if (z_plus <= 0.0) return 0.0;
  return std::log1p(kappa * z_plus) / kappa +
         C * (1.0 - std::exp(-z_plus / 11.0) - (z_plus / 11.0) * std::exp(-z_plus / 3.0));
}

double WallLaw::rough(double z) const {
  const double arg = 30.0 * z / ks;
  return arg > 1.0 ? std::log(arg) / kappa : 0.0;
}

double WallLaw::rough_weight() const {
  const double ks_plus = re_star * ks;
  if (ks_plus <= smooth_below) return 0.0;
  if (ks_plus >= rough_above) return 1.0;
  const double t = std::log(ks_plus / smooth_below) / std::log(rough_above / smooth_below);
  return t * t * (3.0 - 2.0 * t);
}

double WallLaw::u_plus(double z) const {
  if (z <= 0.0) return 0.0;
  const double w = rough_weight();
  const double s = w < 1.0 ? smooth(re_star * z) : 0.0;
  const double r = w > 0.0 ? rough(z) : 0.0;
  return (1.0 - w) * s + w * r;
}

double WallLaw::mean_over_grain(double z_c, double r, int dim) const {
  // In t = (z − z_c)/r: the exposed part is t in [t0, 1], mapped onto Gauss–Legendre's
  // [−1, 1]; the weight is sqrt(1 − t²) for a sphere's chords, 1 for a disk; the mean
  // divides by the whole grain's weight, π/2 or 2.
  const double t0 = std::max(-1.0, -z_c / r);
  if (t0 >= 1.0) return 0.0;
  const double half = 0.5 * (1.0 - t0), mid = 0.5 * (1.0 + t0);
  double sum = 0.0;
  for (int k = 0; k < 8; ++k) {
    for (const double sign : {-1.0, 1.0}) {
      const double t = mid + sign * half * kNode[k];
      const double w = dim == 3 ? std::sqrt(std::max(0.0, 1.0 - t * t)) : 1.0;
      sum += kWeight[k] * w * u_plus(z_c + r * t);
    }
  }
  return sum * half / (dim == 3 ? 0.5 * kPi : 2.0);
}

double zero_plane_height(const std::vector<double>& slab_phi, double dz) {
  const std::size_t n = slab_phi.size();
  if (n == 0) return 0.0;
  const auto half = static_cast<std::size_t>(std::max(0.0, std::round(0.5 / dz)));  // 1 D window
  std::vector<double> avg(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k >= half ? k - half : 0, b = std::min(n - 1, k + half);
    double sum = 0.0;
    for (std::size_t j = a; j <= b; ++j) sum += slab_phi[j];
    avg[k] = sum / static_cast<double>(b - a + 1);
  }
  const double target = 0.5 * *std::max_element(avg.begin(), avg.end());
  if (target <= 0.0) return 0.0;
  for (std::size_t k = n; k-- > 0;) {
    if (avg[k] < target) continue;
    const double zk = (static_cast<double>(k) + 0.5) * dz;  // bin centre
    if (k + 1 == n) return zk;
    // avg[k] ≥ target > avg[k + 1]: the crossing between the two centres.
    return zk + dz * (avg[k] - target) / (avg[k] - avg[k + 1]);
  }
  return 0.0;
}

WallTable::WallTable(const WallLaw& law, double r, int dim, double h_max, double dh)
    : law_(law), r_(r), dh_(dh), dim_(dim) {
  const auto n = static_cast<std::size_t>(std::ceil((h_max + r) / dh)) + 1;
  mean_.resize(n);
  lift_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double h = -r + static_cast<double>(k) * dh;
    mean_[k] = law.mean_over_grain(h, r, dim);
    const double t = law.u_plus(h + r), b = law.u_plus(h - r);
    lift_[k] = t * t - b * b;
  }
}

double wiberg_smith_lift(double lift_coefficient, double u_top, double u_bottom, double d, double density_ratio,
                         int dim) {
  const double rho_f = (dim == 3 ? 6.0 / kPi : 4.0 / kPi) / density_ratio;
  const double area = dim == 3 ? 0.25 * kPi * d * d : d;
  return lift_coefficient * 0.5 * rho_f * (u_top * u_top - u_bottom * u_bottom) * area;
}

double shear_velocity(double theta, double density_ratio) { return std::sqrt(density_ratio * theta); }

}  // namespace sedonset
