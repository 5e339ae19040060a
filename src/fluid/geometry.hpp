// Exact overlap measures of disks and balls, the geometry behind the local packing
// fraction (MODEL.md §4) and the slab profiles (MODEL.md §7). Pure functions; lengths in D.
#pragma once

#include <algorithm>
#include <cmath>

namespace sedonset {

/// π, the one definition every part of sedonset uses.
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace sedonset

namespace sedonset::geometry {

/// Area of a disk (d = 2) or volume of a ball (d = 3) of radius r.
template <int Dim>
constexpr double measure(double r) {
  if constexpr (Dim == 2)
    return kPi * r * r;
  else
    return 4.0 / 3.0 * kPi * r * r * r;
}

/// The coefficients c0 … c11 of SLEEF's minimax polynomial p for asin on [0, 1/2]
/// (as Highway's contrib/math carries them): asin(y) = y + y³ p(y²).
inline constexpr double kAsinPoly[12] = {0.1666666666666497543,  0.07500000000378581611,  0.04464285681377102438,
                                         0.03038195928038132237, 0.02237176181932048341,  0.01735956991223614604,
                                         0.01388715184501609218, 0.01215360525577377331,  0.006606077476277170610,
                                         0.01929045477267910674, -0.01581918243329996643, 0.03161587650653934628};

/// π/2, as acos_poly uses it.
inline constexpr double kHalfPi = 1.57079632679489661923;

/// p(yy) for yy = y² in [0, 1/4], in Estrin's order with separate multiplies and adds.
/// The vector probe pass (core/probe_simd.cpp) repeats these operations in the same
/// order, so every lane gives these bits on every CPU.
inline double asin_poly(double yy) {
  const double* c = kAsinPoly;
  const double x2 = yy * yy, x4 = x2 * x2, x8 = x4 * x4;
  const double p8 = x2 * (c[11] * yy + c[10]) + (c[9] * yy + c[8]);
  const double p4 = x2 * (c[7] * yy + c[6]) + (c[5] * yy + c[4]);
  const double p0 = x2 * (c[3] * yy + c[2]) + (c[1] * yy + c[0]);
  return x8 * p8 + (x4 * p4 + p0);
}

/// acos(x) for x in [−1, 1], within one ulp of glibc's (tested: Geometry.AcosPolyIsWithin
/// OneUlpOfLibm) but deterministic: no libm, no fused multiply-add, the same operations as
/// the vector lanes of core/probe_simd.cpp. |x| < 1/2: π/2 − asin(x), asin(y) = y + y³ p(y²);
/// else acos(|x|) = 2 asin(sqrt((1 − |x|)/2)), and π − that for x < 0.
inline double acos_poly(double x) {
  const double a = std::fabs(x);
  const bool small = a < 0.5;
  const double yy = small ? a * a : 0.5 - 0.5 * a;  // exact for a ≥ 1/2 (Sterbenz)
  const double y = small ? a : std::sqrt(yy);
  const double t = asin_poly(yy) * (y * yy);
  const double z = small ? kHalfPi - (std::copysign(y, x) + std::copysign(t, x)) : (t + y) + (t + y);
  return small || x >= 0.0 ? z : kPi - z;
}

/// The lens of two disks of radii r1, r2 whose centres are d apart, |r1 − r2| < d < r1 + r2:
/// two circular segments, r² acos(c) − c r sqrt(1 − c²) for each circle, with c the
/// cosine of the half-angle the chord subtends. acos_poly, so that the vector probe pass
/// gives these bits (the order of operations there is this one).
inline double disk_lens(double r1, double r2, double d) {
  const double c1 = std::clamp((d * d + r1 * r1 - r2 * r2) / (2.0 * d * r1), -1.0, 1.0);
  const double c2 = std::clamp((d * d + r2 * r2 - r1 * r1) / (2.0 * d * r2), -1.0, 1.0);
  const double k = (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2);
  return r1 * r1 * acos_poly(c1) + r2 * r2 * acos_poly(c2) - 0.5 * std::sqrt(std::max(0.0, k));
}

/// Area of the intersection of two disks of radii r1, r2 whose centres are d apart.
inline double disk_overlap(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  const double rmin = std::min(r1, r2);
  if (d <= std::abs(r1 - r2)) return kPi * rmin * rmin;
  return disk_lens(r1, r2, d);
}

/// Volume of the intersection of two balls (sum of two spherical caps),
/// V = π (r1 + r2 − d)² (d² + 2d(r1 + r2) − 3(r1 − r2)²) / (12 d), with 1/(12 d) supplied
/// by the caller so the two lenses of one pair (probe_i ∩ grain_j, probe_j ∩ grain_i)
/// share a single division.
/// ball_lens: the lens formula alone, for |r1 − r2| < d < r1 + r2.
inline double ball_lens(double r1, double r2, double d, double inv12d) {
  const double s = r1 + r2 - d;
  const double dr = r1 - r2;
  return kPi * s * s * (d * d + 2.0 * d * (r1 + r2) - 3.0 * dr * dr) * inv12d;
}

inline double ball_overlap_inv(double r1, double r2, double d, double inv12d) {
  if (d >= r1 + r2) return 0.0;
  const double rmin = std::min(r1, r2);
  if (d <= std::abs(r1 - r2)) return 4.0 / 3.0 * kPi * rmin * rmin * rmin;
  return ball_lens(r1, r2, d, inv12d);
}

/// Volume of the intersection of two balls of radii r1, r2 whose centres are d apart.
inline double ball_overlap(double r1, double r2, double d) {
  return d > 0.0 ? ball_overlap_inv(r1, r2, d, 1.0 / (12.0 * d)) : ball_overlap_inv(r1, r2, d, 0.0);
}

template <int Dim>
inline double overlap(double r1, double r2, double d) {
  if constexpr (Dim == 2)
    return disk_overlap(r1, r2, d);
  else
    return ball_overlap(r1, r2, d);
}

/// Part of a disk/ball of radius r, centre at height zc, lying below the plane z = 0.
/// 2D: circular segment r² acos(zc/r) − zc sqrt(r² − zc²); 3D: cap π h² (3r − h)/3, h = r − zc.
template <int Dim>
inline double below_plane(double r, double zc) {
  if (zc >= r) return 0.0;
  if (zc <= -r) return measure<Dim>(r);
  if constexpr (Dim == 2) {
    return r * r * std::acos(zc / r) - zc * std::sqrt(r * r - zc * zc);
  } else {
    const double h = r - zc;
    return kPi * h * h * (3.0 * r - h) / 3.0;
  }
}

/// Part of a disk/ball (radius r, centre height zc) between the planes z = z0 and z = z1.
/// With t = z − zc: 2D ∫ 2 sqrt(r² − t²) dt = [t sqrt(r² − t²) + r² asin(t/r)],
/// 3D ∫ π (r² − t²) dt = π [r² t − t³/3].
template <int Dim>
inline double in_slab(double r, double zc, double z0, double z1) {
  const double a = std::max(z0 - zc, -r);
  const double b = std::min(z1 - zc, r);
  if (b <= a) return 0.0;
  auto F = [r](double t) {
    if constexpr (Dim == 2)
      return t * std::sqrt(std::max(0.0, r * r - t * t)) + r * r * std::asin(std::clamp(t / r, -1.0, 1.0));
    else
      return kPi * (r * r * t - t * t * t / 3.0);
  };
  return F(b) - F(a);
}

}  // namespace sedonset::geometry
