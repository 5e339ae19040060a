// Compiled once per Highway target (foreach_target.h re-includes this file); see
// probe_simd.hpp. Built with -ffp-contract=off like packing.cpp: a fused multiply-add
// would round differently from the scalar reference.
#include "core/probe_simd.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/probe_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "fluid/geometry.hpp"

HWY_BEFORE_NAMESPACE();
namespace sedonset {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

/// geometry::acos_poly, lane by lane: the same operations in the same order.
template <class V>
HWY_INLINE V AcosPoly(V x) {
  using D = hn::DFromV<V>;
  const D df;
  const V half = hn::Set(df, 0.5);
  const V sign = hn::And(hn::SignBit(df), x);
  const V a = hn::Xor(x, sign);
  const auto small = hn::Lt(a, half);
  const V yy = hn::IfThenElse(small, hn::Mul(a, a), hn::Sub(half, hn::Mul(half, a)));
  const V y = hn::IfThenElse(small, a, hn::Sqrt(yy));
  // geometry::asin_poly(yy), Estrin's order, its coefficients
  const double* cf = geometry::kAsinPoly;
  const V x2 = hn::Mul(yy, yy), x4 = hn::Mul(x2, x2), x8 = hn::Mul(x4, x4);
  auto lin = [&](int k) { return hn::Add(hn::Mul(hn::Set(df, cf[k + 1]), yy), hn::Set(df, cf[k])); };
  const V p8 = hn::Add(hn::Mul(x2, lin(10)), lin(8));
  const V p4 = hn::Add(hn::Mul(x2, lin(6)), lin(4));
  const V p0 = hn::Add(hn::Mul(x2, lin(2)), lin(0));
  const V poly = hn::Add(hn::Mul(x8, p8), hn::Add(hn::Mul(x4, p4), p0));
  const V t = hn::Mul(poly, hn::Mul(y, yy));
  const V ty = hn::Add(t, y);
  const V z = hn::IfThenElse(
      small, hn::Sub(hn::Set(df, geometry::kHalfPi), hn::Add(hn::Xor(y, sign), hn::Xor(t, sign))), hn::Add(ty, ty));
  return hn::IfThenElse(hn::Or(small, hn::Ge(x, hn::Zero(df))), z, hn::Sub(hn::Set(df, kPi), z));
}

/// geometry::disk_lens(r1, r2, d), the same operations in the same order.
template <class V>
HWY_INLINE V DiskLens(V r1, V r2, V d) {
  using D = hn::DFromV<V>;
  const D df;
  const V one = hn::Set(df, 1.0), minus_one = hn::Set(df, -1.0), two = hn::Set(df, 2.0);
  const V dd = hn::Mul(d, d), r11 = hn::Mul(r1, r1), r22 = hn::Mul(r2, r2);
  const V c1 = hn::Min(hn::Max(hn::Div(hn::Sub(hn::Add(dd, r11), r22), hn::Mul(hn::Mul(two, d), r1)), minus_one), one);
  const V c2 = hn::Min(hn::Max(hn::Div(hn::Sub(hn::Add(dd, r22), r11), hn::Mul(hn::Mul(two, d), r2)), minus_one), one);
  const V k =
      hn::Mul(hn::Mul(hn::Mul(hn::Add(hn::Sub(r1, d), r2), hn::Sub(hn::Add(d, r1), r2)), hn::Add(hn::Sub(d, r1), r2)),
              hn::Add(hn::Add(d, r1), r2));
  return hn::Sub(hn::Add(hn::Mul(r11, AcosPoly(c1)), hn::Mul(r22, AcosPoly(c2))),
                 hn::Mul(hn::Set(df, 0.5), hn::Sqrt(hn::Max(hn::Zero(df), k))));
}

/// geometry::ball_lens(r1, r2, d, inv12d), the same operations in the same order.
template <class V>
HWY_INLINE V BallLens(V r1, V r2, V d, V inv12d) {
  using D = hn::DFromV<V>;
  const D df;
  const V sum = hn::Add(r1, r2);
  const V s = hn::Sub(sum, d);
  const V dr = hn::Sub(r1, r2);
  const V t = hn::Mul(hn::Mul(hn::Set(df, kPi), s), s);
  const V u = hn::Sub(hn::Add(hn::Mul(d, d), hn::Mul(hn::Mul(hn::Set(df, 2.0), d), sum)),
                      hn::Mul(hn::Mul(hn::Set(df, 3.0), dr), dr));
  return hn::Mul(hn::Mul(t, u), inv12d);
}

/// geometry::overlap<Dim>(r1, r2, d), lane by lane: 0 out of reach, the smaller body
/// when one holds the other, else the lens (the same operations in the same order).
template <int Dim, class V>
HWY_INLINE V Overlap(V r1, V r2, V d) {
  using D = hn::DFromV<V>;
  const D df;
  const auto out = hn::Ge(d, hn::Add(r1, r2));
  const auto holds = hn::Le(d, hn::Abs(hn::Sub(r1, r2)));
  const V rmin = hn::Min(r1, r2);
  V whole, lens;
  if constexpr (Dim == 3) {
    whole = hn::Mul(hn::Mul(hn::Mul(hn::Set(df, 4.0 / 3.0 * kPi), rmin), rmin), rmin);
    lens = BallLens(r1, r2, d, hn::Div(hn::Set(df, 1.0), hn::Mul(hn::Set(df, 12.0), d)));
  } else {
    whole = hn::Mul(hn::Mul(hn::Set(df, kPi), rmin), rmin);
    lens = DiskLens(r1, r2, d);
  }
  return hn::IfThenElse(out, hn::Zero(df), hn::IfThenElse(holds, whole, lens));
}

/// Pass 1 over grains [b, e) in Dim dimensions (x and shift with Dim entries per grain
/// and per image code), with the lens of that dimension; Lift: with the shifted probes'
/// terms (an instance apart, so that a pass without them does none of their work).
template <int Dim, bool Lift>
HWY_INLINE void ProbeRowsOf(const ProbeRows& r, std::size_t b, std::size_t e) {
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  const std::size_t lanes = hn::Lanes(df);
  // A block of a row's pairs: squared distance in (and, when only some pairs are
  // selected, the partner's radius and volume; else those are read in place), the two
  // covered measures out. 64 pairs cover most rows in one block (≈ 27 on average).
  constexpr std::size_t kBlock = 64;
  HWY_ALIGN double rj_b[kBlock], vj_b[kBlock], d2_b[kBlock], own_b[kBlock], cov_b[kBlock];
  // Lift: the squared distance without its vertical part, the vertical part, and the
  // four terms (i's probes below and above against grain j; j's against grain i).
  [[maybe_unused]] HWY_ALIGN double h2_b[kBlock], dz_b[kBlock], lo_b[kBlock], hi_b[kBlock], clo_b[kBlock],
      chi_b[kBlock];
  std::uint32_t q_b[kBlock];  // the pair of each block entry
  const V dl = hn::Set(df, r.d_large);
  for (std::size_t i = b; i < e; ++i) {
    const double ri = 0.5 * r.diameter[i];
    const double pi_s = ri + r.d_large;
    const V vri = hn::Set(df, ri), vpi = hn::Set(df, pi_s), vvi = hn::Set(df, r.volume[i]);
    const V zero = hn::Zero(df);
    [[maybe_unused]] const V one = hn::Set(df, 1.0), twelve = hn::Set(df, 12.0);  // 3D's 1/(12 d)
    const double* xi = r.x + Dim * i;
    double own = 0.0;
    [[maybe_unused]] double own_lo = 0.0, own_hi = 0.0;
    const bool every = !r.moved || r.moved[i];  // else only the pairs with a moved partner
    // A pair's squared distance at block entry k (its partner data are read in place).
    auto pack = [&](std::size_t k, std::uint32_t q) {
      const std::uint32_t jj = r.j[q];
      const double* s = r.shift + Dim * r.image[q];
      const double* xj = r.x + Dim * jj;
      const double dx = xi[0] - (xj[0] + s[0]);
      const double dy = xi[1] - (xj[1] + s[1]);
      if constexpr (Dim == 3) {
        const double dz = xi[2] - (xj[2] + s[2]);
        const double h2 = dx * dx + dy * dy;
        d2_b[k] = h2 + dz * dz;  // norm2's order
        if constexpr (Lift) h2_b[k] = h2, dz_b[k] = dz;
      } else {
        d2_b[k] = dx * dx + dy * dy;
        if constexpr (Lift) h2_b[k] = dx * dx, dz_b[k] = dy;  // the vertical is y
      }
    };
    for (std::uint32_t q = r.start[i], qe = r.start[i + 1]; q < qe;) {
      const std::uint32_t q0 = q;
      std::size_t m = 0;
      const double *rj_p = r.pair_rj + q0, *vj_p = r.pair_vj + q0;  // partner data by entry
      if (every) {  // the next kBlock pairs, in order (pair q0 + k at entry k)
        m = std::min<std::size_t>(kBlock, qe - q0);
        for (std::size_t k = 0; k < m; ++k) pack(k, q0 + static_cast<std::uint32_t>(k));
        q += static_cast<std::uint32_t>(m);
      } else {  // the next kBlock pairs with a moved partner (pair q_b[k] at entry k):
        // every pair is packed and kept by advancing m, with no branch to mispredict
        // (the moved partners are a scattered minority)
        for (; q < qe && m < kBlock; ++q) {
          q_b[m] = q;
          pack(m, q);
          rj_b[m] = r.pair_rj[q], vj_b[m] = r.pair_vj[q];
          m += r.moved[r.j[q]];
        }
        rj_p = rj_b, vj_p = vj_b;
      }
      const std::size_t padded = (m + lanes - 1) / lanes * lanes;
      for (std::size_t k = m; k < padded; ++k) {  // out of every reach: masked to 0
        d2_b[k] = 1e300;
        if constexpr (Lift) h2_b[k] = 1e300, dz_b[k] = 0.0;
        rj_b[k] = 0.5;  // (the packed entries' partner data; in place, the padding's)
        vj_b[k] = 0.0;
      }
      for (std::size_t k = 0; k < padded; k += lanes) {
        const V rj = hn::LoadU(df, rj_p + k), d2 = hn::Load(df, d2_b + k), vj = hn::LoadU(df, vj_p + k);
        const V pj = hn::Add(rj, dl);
        const V reach = hn::Add(vpi, rj);
        const auto out = hn::Ge(d2, hn::Mul(reach, reach));
        const V a = hn::Sub(vpi, rj), c = hn::Sub(pj, vri);
        const auto inside_i = hn::Le(d2, hn::Mul(a, a));  // grain j wholly in probe i
        const auto inside_j = hn::Le(d2, hn::Mul(c, c));  // grain i wholly in probe j
        const V dist = hn::Sqrt(d2);
        V own_v, cov_v;
        if constexpr (Dim == 3) {
          const V inv12d = hn::Div(one, hn::Mul(twelve, dist));
          own_v = hn::IfThenElse(inside_i, vj, BallLens(vpi, rj, dist, inv12d));
          cov_v = hn::IfThenElse(inside_j, vvi, BallLens(pj, vri, dist, inv12d));
        } else {
          own_v = hn::IfThenElse(inside_i, vj, DiskLens(vpi, rj, dist));
          cov_v = hn::IfThenElse(inside_j, vvi, DiskLens(pj, vri, dist));
        }
        hn::Store(hn::IfThenElse(out, zero, own_v), df, own_b + k);
        hn::Store(hn::IfThenElse(out, zero, cov_v), df, cov_b + k);
        if constexpr (Lift) {  // pair_terms's shifted probes: i's at x_i ∓ R_i ẑ, j's at x_j ∓ R_j ẑ
          const V h2 = hn::Load(df, h2_b + k), dz = hn::Load(df, dz_b + k);
          auto at = [&](V vz) { return hn::Sqrt(hn::Add(h2, hn::Mul(vz, vz))); };
          hn::Store(Overlap<Dim>(vpi, rj, at(hn::Sub(dz, vri))), df, lo_b + k);
          hn::Store(Overlap<Dim>(vpi, rj, at(hn::Add(dz, vri))), df, hi_b + k);
          hn::Store(Overlap<Dim>(pj, vri, at(hn::Add(dz, rj))), df, clo_b + k);
          hn::Store(Overlap<Dim>(pj, vri, at(hn::Sub(dz, rj))), df, chi_b + k);
        }
      }
      // The sums in pair order, as the scalar pass adds them (a pair out of reach adds
      // +0, which leaves a sum of non-negative terms unchanged).
      if (r.partner) {  // every pair, in pair order: straight onto the partners' sums
        for (std::size_t k = 0; k < m; ++k) own += own_b[k], r.partner[r.j[q0 + k]] += cov_b[k];
      } else {
        for (std::size_t k = 0; k < m; ++k) {
          own += own_b[k];
          r.cov[r.mirror[every ? q0 + k : q_b[k]]] = cov_b[k];
        }
      }
      if (r.own_pair)
        for (std::size_t k = 0; k < m; ++k) r.own_pair[every ? q0 + k : q_b[k]] = own_b[k];
      if constexpr (Lift)
        for (std::size_t k = 0; k < m; ++k) {
          const std::uint32_t q_k = every ? q0 + static_cast<std::uint32_t>(k) : q_b[k];
          own_lo += lo_b[k], own_hi += hi_b[k];
          r.cov_below[r.mirror[q_k]] = clo_b[k], r.cov_above[r.mirror[q_k]] = chi_b[k];
          if (r.own_pair_below) r.own_pair_below[q_k] = lo_b[k], r.own_pair_above[q_k] = hi_b[k];
        }
    }
    if (r.own) r.own[i] = own;
    if constexpr (Lift)
      if (r.own_below) r.own_below[i] = own_lo, r.own_above[i] = own_hi;
  }
}

void ProbeRowsBall(const ProbeRows& r, std::size_t b, std::size_t e) {
  r.cov_below ? ProbeRowsOf<3, true>(r, b, e) : ProbeRowsOf<3, false>(r, b, e);
}
void ProbeRowsDisk(const ProbeRows& r, std::size_t b, std::size_t e) {
  r.cov_below ? ProbeRowsOf<2, true>(r, b, e) : ProbeRowsOf<2, false>(r, b, e);
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace sedonset
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sedonset {

HWY_EXPORT(ProbeRowsBall);
HWY_EXPORT(ProbeRowsDisk);
HWY_EXPORT(TargetName);

void probe_rows_ball(const ProbeRows& r, std::size_t b, std::size_t e) { HWY_DYNAMIC_DISPATCH(ProbeRowsBall)(r, b, e); }

void probe_rows_disk(const ProbeRows& r, std::size_t b, std::size_t e) { HWY_DYNAMIC_DISPATCH(ProbeRowsDisk)(r, b, e); }

const char* probe_simd_target() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace sedonset
#endif
