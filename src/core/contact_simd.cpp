// Compiled once per Highway target (foreach_target.h re-includes this file); see
// contact_simd.hpp. Built with -ffp-contract=off like every file: a fused multiply-add
// would round differently from the scalar reference in engine_forces.cpp.
#include "core/contact_simd.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/contact_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

HWY_BEFORE_NAMESPACE();
namespace sedonset {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

/// The scalar loop's `s = 0; s += a_k b_k …` (Vec's dot): the leading 0 + a_0 b_0 turns a
/// −0 product into +0, so it is kept.
template <int Dim, class V>
HWY_INLINE V Dot(const V* a, const V* b, V zero) {
  V s = zero;
  for (int c = 0; c < Dim; ++c) s = hn::Add(s, hn::Mul(a[c], b[c]));
  return s;
}

template <int Dim>
double ContactRowsImpl(const ContactRows& r, std::size_t b, std::size_t e) {
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  const std::size_t lanes = hn::Lanes(df);
  // One block of pairs, across rows: separation d and relative velocity dv in, the force
  // on the row's grain out (+0 when not touching) and its negative for the slot.
  constexpr std::size_t kBlock = 64;
  HWY_ALIGN double d_b[Dim][kBlock], dv_b[Dim][kBlock], f_b[Dim][kBlock], fj_b[Dim][kBlock];
  HWY_ALIGN double dij_b[kBlock], inv_b[kBlock], m_b[kBlock];
  const V zero = hn::Zero(df), one = hn::Set(df, 1.0);
  const V K = hn::Set(df, r.stiffness), gamma = hn::Set(df, r.gamma);
  V max_xi = zero;

  // Computes the block of pairs [q0, q0 + m), whose first pair is grain i0's.
  auto compute = [&](std::uint32_t q0, std::size_t m, std::size_t i0) {
    std::size_t i = i0;
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t q = q0 + static_cast<std::uint32_t>(k);
      while (q >= r.start[i + 1]) ++i;  // the row of pair q
      const std::uint32_t jj = r.j[q];
      const double* s = r.shift + Dim * r.image[q];
      for (int c = 0; c < Dim; ++c) {
        d_b[c][k] = r.x[Dim * i + c] - (r.x[Dim * jj + c] + s[c]);
        dv_b[c][k] = r.vp[Dim * i + c] - r.vp[Dim * jj + c];
      }
      dij_b[k] = 0.5 * r.diameter[i] + 0.5 * r.diameter[jj];
      inv_b[k] = r.inv_dij[q];
      m_b[k] = r.mass[q];
    }
    const std::size_t padded = (m + lanes - 1) / lanes * lanes;
    for (std::size_t k = m; k < padded; ++k) {  // far apart: masked to +0
      for (int c = 0; c < Dim; ++c) d_b[c][k] = 1e150, dv_b[c][k] = 0.0;
      dij_b[k] = 1.0, inv_b[k] = 1.0, m_b[k] = 1.0;
    }
    for (std::size_t k = 0; k < padded; k += lanes) {
      V d[Dim], dv[Dim], nrm[Dim];
      for (int c = 0; c < Dim; ++c) d[c] = hn::Load(df, d_b[c] + k), dv[c] = hn::Load(df, dv_b[c] + k);
      const V dij = hn::Load(df, dij_b + k);
      const V r2 = Dot<Dim>(d, d, zero);
      const auto touch = hn::Not(hn::Ge(r2, hn::Mul(dij, dij)));  // the scalar `r2 >= dij²` skips
      const V dist = hn::Sqrt(r2);
      const V inv = hn::Div(one, dist);
      for (int c = 0; c < Dim; ++c) nrm[c] = hn::Mul(d[c], inv);
      const V xi = hn::Sub(one, hn::Mul(dist, hn::Load(df, inv_b + k)));
      max_xi = hn::Max(max_xi, hn::IfThenElseZero(touch, xi));
      const V vn = Dot<Dim>(dv, nrm, zero);
      const V gm = hn::Mul(gamma, hn::Load(df, m_b + k));
      const V fn = hn::Sub(hn::Mul(K, xi), hn::Mul(gm, vn));  // NormalLaw::force
      for (int c = 0; c < Dim; ++c) {
        V f = hn::Mul(nrm[c], fn);
        if (r.relative_damping) f = hn::Sub(f, hn::Mul(hn::Sub(dv[c], hn::Mul(nrm[c], vn)), gm));
        hn::Store(hn::IfThenElseZero(touch, f), df, f_b[c] + k);
        hn::Store(hn::IfThenElseZero(touch, hn::Neg(f)), df, fj_b[c] + k);
      }
    }
  };

  const std::uint32_t q_end = r.start[e];
  std::uint32_t blk0 = r.start[b], blk_end = r.start[b];
  for (std::size_t i = b; i < e; ++i) {
    double fi[Dim] = {};
    for (std::uint32_t q = r.start[i], qe = r.start[i + 1]; q < qe; ++q) {
      if (q == blk_end) {
        const std::size_t m = std::min<std::size_t>(kBlock, q_end - q);
        compute(q, m, i);
        blk0 = q;
        blk_end = q + static_cast<std::uint32_t>(m);
      }
      const std::size_t k = q - blk0;
      // The sums in pair order, as the scalar loop adds them; a pair not touching adds +0,
      // which leaves the sum's bits unchanged (a sum from +0 is never −0).
      double* slot = r.slot_force + Dim * static_cast<std::size_t>(r.mirror[q]);
      for (int c = 0; c < Dim; ++c) {
        fi[c] += f_b[c][k];
        slot[c] = fj_b[c][k];
      }
    }
    for (int c = 0; c < Dim; ++c) r.own_force[Dim * i + c] = fi[c];
  }
  return hn::GetLane(hn::MaxOfLanes(df, max_xi));
}

double ContactRows2(const ContactRows& r, std::size_t b, std::size_t e) { return ContactRowsImpl<2>(r, b, e); }
double ContactRows3(const ContactRows& r, std::size_t b, std::size_t e) { return ContactRowsImpl<3>(r, b, e); }

}  // namespace HWY_NAMESPACE
}  // namespace sedonset
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sedonset {

HWY_EXPORT(ContactRows2);
HWY_EXPORT(ContactRows3);

double contact_rows_2d(const ContactRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(ContactRows2)(r, b, e);
}
double contact_rows_3d(const ContactRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(ContactRows3)(r, b, e);
}

}  // namespace sedonset
#endif
