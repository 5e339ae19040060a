// The Cundall–Strack contact pass in vector code (core/contact_simd.hpp), compiled once
// per Highway target (foreach_target.h re-includes this file). It goes in stages over
// blocks of touching pairs: pack (which pairs), gather (their data into lanes), the law
// (kernel::friction_contact on whole vectors, one pair per lane), sum (each grain's sums
// in pair order, the partners' slots or sums). The law is the scalar pass's own
// function and the sums are taken in its order, so the pass gives the scalar pass's bits.
#include "core/contact_simd.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/contact_simd_friction.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "core/contact_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace sedonset {
namespace HWY_NAMESPACE {

/// One block of touching pairs, packed in pair order (several rows, or part of one). One
/// object, so that the flush reaches every buffer from one pointer.
template <int Dim>
struct alignas(64) FrictionBlock {
  static constexpr int S = Dim == 3 ? 3 : 1;  // components of a spin
  double d[Dim][kBlock], dv[Dim][kBlock], u[Dim][kBlock], f[Dim][kBlock];
  double wi[S][kBlock], wj[S][kBlock], ti[S][kBlock], tj[S][kBlock];
  double r2[kBlock], ri[kBlock], rj[kBlock], inv[kBlock], m[kBlock];
  std::uint32_t q[kBlock], i[kBlock], j[kBlock];
  std::uint32_t gone[kBlock];  // pairs that have just come apart
};

/// The grain whose sums are open (a row may span blocks), and the sums.
template <int Dim>
struct OpenRow {
  static constexpr int S = Dim == 3 ? 3 : 1;
  std::size_t grain;  // `none` when no row is open
  double f[Dim] = {}, t[S] = {};
};

/// Pair q's spring: the list pair's own when the rows are a sub-list (near rows).
HWY_INLINE std::size_t SpringOf(const FrictionRows& a, std::size_t q) { return a.spring_q ? a.spring_q[q] : q; }

/// A pair apart: the history ends, and its slots are zero (with partner sums there are
/// no slots).
template <int Dim>
HWY_INLINE void EndContact(const FrictionRows& a, std::size_t q) {
  constexpr int S = FrictionBlock<Dim>::S;
  constexpr std::size_t kSlot = Dim + S;  // a slot: the partner's force, then its torque
  const std::size_t u = SpringOf(a, q);
  for (int c = 0; c < Dim; ++c) a.spring[Dim * u + c] = 0.0;
  if (a.partner) return;
  double* sf = a.slot_force + kSlot * static_cast<std::size_t>(a.mirror[q]);
  double* st = a.slot_torque + kSlot * static_cast<std::size_t>(a.mirror[q]);
  for (int c = 0; c < Dim; ++c) sf[c] = 0.0;
  for (int c = 0; c < S; ++c) st[c] = 0.0;
}

/// Gather: the rest of each packed pair's data, in a loop without branches, and harmless
/// values (never read back) in the lanes past m. Returns the padded count.
template <int Dim>
HWY_INLINE std::size_t GatherFriction(const FrictionRows& a, FrictionBlock<Dim>& blk, std::size_t m,
                                      std::size_t lanes) {
  constexpr int S = FrictionBlock<Dim>::S;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = blk.i[k], jj = blk.j[k], q = blk.q[k];
    for (int c = 0; c < Dim; ++c) {
      blk.dv[c][k] = a.vp[Dim * i + c] - a.vp[Dim * jj + c];
      blk.u[c][k] = a.spring[Dim * SpringOf(a, q) + c];
    }
    for (int c = 0; c < S; ++c) blk.wi[c][k] = a.wp[S * i + c], blk.wj[c][k] = a.wp[S * jj + c];
    blk.ri[k] = 0.5 * a.diameter[i], blk.rj[k] = 0.5 * a.diameter[jj];
    blk.inv[k] = a.inv_dij[q], blk.m[k] = a.mass[q];
  }
  const std::size_t padded = Padded(m, lanes);
  for (std::size_t k = m; k < padded; ++k) {
    for (int c = 0; c < Dim; ++c) blk.d[c][k] = c == 0 ? 1.0 : 0.0, blk.dv[c][k] = 0.0, blk.u[c][k] = 0.0;
    for (int c = 0; c < S; ++c) blk.wi[c][k] = 0.0, blk.wj[c][k] = 0.0;
    blk.r2[k] = 1.0, blk.ri[k] = 0.5, blk.rj[k] = 0.5, blk.inv[k] = 1.0, blk.m[k] = 0.5;
  }
  return padded;
}

