// The frictionless contact pass in vector code (core/contact_simd.hpp), compiled once per
// Highway target (foreach_target.h re-includes this file): row by row with a branch-free
// pack, or flat over near rows. Both gather a block of pairs, run kernel::normal_contact
// on whole vectors (one pair per lane) and add the forces in pair order, so each gives
// the scalar pass's bits.
#include "core/contact_simd.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/contact_simd_normal.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "core/contact_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace sedonset {
namespace HWY_NAMESPACE {

/// The law: kernel::normal_contact on the lanes at k of a block holding d, Δv, r², 1/D_ij
/// and m_ij per pair; F into the block's f, +0 in the lanes off `keep`, and the largest ξ
/// of the kept lanes folded into max_xi (returned).
template <int Dim, bool kRelative, class DF, class Blk, class M>
HWY_INLINE hn::Vec<DF> NormalLawLanes(DF df, Blk& blk, std::size_t k, M keep, const kernel::Params<hn::Vec<DF>>& law,
                                      hn::Vec<DF> max_xi) {
  using V = hn::Vec<DF>;
  V d[Dim], dv[Dim], F[Dim];
  for (int c = 0; c < Dim; ++c) d[c] = hn::Load(df, blk.d[c] + k), dv[c] = hn::Load(df, blk.dv[c] + k);
  const V xi = kernel::normal_contact<Dim, kRelative>(d, hn::Load(df, blk.r2 + k), dv, hn::Load(df, blk.inv + k),
                                                      hn::Load(df, blk.m + k), law, F);
  for (int c = 0; c < Dim; ++c) hn::Store(hn::IfThenElseZero(keep, F[c]), df, blk.f[c] + k);
  return hn::Max(max_xi, hn::IfThenElseZero(keep, xi));
}

/// Sum: each grain's force in pair order (in memory: a row may span blocks), and the
/// partner's −F into its slot or onto its sum. Pair k of the block is list pair q_of(k)
/// of grain i_of(k).
template <int Dim, class Blk, class QOf, class IOf>
HWY_INLINE void SumNormal(const FrictionRows& a, const Blk& blk, std::size_t m, QOf&& q_of, IOf&& i_of) {
  if (a.partner) {
    for (std::size_t k = 0; k < m; ++k) {
      double* fi = a.own_force + Dim * static_cast<std::size_t>(i_of(k));
      double* pj = a.partner + Dim * static_cast<std::size_t>(a.j[q_of(k)]);
      for (int c = 0; c < Dim; ++c) fi[c] += blk.f[c][k], pj[c] -= blk.f[c][k];
    }
    return;
  }
  for (std::size_t k = 0; k < m; ++k) {
    double* fi = a.own_force + Dim * static_cast<std::size_t>(i_of(k));
    double* sf = a.slot_force + Dim * static_cast<std::size_t>(a.mirror[q_of(k)]);
    for (int c = 0; c < Dim; ++c) fi[c] += blk.f[c][k], sf[c] = -blk.f[c][k];
  }
}

/// Gather: listed pair q of grain i into lane k of the block: its separation d and r²
/// (PairR2's operations, so the pack's test and the law see the same r²), Δv, 1/D_ij and
/// m_ij.
template <int Dim, class Blk>
HWY_INLINE void GatherNormal(const FrictionRows& a, Blk& blk, std::size_t k, std::size_t i, std::size_t q) {
  const std::size_t jj = a.j[q];
  const double* s = a.shift + Dim * a.image[q];
  double r2 = 0.0;
  for (int c = 0; c < Dim; ++c) {
    const double d = a.x[Dim * i + c] - (a.x[Dim * jj + c] + s[c]);
    blk.d[c][k] = d, r2 += d * d;
    blk.dv[c][k] = a.vp[Dim * i + c] - a.vp[Dim * jj + c];
  }
  blk.r2[k] = r2;
  blk.inv[k] = a.inv_dij[q], blk.m[k] = a.mass[q];
}

/// The frictionless pass row by row, branch-free: a scalar loop packs every listed pair
/// and keeps it by advancing the block's count only when it touches, so no branch
/// depends on which pairs touch (see contact_simd.hpp).
template <int Dim, bool kRelative>
double NormalRowsImpl(const FrictionRows& r, std::size_t b, std::size_t e) {
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  // A pair is packed at entry m before the count says whether it is kept (m < kBlock
  // then: a full block is flushed at once).
  struct alignas(64) Block {
    double d[Dim][kBlock], dv[Dim][kBlock], f[Dim][kBlock];
    double r2[kBlock], inv[kBlock], m[kBlock];
    std::uint32_t q[kBlock], i[kBlock];
  };
  Block blk;
  const FrictionRows a = r;  // a local copy, as in FrictionRowsImpl
  const kernel::Params<V> law = LawParams(df, a);
  V max_xi = law.zero;

  // The block's m pairs: gather (the touching pairs' geometry found again, as the pack
  // found it: storing it there costs more), the law, the sums. m is the caller's local,
  // not captured, and the flush is not inlined (as in FrictionRowsImpl).
  auto flush = [&](const std::size_t m) __attribute__((noinline)) {
    for (std::size_t k = 0; k < m; ++k) GatherNormal<Dim>(a, blk, k, blk.i[k], blk.q[k]);
    const std::size_t padded = Padded(m, hn::Lanes(df));
    for (std::size_t k = m; k < padded; ++k) {  // harmless values, never read back
      for (int c = 0; c < Dim; ++c) blk.d[c][k] = c == 0 ? 1.0 : 0.0, blk.dv[c][k] = 0.0;
      blk.r2[k] = 1.0, blk.inv[k] = 1.0, blk.m[k] = 0.5;
    }
    for (std::size_t k = 0; k < padded; k += hn::Lanes(df))
      max_xi = NormalLawLanes<Dim, kRelative>(df, blk, k, hn::FirstN(df, m - k), law, max_xi);
    SumNormal<Dim>(
        a, blk, m, [&](std::size_t k) { return blk.q[k]; }, [&](std::size_t k) { return blk.i[k]; });
  };

  std::size_t m = 0;
  for (std::size_t i = b; i < e; ++i) {
    for (int c = 0; c < Dim; ++c) a.own_force[Dim * i + c] = 0.0;
    const double* xi_pos = a.x + Dim * i;
    const double ri = 0.5 * a.diameter[i];
    for (std::uint32_t q = a.start[i], qe = a.start[i + 1]; q < qe; ++q) {
      const std::uint32_t jj = a.j[q];
      const double r2 = PairR2<Dim>(xi_pos, a.x + Dim * jj, a.shift + Dim * a.image[q], [](int, double) {});
      const double dij = ri + 0.5 * a.diameter[jj];
      // Two stores whose address waits for the count; the rest waits for the flush.
      blk.q[m] = q, blk.i[m] = static_cast<std::uint32_t>(i);
      m += r2 < dij * dij ? 1 : 0;
      if (m == kBlock) flush(m), m = 0;
    }
  }
  flush(m);
  return hn::GetLane(hn::MaxOfLanes(df, max_xi));
}

/// The frictionless pass over rows in which most pairs touch (r.row_of set: the near
/// rows), without a packing loop: the pairs of rows [b, e) in blocks of consecutive
/// pairs, each block gathered in one loop, the law on whole vectors with the touching
/// test r² < D_ij² as a mask (an apart pair's force +0), then the sums in pair order. No
/// branch depends on which pairs touch or on where a row ends. An apart pair adds +0,
/// which changes no bit of a sum that starts at +0 (contact_simd.hpp).
template <int Dim, bool kRelative>
double NormalPairsImpl(const FrictionRows& r, std::size_t b, std::size_t e) {
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  const std::size_t lanes = hn::Lanes(df);
  struct alignas(64) Block {
    double d[Dim][kBlock], dv[Dim][kBlock], f[Dim][kBlock];
    double r2[kBlock], ri[kBlock], rj[kBlock], inv[kBlock], m[kBlock];
  };
  Block blk;
  const FrictionRows a = r;  // a local copy, as in FrictionRowsImpl
  const kernel::Params<V> law = LawParams(df, a);
  V max_xi = law.zero;

  for (std::size_t k = Dim * b; k < Dim * e; ++k) a.own_force[k] = 0.0;
  const std::size_t q_end = a.start[e];
  for (std::size_t q0 = a.start[b]; q0 < q_end; q0 += kBlock) {
    const std::size_t m = q_end - q0 < kBlock ? q_end - q0 : kBlock;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t q = q0 + k, i = a.row_of[q], jj = a.j[q];
      // An empty statement that GCC cannot vectorize: vectorized, this loop became
      // AVX-512 gathers, slower than the scalar loads.
      asm("" : : "r"(jj));
      const double* s = a.shift + Dim * a.image[q];
      double r2 = 0.0;  // PairR2's operations
      for (int c = 0; c < Dim; ++c) {
        const double d = a.x[Dim * i + c] - (a.x[Dim * jj + c] + s[c]);
        blk.d[c][k] = d, r2 += d * d;
        blk.dv[c][k] = a.vp[Dim * i + c] - a.vp[Dim * jj + c];
      }
      blk.r2[k] = r2;
      blk.ri[k] = 0.5 * a.diameter[i], blk.rj[k] = 0.5 * a.diameter[jj];
      blk.inv[k] = a.inv_dij[q], blk.m[k] = a.mass[q];
    }
    const std::size_t padded = Padded(m, lanes);
    for (std::size_t k = m; k < padded; ++k) {  // apart, never read back
      for (int c = 0; c < Dim; ++c) blk.d[c][k] = c == 0 ? 1.0 : 0.0, blk.dv[c][k] = 0.0;
      blk.r2[k] = 1.0, blk.ri[k] = 0.0, blk.rj[k] = 0.0, blk.inv[k] = 1.0, blk.m[k] = 0.5;
    }
    for (std::size_t k = 0; k < padded; k += lanes) {
      const V dij = hn::Add(hn::Load(df, blk.ri + k), hn::Load(df, blk.rj + k));
      const auto touch = hn::Lt(hn::Load(df, blk.r2 + k), hn::Mul(dij, dij));  // the scalar loop's r² < D_ij²
      max_xi = NormalLawLanes<Dim, kRelative>(df, blk, k, touch, law, max_xi);
    }
    SumNormal<Dim>(
        a, blk, m, [&](std::size_t k) { return q0 + k; }, [&](std::size_t k) { return a.row_of[q0 + k]; });
  }
  return hn::GetLane(hn::MaxOfLanes(df, max_xi));
}

double NormalRows2(const FrictionRows& r, std::size_t b, std::size_t e) {
  if (r.row_of) return r.relative_damping ? NormalPairsImpl<2, true>(r, b, e) : NormalPairsImpl<2, false>(r, b, e);
  return r.relative_damping ? NormalRowsImpl<2, true>(r, b, e) : NormalRowsImpl<2, false>(r, b, e);
}
double NormalRows3(const FrictionRows& r, std::size_t b, std::size_t e) {
  if (r.row_of) return r.relative_damping ? NormalPairsImpl<3, true>(r, b, e) : NormalPairsImpl<3, false>(r, b, e);
  return r.relative_damping ? NormalRowsImpl<3, true>(r, b, e) : NormalRowsImpl<3, false>(r, b, e);
}

}  // namespace HWY_NAMESPACE
}  // namespace sedonset
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sedonset {

HWY_EXPORT(NormalRows2);
HWY_EXPORT(NormalRows3);

double normal_rows_2d(const FrictionRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(NormalRows2)(r, b, e);
}
double normal_rows_3d(const FrictionRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(NormalRows3)(r, b, e);
}

}  // namespace sedonset
#endif
