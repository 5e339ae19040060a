// Small fixed-size vectors for the engine. Dimension is a template parameter chosen
// once at the top (2 = disks in the x-z plane, 3 = spheres); the last component is
// always the vertical z. All quantities in the reduced units of MODEL.md §1.
#pragma once

#include <cmath>
#include <cstddef>

namespace sedonset {

template <int D>
struct Vec {
  static_assert(D == 2 || D == 3, "sedonset simulates 2D disks and 3D spheres");
  double c[D]{};

  constexpr double& operator[](int k) { return c[k]; }
  constexpr double operator[](int k) const { return c[k]; }

  constexpr Vec& operator+=(const Vec& o) {
    for (int k = 0; k < D; ++k) c[k] += o.c[k];
    return *this;
  }
  constexpr Vec& operator-=(const Vec& o) {
    for (int k = 0; k < D; ++k) c[k] -= o.c[k];
    return *this;
  }
  constexpr Vec& operator*=(double s) {
    for (int k = 0; k < D; ++k) c[k] *= s;
    return *this;
  }
  friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend constexpr Vec operator*(Vec a, double s) { return a *= s; }
  friend constexpr Vec operator*(double s, Vec a) { return a *= s; }
  friend constexpr Vec operator-(Vec a) { return a *= -1.0; }
  friend constexpr bool operator==(const Vec& a, const Vec& b) {
    for (int k = 0; k < D; ++k)
      if (a.c[k] != b.c[k]) return false;
    return true;
  }
};

template <int D>
constexpr double dot(const Vec<D>& a, const Vec<D>& b) {
  double s = 0.0;
  for (int k = 0; k < D; ++k) s += a[k] * b[k];
  return s;
}

template <int D>
constexpr double norm2(const Vec<D>& a) {
  return dot(a, a);
}

template <int D>
inline double norm(const Vec<D>& a) {
  return std::sqrt(norm2(a));
}

/// Index of the vertical axis (z); gravity acts along −z, the floor is z = 0.
template <int D>
inline constexpr int kZ = D - 1;

/// Angular velocity/torque: a scalar (about y) for disks, a vector for spheres.
template <int D>
struct SpinType;
template <>
struct SpinType<2> {
  using type = double;
};
template <>
struct SpinType<3> {
  using type = Vec<3>;
};
template <int D>
using Spin = typename SpinType<D>::type;

/// a × b: a vector for spheres; for disks the out-of-plane component a0 b1 − a1 b0 of
/// the (x, z) plane taken as right-handed (so a spin ω > 0 turns x̂ towards ẑ).
inline constexpr Vec<3> cross(const Vec<3>& a, const Vec<3>& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
inline constexpr double cross(const Vec<2>& a, const Vec<2>& b) { return a[0] * b[1] - a[1] * b[0]; }

/// ω × r, the velocity of a body point at r from the centre.
inline constexpr Vec<3> spin_cross(const Vec<3>& w, const Vec<3>& r) { return cross(w, r); }
inline constexpr Vec<2> spin_cross(double w, const Vec<2>& r) { return {{-w * r[1], w * r[0]}}; }

}  // namespace sedonset