/// The law: kernel::friction_contact on the block's lanes (F, the updated spring and the
/// two torques back into the block); returns max_xi with the block's largest ξ folded in.
template <int Dim, class DF>
HWY_INLINE hn::Vec<DF> FrictionLaw(DF df, FrictionBlock<Dim>& blk, std::size_t m, std::size_t padded,
                                   const kernel::Params<hn::Vec<DF>>& law, hn::Vec<DF> max_xi) {
  using V = hn::Vec<DF>;
  constexpr int S = FrictionBlock<Dim>::S;
  for (std::size_t k = 0; k < padded; k += hn::Lanes(df)) {
    V d[Dim], dv[Dim], u[Dim], F[Dim], wi[S], wj[S], ti[S], tj[S], xi;
    for (int c = 0; c < Dim; ++c) {
      d[c] = hn::Load(df, blk.d[c] + k);
      dv[c] = hn::Load(df, blk.dv[c] + k);
      u[c] = hn::Load(df, blk.u[c] + k);
    }
    for (int c = 0; c < S; ++c) wi[c] = hn::Load(df, blk.wi[c] + k), wj[c] = hn::Load(df, blk.wj[c] + k);
    kernel::friction_contact<Dim>(d, hn::Load(df, blk.r2 + k), dv, wi, wj, hn::Load(df, blk.ri + k),
                                  hn::Load(df, blk.rj + k), hn::Load(df, blk.inv + k), hn::Load(df, blk.m + k), law, u,
                                  xi, F, ti, tj);
    max_xi = hn::Max(max_xi, hn::IfThenElseZero(hn::FirstN(df, m - k), xi));
    for (int c = 0; c < Dim; ++c) {
      hn::Store(u[c], df, blk.u[c] + k);
      hn::Store(F[c], df, blk.f[c] + k);
    }
    for (int c = 0; c < S; ++c) {
      hn::Store(ti[c], df, blk.ti[c] + k);
      hn::Store(tj[c], df, blk.tj[c] + k);
    }
  }
  return max_xi;
}

/// Sum: each grain's force and torque in pair order, the springs back, and the partner's
/// −F and torque into its slot or (partner sums) onto its sum. The open sums are copied
/// into locals: as members of the enclosing frame they would be reloaded after every
/// store through a pointer.
template <int Dim>
HWY_INLINE void SumFriction(const FrictionRows& a, const FrictionBlock<Dim>& blk, std::size_t m, OpenRow<Dim>& open,
                            std::size_t none) {
  constexpr int S = FrictionBlock<Dim>::S;
  constexpr std::size_t kSlot = Dim + S;
  double lf[Dim], lt[S];
  for (int c = 0; c < Dim; ++c) lf[c] = open.f[c];
  for (int c = 0; c < S; ++c) lt[c] = open.t[c];
  std::size_t lopen = open.grain;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = blk.i[k];
    if (i != lopen) {
      if (lopen != none) {
        for (int c = 0; c < Dim; ++c) a.own_force[Dim * lopen + c] = lf[c];
        for (int c = 0; c < S; ++c) a.own_torque[S * lopen + c] = lt[c];
      }
      for (int c = 0; c < Dim; ++c) lf[c] = 0.0;
      for (int c = 0; c < S; ++c) lt[c] = 0.0;
      lopen = i;
    }
    const std::uint32_t q = blk.q[k];
    for (int c = 0; c < Dim; ++c) lf[c] += blk.f[c][k], a.spring[Dim * SpringOf(a, q) + c] = blk.u[c][k];
    for (int c = 0; c < S; ++c) lt[c] += blk.ti[c][k];
    if (a.partner) {  // Σ (−F) and Σ τ_j, in pair order
      double* pf = a.partner + kSlot * static_cast<std::size_t>(blk.j[k]);
      for (int c = 0; c < Dim; ++c) pf[c] -= blk.f[c][k];
      for (int c = 0; c < S; ++c) pf[Dim + c] += blk.tj[c][k];
    } else {
      double* sf = a.slot_force + kSlot * static_cast<std::size_t>(a.mirror[q]);
      double* st = a.slot_torque + kSlot * static_cast<std::size_t>(a.mirror[q]);
      for (int c = 0; c < Dim; ++c) sf[c] = -blk.f[c][k];
      for (int c = 0; c < S; ++c) st[c] = blk.tj[c][k];
    }
  }
  for (int c = 0; c < Dim; ++c) open.f[c] = lf[c];
  for (int c = 0; c < S; ++c) open.t[c] = lt[c];
  open.grain = lopen;
}

/// Grain i's own sums zeroed as the pack reaches it: a grain without a touching pair
/// keeps these, and the sums of a grain with one are written only after its row.
template <int Dim>
HWY_INLINE void ZeroOwnSums(const FrictionRows& a, std::size_t i) {
  for (int c = 0; c < Dim; ++c) a.own_force[Dim * i + c] = 0.0;
  for (int c = 0; c < FrictionBlock<Dim>::S; ++c) a.own_torque[FrictionBlock<Dim>::S * i + c] = 0.0;
}

