// Shared by the contact pass's vector files (contact_simd_friction.cpp,
// contact_simd_normal.cpp), included once per Highway target by Highway's include-guard
// toggle: the block size and the helpers both use.
#if defined(SEDONSET_CORE_CONTACT_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SEDONSET_CORE_CONTACT_SIMD_INL_H_
#undef SEDONSET_CORE_CONTACT_SIMD_INL_H_
#else
#define SEDONSET_CORE_CONTACT_SIMD_INL_H_
#endif

#include <hwy/highway.h>

#include <cstddef>
#include <cstdint>

#include "core/contact_simd.hpp"

HWY_BEFORE_NAMESPACE();
namespace sedonset {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The contact laws for this target's vectors: argument-dependent lookup finds hn's
// operations for them.
namespace kernel {
#ifndef SEDONSET_KERNEL
#define SEDONSET_KERNEL HWY_INLINE
#endif
#include "core/contact_kernels-inl.h"
}  // namespace kernel

/// Pairs per block: the block's buffers stay in L1.
constexpr std::size_t kBlock = 64;

/// The laws' parameters in every lane.
template <class DF>
HWY_INLINE kernel::Params<hn::Vec<DF>> LawParams(DF df, const FrictionRows& r) {
  return {hn::Set(df, r.stiffness), hn::Set(df, r.gamma), hn::Set(df, r.mu), hn::Set(df, r.dt), hn::Zero(df),
          hn::Set(df, 1.0),         hn::Set(df, 3.0),     hn::Set(df, 1e-12)};
}

/// A listed pair's squared distance |x_i − (x_j + s)|² in norm2's order, each component
/// of the separation also passed to keep(c, d).
template <int Dim, class Keep>
HWY_INLINE double PairR2(const double* xi, const double* xj, const double* s, Keep&& keep) {
  double r2 = 0.0;
  for (int c = 0; c < Dim; ++c) {
    const double d = xi[c] - (xj[c] + s[c]);
    keep(c, d);
    r2 += d * d;
  }
  return r2;
}

/// Lanes rounded up to whole vectors.
HWY_INLINE std::size_t Padded(std::size_t m, std::size_t lanes) { return (m + lanes - 1) / lanes * lanes; }

}  // namespace HWY_NAMESPACE
}  // namespace sedonset
HWY_AFTER_NAMESPACE();

#endif  // include guard toggle
