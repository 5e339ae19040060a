// The diagnostics of Engine<D>: energies, momenta, the deepest contact and the largest
// speed. O(N) or O(pairs) each, never called from a step.
#include <algorithm>
#include <cmath>

#include "core/engine.hpp"

namespace sedonset {

template <int D>
double Engine<D>::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < g_.size(); ++i) {
    e += 0.5 * g_.mass[i] * norm2(g_.v[i]);
    if constexpr (D == 2)
      e += 0.5 * g_.inertia[i] * g_.omega[i] * g_.omega[i];
    else
      e += 0.5 * g_.inertia[i] * norm2(g_.omega[i]);
  }
  return e;
}

template <int D>
double Engine<D>::elastic_energy() const {
  double e = 0.0;
  const PairList& list = lists_.contact();
  for (std::size_t i = 0; i < g_.size(); ++i) {
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      const std::uint32_t j = list.j[q];
      const double dij = 0.5 * (g_.diameter[i] + g_.diameter[j]);
      const double r = norm(g_.x[i] - (g_.x[j] + lists_.shift(list.image[q])));
      if (r < dij) e += p_.normal.energy(1.0 - r / dij, dij);
      if (p_.friction != Friction::kNone && q < history_.values().size())
        e += 0.5 * TangentialLaw::stiffness(p_.normal.stiffness, 1.0 / dij) * norm2(history_.values()[q]);
    }
    if (p_.floor && g_.x[i][kZ<D>] < 0.5 * g_.diameter[i])
      // Mirror contact: U = ∫ K (1 − z/R) dz = K R ξ²/2, i.e. energy(ξ, D_i/2).
      e += p_.normal.energy(1.0 - 2.0 * g_.x[i][kZ<D>] / g_.diameter[i], 0.5 * g_.diameter[i]);
  }
  return e;
}

template <int D>
typename Engine<D>::DeepestContact Engine<D>::deepest_contact() const {
  DeepestContact c;
  if (p_.friction == Friction::kAsperity) return c;
  const double K = p_.normal.stiffness;
  auto take = [&](double xi, double v_n, double m_ij, double d_c, bool floor) {
    if (xi <= c.overlap) return;
    const double delta = xi * d_c;
    c = {true, floor, xi, std::sqrt(v_n * v_n + K / (m_ij * d_c) * delta * delta), m_ij, d_c};
  };
  const PairList& list = lists_.contact();
  for (std::size_t i = 0; i < g_.size(); ++i) {
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      const std::uint32_t j = list.j[q];
      const double dij = 0.5 * (g_.diameter[i] + g_.diameter[j]);
      const Vec<D> d = g_.x[i] - (g_.x[j] + lists_.shift(list.image[q]));
      const double r = norm(d);
      if (r >= dij || r <= 0.0) continue;
      const double m_ij = g_.mass[i] * g_.mass[j] / (g_.mass[i] + g_.mass[j]);
      take(1.0 - r / dij, dot(g_.v[i] - g_.v[j], d) / r, m_ij, dij, false);
    }
    const double R = 0.5 * g_.diameter[i];
    if (p_.floor && g_.x[i][kZ<D>] < R) take(1.0 - g_.x[i][kZ<D>] / R, g_.v[i][kZ<D>], g_.mass[i], R, true);
  }
  return c;
}

template <int D>
double Engine<D>::max_speed() const {
  double v2 = 0.0;
  for (const Vec<D>& v : g_.v) v2 = std::max(v2, norm2(v));
  return std::sqrt(v2);
}

template <int D>
Vec<D> Engine<D>::momentum() const {
  Vec<D> p{};
  for (std::size_t i = 0; i < g_.size(); ++i) p += g_.v[i] * g_.mass[i];
  return p;
}

template <int D>
Spin<D> Engine<D>::angular_momentum() const {
  Spin<D> l{};
  for (std::size_t i = 0; i < g_.size(); ++i) {
    l += cross(g_.x[i], g_.v[i] * g_.mass[i]);
    l += g_.omega[i] * g_.inertia[i];
  }
  return l;
}

// engine.hpp's `extern template class` stops implicit instantiation here: every member
// defined in this file is instantiated explicitly.
template double Engine<2>::kinetic_energy() const;
template double Engine<2>::elastic_energy() const;
template Engine<2>::DeepestContact Engine<2>::deepest_contact() const;
template double Engine<2>::max_speed() const;
template Vec<2> Engine<2>::momentum() const;
template Spin<2> Engine<2>::angular_momentum() const;
template double Engine<3>::kinetic_energy() const;
template double Engine<3>::elastic_energy() const;
template Engine<3>::DeepestContact Engine<3>::deepest_contact() const;
template double Engine<3>::max_speed() const;
template Vec<3> Engine<3>::momentum() const;
template Spin<3> Engine<3>::angular_momentum() const;

}  // namespace sedonset
