// The sines and cosines of a fluctuation field's mode phases at one point
// (core/turbulence.hpp), in vector code compiled once per Highway target: one mode per
// lane, Highway's Sin and Cos.
#include <cmath>

#include "core/turbulence.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/fluctuation_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>
// clang-format off: the math ops need highway.h first, in every target's pass
#include <hwy/contrib/math/math-inl.h>
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace sedonset {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void FluctuationPhases(const double* const* k, int dim, const double* q, std::size_t m, const double* x,
                       double* cos_out, double* sin_out) {
  const hn::ScalableTag<double> df;
  const std::size_t lanes = hn::Lanes(df);
  const auto x0 = hn::Set(df, x[0]), x1 = hn::Set(df, x[1]), x2 = hn::Set(df, dim == 3 ? x[2] : 0.0);
  // Whole vectors over the padded arrays, then the modes left one by one.
  const std::size_t padded = (m + 7) / 8 * 8;
  std::size_t n = 0;
  for (; n + lanes <= padded && n < m; n += lanes) {
    auto th = hn::Mul(hn::LoadU(df, k[0] + n), x0);
    th = hn::MulAdd(hn::LoadU(df, k[1] + n), x1, th);
    if (dim == 3) th = hn::MulAdd(hn::LoadU(df, k[2] + n), x2, th);
    th = hn::Sub(th, hn::LoadU(df, q + n));
    hn::StoreU(hn::Cos(df, th), df, cos_out + n);
    hn::StoreU(hn::Sin(df, th), df, sin_out + n);
  }
  for (; n < m; ++n) {
    double th = k[0][n] * x[0] + k[1][n] * x[1] + (dim == 3 ? k[2][n] * x[2] : 0.0) - q[n];
    cos_out[n] = std::cos(th), sin_out[n] = std::sin(th);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace sedonset
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sedonset {

HWY_EXPORT(FluctuationPhases);

void fluctuation_phases(const double* const* k, int dim, const double* q, std::size_t m, const double* x,
                        double* cos_out, double* sin_out) {
  HWY_DYNAMIC_DISPATCH(FluctuationPhases)(k, dim, q, m, x, cos_out, sin_out);
}

}  // namespace sedonset
#endif
