#include "protocol/observables.hpp"

#include <algorithm>
#include <cmath>

#include "fluid/geometry.hpp"

namespace sedonset {

template <int D>
Sample measure(const Engine<D>& e, double v_thresh) {
  const Grains<D>& g = e.grains();
  Sample s;
  s.t = e.time();
  double flux = 0.0;
  const double v2_thresh = v_thresh * v_thresh;
  double a2_max = 0.0, v2_max = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    flux += g.volume[i] * g.v[i][0];
    const double v2 = norm2(g.v[i]);
    const double a2 = norm2(g.f[i]) * g.inv_mass[i] * g.inv_mass[i];
    v2_max = std::max(v2_max, v2);
    a2_max = std::max(a2_max, a2);
    const double z = g.x[i][kZ<D>];
    s.z_top = std::max(s.z_top, z);
    if (v2 > v2_thresh) {
      ++s.mobile;
      s.z_max_mobile = std::max(s.z_max_mobile, z);
    }
  }
  s.q_star = flux / e.box().area();
  s.kinetic_energy = e.kinetic_energy();
  s.a_max = std::sqrt(a2_max);
  s.v_max = std::sqrt(v2_max);
  return s;
}

ProfileAccumulator::ProfileAccumulator(double dz, double height, double theta, std::size_t capacity)
    : dz_(dz), theta_(theta), bins_(static_cast<std::size_t>(std::ceil(height / dz))), capacity_(capacity) {}

template <int D>
void ProfileAccumulator::add(const Engine<D>& e) {
  if (offered_++ % stride_ != 0) return;
  const Grains<D>& g = e.grains();
  Frame fr{e.time(),
           std::vector<double>(bins_),
           std::vector<double>(bins_),
           std::vector<double>(bins_),
           std::vector<double>(bins_),
           std::vector<double>(bins_)};
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = 0.5 * g.diameter[i];
    const double zc = g.x[i][kZ<D>];
    const double lo = std::floor((zc - r) / dz_);
    const double hi = std::floor((zc + r) / dz_);
    if (hi < 0.0 || lo >= static_cast<double>(bins_)) continue;
    const auto k0 = static_cast<std::size_t>(std::max(0.0, lo));
    const auto k1 = std::min(bins_ - 1, static_cast<std::size_t>(hi));
    const double ax = g.f[i][0] * g.inv_mass[i];
    for (std::size_t k = k0; k <= k1; ++k) {
      const double w = geometry::in_slab<D>(r, zc, static_cast<double>(k) * dz_, static_cast<double>(k + 1) * dz_);
      fr.solid[k] += w;
      fr.vx[k] += w * g.v[i][0];
      fr.ax[k] += w * ax;
    }
  }
  const double slab = e.box().area() * dz_;
  const FluidModel& fl = e.params().fluid;
  for (std::size_t k = 0; k < bins_; ++k) {
    fr.phi[k] = std::min(1.0, fr.solid[k] / slab);
    fr.fluid[k] = fl.enabled && !fl.still ? fl.v0 * fl.profile.template f<D>(fr.phi[k]) : 0.0;
  }
  frames_.push_back(std::move(fr));
  if (frames_.size() >= capacity_) {
    std::size_t w = 0;
    for (std::size_t r = 0; r < frames_.size(); r += 2, ++w)
      if (w != r) frames_[w] = std::move(frames_[r]);  // (a self-move would empty the frame)
    frames_.resize(w);
    stride_ *= 2;
  }
}

Profiles ProfileAccumulator::average(double t_from) const {
  Profiles p;
  p.dz = dz_;
  p.z.resize(bins_);
  p.phi.assign(bins_, 0.0);
  p.vx_grain.assign(bins_, 0.0);
  p.vx_fluid.assign(bins_, 0.0);
  p.ax_over_theta_g.assign(bins_, 0.0);
  for (std::size_t k = 0; k < bins_; ++k) p.z[k] = (static_cast<double>(k) + 0.5) * dz_;
  if (frames_.empty()) return p;
  std::vector<double> solid(bins_, 0.0);
  auto take = [&](const Frame& fr) {
    for (std::size_t k = 0; k < bins_; ++k) {
      p.phi[k] += fr.phi[k];
      p.vx_fluid[k] += fr.fluid[k];
      solid[k] += fr.solid[k];
      p.vx_grain[k] += fr.vx[k];
      p.ax_over_theta_g[k] += fr.ax[k];
    }
    ++p.samples;
  };
  for (const Frame& fr : frames_)
    if (fr.t >= t_from) take(fr);
  if (p.samples == 0) take(frames_.back());
  for (std::size_t k = 0; k < bins_; ++k) {
    p.phi[k] /= p.samples;
    p.vx_fluid[k] /= p.samples;
    // Solid-weighted means: Σ_t Σ_i w v / Σ_t Σ_i w; no grain in the bin → 0.
    p.vx_grain[k] = solid[k] > 0.0 ? p.vx_grain[k] / solid[k] : 0.0;
    p.ax_over_theta_g[k] = solid[k] > 0.0 ? p.ax_over_theta_g[k] / (solid[k] * theta_) : 0.0;
  }
  return p;
}

BedShape bed_shape(const Profiles& p, double solid_height) {
  const double top = std::max(1.5, solid_height);
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < p.z.size(); ++k)
    if (p.z[k] >= 1.0 && p.z[k] <= top) {
      sum += p.phi[k];
      ++count;
    }
  BedShape b{count > 0 ? sum / count : 0.0, 0.0};
  const double half = 0.5 * b.phi_bulk;
  for (std::size_t k = p.z.size(); k-- > 0;) {
    if (p.phi[k] >= half) {
      // Interpolate the crossing between this bin centre and the next one up.
      if (k + 1 < p.z.size() && p.phi[k] > p.phi[k + 1])
        b.surface = p.z[k] + (p.phi[k] - half) / (p.phi[k] - p.phi[k + 1]) * p.dz;
      else
        b.surface = p.z[k];
      break;
    }
  }
  return b;
}

template Sample measure<2>(const Engine<2>&, double);
template Sample measure<3>(const Engine<3>&, double);
template void ProfileAccumulator::add<2>(const Engine<2>&);
template void ProfileAccumulator::add<3>(const Engine<3>&);

}  // namespace sedonset