/// Pack, with the scalar loop's branch: each touching pair into the block; an apart
/// pair's zeros written at once. flush(m, gone) takes a full block.
template <int Dim, class Flush>
HWY_INLINE void PackTouching(const FrictionRows& a, FrictionBlock<Dim>& blk, std::size_t b, std::size_t e,
                             Flush&& flush) {
  std::size_t m = 0;  // the caller's count, passed by value (a shared count stays in memory)
  for (std::size_t i = b; i < e; ++i) {
    ZeroOwnSums<Dim>(a, i);
    const double* xi_pos = a.x + Dim * i;
    const double ri = 0.5 * a.diameter[i];
    for (std::uint32_t q = a.start[i], qe = a.start[i + 1]; q < qe; ++q) {
      const std::uint32_t jj = a.j[q];
      double d[Dim];
      const double r2 =
          PairR2<Dim>(xi_pos, a.x + Dim * jj, a.shift + Dim * a.image[q], [&](int c, double dc) { d[c] = dc; });
      const double dij = ri + 0.5 * a.diameter[jj];
      if (r2 >= dij * dij) {
        EndContact<Dim>(a, q);
        continue;
      }
      for (int c = 0; c < Dim; ++c) blk.d[c][m] = d[c];
      blk.r2[m] = r2, blk.q[m] = q, blk.i[m] = static_cast<std::uint32_t>(i), blk.j[m] = jj;
      if (++m == kBlock) flush(m, 0), m = 0;
    }
  }
  flush(m, 0);
}

/// Pack without a branch on touching: every pair packed and kept by advancing the count
/// when it touches; a pair that has just come apart (it touched at the last evaluation)
/// is listed in `gone`, whose zeros the flush writes.
template <int Dim, class Flush>
HWY_INLINE void PackTouchingBranchFree(const FrictionRows& a, FrictionBlock<Dim>& blk, std::size_t b, std::size_t e,
                                       Flush&& flush) {
  std::size_t m = 0, gone = 0;
  std::uint8_t* const touched = a.touched;
  for (std::size_t i = b; i < e; ++i) {
    ZeroOwnSums<Dim>(a, i);
    const double* xi_pos = a.x + Dim * i;
    const double ri = 0.5 * a.diameter[i];
    for (std::uint32_t q = a.start[i], qe = a.start[i + 1]; q < qe; ++q) {
      const std::uint32_t jj = a.j[q];
      const double r2 =
          PairR2<Dim>(xi_pos, a.x + Dim * jj, a.shift + Dim * a.image[q], [&](int c, double d) { blk.d[c][m] = d; });
      const double dij = ri + 0.5 * a.diameter[jj];
      const std::uint8_t now = r2 < dij * dij ? 1 : 0;
      blk.r2[m] = r2, blk.q[m] = q, blk.i[m] = static_cast<std::uint32_t>(i), blk.j[m] = jj;
      blk.gone[gone] = q;
      gone += touched[q] & (now ^ 1);
      touched[q] = now;
      m += now;
      if (m == kBlock || gone == kBlock) flush(m, gone), m = 0, gone = 0;
    }
  }
  flush(m, gone);
}

template <int Dim>
double FrictionRowsImpl(const FrictionRows& r, std::size_t b, std::size_t e) {
  constexpr int S = FrictionBlock<Dim>::S;
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  // A local copy: no store through its pointers can change it (a byte store may alias
  // anything), so its fields stay in registers.
  const FrictionRows a = r;
  const kernel::Params<V> law = LawParams(df, a);
  FrictionBlock<Dim> blk;
  V max_xi = law.zero;
  OpenRow<Dim> open{e};
  // Not inlined: inlined into the pack loop, it left the loop's pointers too few registers.
  auto flush = [&](const std::size_t m, const std::size_t gone) __attribute__((noinline)) {
    for (std::size_t k = 0; k < gone; ++k) EndContact<Dim>(a, blk.gone[k]);
    const std::size_t padded = GatherFriction<Dim>(a, blk, m, hn::Lanes(df));
    max_xi = FrictionLaw<Dim>(df, blk, m, padded, law, max_xi);
    SumFriction<Dim>(a, blk, m, open, e);
  };
  if (a.touched)
    PackTouchingBranchFree<Dim>(a, blk, b, e, flush);
  else
    PackTouching<Dim>(a, blk, b, e, flush);
  if (open.grain != e) {
    for (int c = 0; c < Dim; ++c) a.own_force[Dim * open.grain + c] = open.f[c];
    for (int c = 0; c < S; ++c) a.own_torque[S * open.grain + c] = open.t[c];
  }
  return hn::GetLane(hn::MaxOfLanes(df, max_xi));
}

double FrictionRows2(const FrictionRows& r, std::size_t b, std::size_t e) { return FrictionRowsImpl<2>(r, b, e); }
double FrictionRows3(const FrictionRows& r, std::size_t b, std::size_t e) { return FrictionRowsImpl<3>(r, b, e); }

}  // namespace HWY_NAMESPACE
}  // namespace sedonset
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sedonset {

HWY_EXPORT(FrictionRows2);
HWY_EXPORT(FrictionRows3);

double friction_rows_2d(const FrictionRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(FrictionRows2)(r, b, e);
}
double friction_rows_3d(const FrictionRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(FrictionRows3)(r, b, e);
}

}  // namespace sedonset
#endif
