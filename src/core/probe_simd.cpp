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

void ProbeRowsBall(const ProbeRows3& r, std::size_t b, std::size_t e) {
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  const std::size_t lanes = hn::Lanes(df);
  // A block of a row's pairs: partner radius and volume, squared distance in, the two
  // covered measures out. 64 pairs cover most rows in one block (≈ 27 on average).
  constexpr std::size_t kBlock = 64;
  HWY_ALIGN double rj_b[kBlock], vj_b[kBlock], d2_b[kBlock], own_b[kBlock], cov_b[kBlock];
  std::uint32_t q_b[kBlock];  // the pair of each block entry
  const V dl = hn::Set(df, r.d_large);
  for (std::size_t i = b; i < e; ++i) {
    const double ri = 0.5 * r.diameter[i];
    const double pi_s = ri + r.d_large;
    const V vri = hn::Set(df, ri), vpi = hn::Set(df, pi_s), vvi = hn::Set(df, r.volume[i]);
    const V zero = hn::Zero(df), one = hn::Set(df, 1.0), twelve = hn::Set(df, 12.0);
    const double xi = r.x[3 * i], yi = r.x[3 * i + 1], zi = r.x[3 * i + 2];
    double own = 0.0;
    const bool every = !r.moved || r.moved[i];  // else only the pairs with a moved partner
    auto pack = [&](std::size_t k, std::uint32_t q) {
      const std::uint32_t jj = r.j[q];
      const double* s = r.shift + 3 * r.image[q];
      const double dx = xi - (r.x[3 * jj] + s[0]);
      const double dy = yi - (r.x[3 * jj + 1] + s[1]);
      const double dz = zi - (r.x[3 * jj + 2] + s[2]);
      d2_b[k] = dx * dx + dy * dy + dz * dz;  // norm2's order
      rj_b[k] = 0.5 * r.diameter[jj];
      vj_b[k] = r.volume[jj];
    };
    for (std::uint32_t q = r.start[i], qe = r.start[i + 1]; q < qe;) {
      const std::uint32_t q0 = q;
      std::size_t m = 0;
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
          m += r.moved[r.j[q]];
        }
      }
      const std::size_t padded = (m + lanes - 1) / lanes * lanes;
      for (std::size_t k = m; k < padded; ++k) {  // out of every reach: masked to 0
        d2_b[k] = 1e300;
        rj_b[k] = 0.5;
        vj_b[k] = 0.0;
      }
      for (std::size_t k = 0; k < padded; k += lanes) {
        const V rj = hn::Load(df, rj_b + k), d2 = hn::Load(df, d2_b + k), vj = hn::Load(df, vj_b + k);
        const V pj = hn::Add(rj, dl);
        const V reach = hn::Add(vpi, rj);
        const auto out = hn::Ge(d2, hn::Mul(reach, reach));
        const V a = hn::Sub(vpi, rj), c = hn::Sub(pj, vri);
        const auto inside_i = hn::Le(d2, hn::Mul(a, a));  // grain j wholly in probe i
        const auto inside_j = hn::Le(d2, hn::Mul(c, c));  // grain i wholly in probe j
        const V dist = hn::Sqrt(d2);
        const V inv12d = hn::Div(one, hn::Mul(twelve, dist));
        const V own_v = hn::IfThenElse(inside_i, vj, BallLens(vpi, rj, dist, inv12d));
        const V cov_v = hn::IfThenElse(inside_j, vvi, BallLens(pj, vri, dist, inv12d));
        hn::Store(hn::IfThenElse(out, zero, own_v), df, own_b + k);
        hn::Store(hn::IfThenElse(out, zero, cov_v), df, cov_b + k);
      }
      // The sums in pair order, as the scalar pass adds them (a pair out of reach adds
      // +0, which leaves a sum of non-negative terms unchanged).
      for (std::size_t k = 0; k < m; ++k) {
        own += own_b[k];
        r.cov[r.mirror[every ? q0 + k : q_b[k]]] = cov_b[k];
      }
      if (r.own_pair)
        for (std::size_t k = 0; k < m; ++k) r.own_pair[every ? q0 + k : q_b[k]] = own_b[k];
    }
    if (r.own) r.own[i] = own;
  }
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace sedonset
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sedonset {

HWY_EXPORT(ProbeRowsBall);
HWY_EXPORT(TargetName);

void probe_rows_ball(const ProbeRows3& r, std::size_t b, std::size_t e) {
  HWY_DYNAMIC_DISPATCH(ProbeRowsBall)(r, b, e);
}

const char* probe_simd_target() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace sedonset
#endif
