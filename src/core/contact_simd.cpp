// Compiled once per Highway target (foreach_target.h re-includes this file); see
// contact_simd.hpp. Built with -ffp-contract=off like every file: a fused multiply-add
// would round differently from the scalar reference in engine_forces.cpp.
#include "core/contact_simd.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/contact_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstddef>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace sedonset {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

/// Vec's dot, `s = 0; s += a_k b_k …`: the leading 0 + a_0 b_0 turns a −0 product into
/// +0, so it is kept.
template <int Dim, class V>
HWY_INLINE V Dot(const V* a, const V* b, V zero) {
  V s = zero;
  for (int c = 0; c < Dim; ++c) s = hn::Add(s, hn::Mul(a[c], b[c]));
  return s;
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

template <int Dim>
double FrictionRowsImpl(const FrictionRows& r, std::size_t b, std::size_t e) {
  constexpr int S = Dim == 3 ? 3 : 1;     // components of a spin
  constexpr std::size_t kSlot = Dim + S;  // a slot: the partner's force, then its torque
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  const std::size_t lanes = hn::Lanes(df);
  // One block of touching pairs, packed in pair order (several rows, or part of one):
  // one object, so that the flush reaches every buffer from one pointer (a capture per
  // buffer left its loops too few registers).
  constexpr std::size_t kBlock = 64;
  struct alignas(64) Block {
    double d[Dim][kBlock], dv[Dim][kBlock], u[Dim][kBlock], f[Dim][kBlock];
    double wi[S][kBlock], wj[S][kBlock], ti[S][kBlock], tj[S][kBlock];
    double r2[kBlock], ri[kBlock], rj[kBlock], inv[kBlock], m[kBlock];
    std::uint32_t q[kBlock], i[kBlock], j[kBlock];
    std::uint32_t gone[kBlock];  // pairs that have just come apart
  };
  Block blk;

  const V zero = hn::Zero(df), one = hn::Set(df, 1.0), three = hn::Set(df, 3.0);
  const V K = hn::Set(df, r.stiffness), gamma = hn::Set(df, r.gamma), mu = hn::Set(df, r.mu);
  const V dt = hn::Set(df, r.dt), tiny = hn::Set(df, 1e-12);
  V max_xi = zero;

  // Local copies of the arrays: stores through one pointer would otherwise make the
  // compiler reload the others from `r` after each (they might alias it).
  const double* const x = r.x;
  const double* const vp = r.vp;
  const double* const wp = r.wp;
  const double* const diameter = r.diameter;
  const std::uint32_t* const start = r.start;
  const std::uint32_t* const jl = r.j;
  const std::uint32_t* const mirror = r.mirror;
  const std::uint8_t* const image = r.image;
  const double* const shift = r.shift;
  const double* const inv_dij_p = r.inv_dij;
  const double* const mass = r.mass;
  double* const spring = r.spring;
  const std::uint32_t* const spring_q = r.spring_q;
  // A pair's spring: the list pair's own when the rows are a sub-list (near rows).
  const auto spring_of = [spring_q](std::size_t q) -> std::size_t { return spring_q ? spring_q[q] : q; };
  double* const own_force = r.own_force;
  double* const own_torque = r.own_torque;
  double* const slot_force = r.slot_force;
  double* const slot_torque = r.slot_torque;
  double* const partner = r.partner;

  // The grain whose sums are open, and the sums (they span blocks when a row does).
  std::size_t open = e;
  double fi[Dim] = {}, ti[S] = {};
  auto close = [&]() {
    if (open == e) return;
    for (int c = 0; c < Dim; ++c) own_force[Dim * open + c] = fi[c], fi[c] = 0.0;
    for (int c = 0; c < S; ++c) own_torque[S * open + c] = ti[c], ti[c] = 0.0;
  };

  // The block's pairs on whole vectors, the scalar loop's operations lane by lane; then
  // the sums in pair order and the slots. (m, the block's pairs, is the caller's local
  // and the flush is not inlined, as in NormalRowsImpl below.)
  auto flush = [&](const std::size_t m, const std::size_t gone) __attribute__((noinline)) {
    auto &d_b = blk.d, &dv_b = blk.dv, &u_b = blk.u, &f_b = blk.f;
    auto &wi_b = blk.wi, &wj_b = blk.wj, &ti_b = blk.ti, &tj_b = blk.tj;
    auto &r2_b = blk.r2, &ri_b = blk.ri, &rj_b = blk.rj, &inv_b = blk.inv, &m_b = blk.m;
    auto &q_b = blk.q, &i_b = blk.i, &j_b = blk.j, &gone_b = blk.gone;
    // Pairs that have just come apart: the history ends, and their slots are zero (with
    // partner sums there are no slots).
    for (std::size_t k = 0; k < gone; ++k) {
      const std::size_t q = gone_b[k];
      const std::size_t u = spring_of(q);
      for (int c = 0; c < Dim; ++c) spring[Dim * u + c] = 0.0;
      if (partner) continue;
      double* sf = slot_force + kSlot * static_cast<std::size_t>(mirror[q]);
      double* st = slot_torque + kSlot * static_cast<std::size_t>(mirror[q]);
      for (int c = 0; c < Dim; ++c) sf[c] = 0.0;
      for (int c = 0; c < S; ++c) st[c] = 0.0;
    }
    // The rest of each touching pair's data, in a loop without branches.
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = i_b[k], jj = j_b[k], q = q_b[k];
      for (int c = 0; c < Dim; ++c) {
        dv_b[c][k] = vp[Dim * i + c] - vp[Dim * jj + c];
        u_b[c][k] = spring[Dim * spring_of(q) + c];
      }
      for (int c = 0; c < S; ++c) wi_b[c][k] = wp[S * i + c], wj_b[c][k] = wp[S * jj + c];
      ri_b[k] = 0.5 * diameter[i], rj_b[k] = 0.5 * diameter[jj], inv_b[k] = inv_dij_p[q], m_b[k] = mass[q];
    }
    const std::size_t padded = (m + lanes - 1) / lanes * lanes;
    for (std::size_t k = m; k < padded; ++k) {  // harmless values, never read back
      for (int c = 0; c < Dim; ++c) d_b[c][k] = c == 0 ? 1.0 : 0.0, dv_b[c][k] = 0.0, u_b[c][k] = 0.0;
      for (int c = 0; c < S; ++c) wi_b[c][k] = 0.0, wj_b[c][k] = 0.0;
      r2_b[k] = 1.0, ri_b[k] = 0.5, rj_b[k] = 0.5, inv_b[k] = 1.0, m_b[k] = 0.5;
    }
    for (std::size_t k = 0; k < padded; k += lanes) {
      V d[Dim], dv[Dim], nrm[Dim], u[Dim], vc[Dim], F[Dim], Ft[Dim];
      for (int c = 0; c < Dim; ++c) {
        d[c] = hn::Load(df, d_b[c] + k);
        dv[c] = hn::Load(df, dv_b[c] + k);
        u[c] = hn::Load(df, u_b[c] + k);
      }
      const V dist = hn::Sqrt(hn::Load(df, r2_b + k));
      const V inv = hn::Div(one, dist);
      for (int c = 0; c < Dim; ++c) nrm[c] = hn::Mul(d[c], inv);
      const V inv_dij = hn::Load(df, inv_b + k);
      const V xi = hn::Sub(one, hn::Mul(dist, inv_dij));
      max_xi = hn::Max(max_xi, hn::IfThenElseZero(hn::FirstN(df, m - k), xi));
      const V vn = Dot<Dim>(dv, nrm, zero);
      const V fn = hn::Sub(hn::Mul(K, xi), hn::Mul(hn::Mul(gamma, hn::Load(df, m_b + k)), vn));  // NormalLaw::force
      for (int c = 0; c < Dim; ++c) F[c] = hn::Mul(nrm[c], fn);
      // The contact point's velocity: v_c = Δv − (a_i ω_i + a_j ω_j) × n, v_t = v_c − (v_c·n) n.
      const V omx = hn::Sub(one, xi);
      const V ai = hn::Mul(hn::Load(df, ri_b + k), omx), aj = hn::Mul(hn::Load(df, rj_b + k), omx);
      V w[S];
      for (int c = 0; c < S; ++c)
        w[c] = hn::Add(hn::Mul(hn::Load(df, wi_b[c] + k), ai), hn::Mul(hn::Load(df, wj_b[c] + k), aj));
      if constexpr (Dim == 3) {  // cross(w, n)
        vc[0] = hn::Sub(dv[0], hn::Sub(hn::Mul(w[1], nrm[2]), hn::Mul(w[2], nrm[1])));
        vc[1] = hn::Sub(dv[1], hn::Sub(hn::Mul(w[2], nrm[0]), hn::Mul(w[0], nrm[2])));
        vc[2] = hn::Sub(dv[2], hn::Sub(hn::Mul(w[0], nrm[1]), hn::Mul(w[1], nrm[0])));
      } else {  // spin_cross(w, n) = (−w n_z, w n_x)
        vc[0] = hn::Sub(dv[0], hn::Mul(hn::Neg(w[0]), nrm[1]));
        vc[1] = hn::Sub(dv[1], hn::Mul(w[0], nrm[0]));
      }
      const V vcn = Dot<Dim>(vc, nrm, zero);
      // TangentialLaw::update, its branches as masks.
      const V kt = hn::Div(hn::Mul(K, inv_dij), three);
      const V fel = hn::Mul(K, hn::IfThenElse(hn::Lt(xi, zero), zero, xi));  // K std::max(ξ, 0)
      const V un = Dot<Dim>(u, nrm, zero);
      const auto turned = hn::Ne(un, zero);
      const V len2 = Dot<Dim>(u, u, zero);
      const V t2 = hn::Sub(len2, hn::Mul(un, un));
      const auto restore = hn::And(turned, hn::Gt(hn::Mul(un, un), hn::Mul(tiny, len2)));
      const V scale = hn::IfThenElse(hn::Gt(t2, zero), hn::Sqrt(hn::Div(len2, t2)), zero);
      for (int c = 0; c < Dim; ++c) {
        V up = hn::Sub(u[c], hn::Mul(nrm[c], un));
        up = hn::IfThenElse(restore, hn::Mul(up, scale), up);
        u[c] = hn::IfThenElse(turned, up, u[c]);
        u[c] = hn::Add(u[c], hn::Mul(hn::Sub(vc[c], hn::Mul(nrm[c], vcn)), dt));
      }
      const V cap = hn::Mul(mu, fel);
      const V f2 = hn::Mul(hn::Mul(kt, kt), Dot<Dim>(u, u, zero));
      const auto slide = hn::Gt(f2, hn::Mul(cap, cap));
      const V cut = hn::Div(cap, hn::Sqrt(f2));
      const V nkt = hn::Neg(kt);
      for (int c = 0; c < Dim; ++c) {
        u[c] = hn::IfThenElse(slide, hn::Mul(u[c], cut), u[c]);
        hn::Store(u[c], df, u_b[c] + k);
        Ft[c] = hn::Mul(u[c], nkt);
        hn::Store(hn::Add(F[c], Ft[c]), df, f_b[c] + k);
      }
      // Torques (−a_i n) × F^t on i and −a_j n × F^t on j.
      V nxf[S];
      if constexpr (Dim == 3) {
        nxf[0] = hn::Sub(hn::Mul(nrm[1], Ft[2]), hn::Mul(nrm[2], Ft[1]));
        nxf[1] = hn::Sub(hn::Mul(nrm[2], Ft[0]), hn::Mul(nrm[0], Ft[2]));
        nxf[2] = hn::Sub(hn::Mul(nrm[0], Ft[1]), hn::Mul(nrm[1], Ft[0]));
      } else {
        nxf[0] = hn::Sub(hn::Mul(nrm[0], Ft[1]), hn::Mul(nrm[1], Ft[0]));
      }
      const V nai = hn::Neg(ai), naj = hn::Neg(aj);
      for (int c = 0; c < S; ++c) {
        hn::Store(hn::Mul(nxf[c], nai), df, ti_b[c] + k);
        hn::Store(hn::Mul(nxf[c], naj), df, tj_b[c] + k);
      }
    }
    // The sums in registers (as members of the enclosing frame they would be reloaded
    // after every store through a pointer).
    double lf[Dim], lt[S];
    for (int c = 0; c < Dim; ++c) lf[c] = fi[c];
    for (int c = 0; c < S; ++c) lt[c] = ti[c];
    std::size_t lopen = open;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = i_b[k];
      if (i != lopen) {
        if (lopen != e) {
          for (int c = 0; c < Dim; ++c) own_force[Dim * lopen + c] = lf[c];
          for (int c = 0; c < S; ++c) own_torque[S * lopen + c] = lt[c];
        }
        for (int c = 0; c < Dim; ++c) lf[c] = 0.0;
        for (int c = 0; c < S; ++c) lt[c] = 0.0;
        lopen = i;
      }
      const std::uint32_t q = q_b[k];
      for (int c = 0; c < Dim; ++c) lf[c] += f_b[c][k], spring[Dim * spring_of(q) + c] = u_b[c][k];
      for (int c = 0; c < S; ++c) lt[c] += ti_b[c][k];
      if (partner) {  // the partner's sums: Σ (−F) and Σ τ_j, in pair order
        double* pf = partner + kSlot * static_cast<std::size_t>(j_b[k]);
        for (int c = 0; c < Dim; ++c) pf[c] -= f_b[c][k];
        for (int c = 0; c < S; ++c) pf[Dim + c] += tj_b[c][k];
      } else {
        double* sf = slot_force + kSlot * static_cast<std::size_t>(mirror[q]);
        double* st = slot_torque + kSlot * static_cast<std::size_t>(mirror[q]);
        for (int c = 0; c < Dim; ++c) sf[c] = -f_b[c][k];
        for (int c = 0; c < S; ++c) st[c] = tj_b[c][k];
      }
    }
    for (int c = 0; c < Dim; ++c) fi[c] = lf[c];
    for (int c = 0; c < S; ++c) ti[c] = lt[c];
    open = lopen;
  };

  std::size_t m = 0, gone = 0;  // pairs in the block, and pairs just come apart
  std::uint8_t* const touched = r.touched;
  for (std::size_t i = b; i < e; ++i) {
    // Zero first: a grain without a touching pair keeps these.
    for (int c = 0; c < Dim; ++c) own_force[Dim * i + c] = 0.0;
    for (int c = 0; c < S; ++c) own_torque[S * i + c] = 0.0;
    const double* xi_pos = x + Dim * i;
    const double ri = 0.5 * diameter[i];
    if (touched) {  // branch-free: every pair packed, kept when it touches
      for (std::uint32_t q = start[i], qe = start[i + 1]; q < qe; ++q) {
        const std::uint32_t jj = jl[q];
        const double r2 =
            PairR2<Dim>(xi_pos, x + Dim * jj, shift + Dim * image[q], [&](int c, double d) { blk.d[c][m] = d; });
        const double rj = 0.5 * diameter[jj];
        const double dij = ri + rj;
        const std::uint8_t now = r2 < dij * dij ? 1 : 0;
        blk.r2[m] = r2, blk.q[m] = q, blk.i[m] = static_cast<std::uint32_t>(i), blk.j[m] = jj;
        blk.gone[gone] = q;
        gone += touched[q] & (now ^ 1);
        touched[q] = now;
        m += now;
        if (m == kBlock || gone == kBlock) flush(m, gone), m = 0, gone = 0;
      }
      continue;
    }
    for (std::uint32_t q = start[i], qe = start[i + 1]; q < qe; ++q) {
      const std::uint32_t jj = jl[q];
      double d[Dim];
      const double r2 = PairR2<Dim>(xi_pos, x + Dim * jj, shift + Dim * image[q], [&](int c, double dc) { d[c] = dc; });
      const double rj = 0.5 * diameter[jj];
      const double dij = ri + rj;
      if (r2 >= dij * dij) {  // not touching: the history ends and the slots are zero
        const std::size_t u = spring_of(q);
        for (int c = 0; c < Dim; ++c) spring[Dim * u + c] = 0.0;
        if (partner) continue;
        double* sf = slot_force + kSlot * static_cast<std::size_t>(mirror[q]);
        double* st = slot_torque + kSlot * static_cast<std::size_t>(mirror[q]);
        for (int c = 0; c < Dim; ++c) sf[c] = 0.0;
        for (int c = 0; c < S; ++c) st[c] = 0.0;
        continue;
      }
      for (int c = 0; c < Dim; ++c) blk.d[c][m] = d[c];
      blk.r2[m] = r2, blk.q[m] = q, blk.i[m] = static_cast<std::uint32_t>(i), blk.j[m] = jj;
      if (++m == kBlock) flush(m, 0), m = 0;
    }
  }
  flush(m, gone);
  close();
  return hn::GetLane(hn::MaxOfLanes(df, max_xi));
}

/// The normal law, F = [K ξ − γ m_ij (Δv·n)] n (NormalLaw::force; kRelative: minus
/// γ m_ij times Δv's tangential part), on the lanes at k of a block holding d, Δv, r²,
/// 1/D_ij and m_ij per pair: F into the block's f, +0 in the lanes off `keep`, and the
/// largest ξ of the kept lanes folded into max_xi (returned).
template <int Dim, bool kRelative, class DF, class Blk, class M>
HWY_INLINE hn::Vec<DF> NormalLawLanes(DF df, Blk& blk, std::size_t k, M keep, hn::Vec<DF> K, hn::Vec<DF> gamma,
                                      hn::Vec<DF> max_xi) {
  using V = hn::Vec<DF>;
  const V zero = hn::Zero(df), one = hn::Set(df, 1.0);
  V nrm[Dim], dv[Dim];
  const V dist = hn::Sqrt(hn::Load(df, blk.r2 + k));
  const V inv = hn::Div(one, dist);
  for (int c = 0; c < Dim; ++c) {
    nrm[c] = hn::Mul(hn::Load(df, blk.d[c] + k), inv);
    dv[c] = hn::Load(df, blk.dv[c] + k);
  }
  const V xi = hn::Sub(one, hn::Mul(dist, hn::Load(df, blk.inv + k)));
  const V vn = Dot<Dim>(dv, nrm, zero);
  const V gm = hn::Mul(gamma, hn::Load(df, blk.m + k));
  const V fn = hn::Sub(hn::Mul(K, xi), hn::Mul(gm, vn));  // NormalLaw::force
  for (int c = 0; c < Dim; ++c) {
    V F = hn::Mul(nrm[c], fn);
    if constexpr (kRelative) F = hn::Sub(F, hn::Mul(hn::Sub(dv[c], hn::Mul(nrm[c], vn)), gm));
    hn::Store(hn::IfThenElseZero(keep, F), df, blk.f[c] + k);
  }
  return hn::Max(max_xi, hn::IfThenElseZero(keep, xi));
}

/// The frictionless pass (and its whole-velocity damping, kRelative), branch-free: a
/// scalar loop packs every listed pair and keeps it by advancing the block's count only
/// when it touches, so no branch depends on which pairs touch (a coin toss for the
/// predictor in a bed whose contacts open and close; see contact_simd.hpp).
template <int Dim, bool kRelative>
double NormalRowsImpl(const FrictionRows& r, std::size_t b, std::size_t e) {
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  const std::size_t lanes = hn::Lanes(df);
  constexpr std::size_t kBlock = 64;
  // A pair is packed at entry m before the count says whether it is kept (m < kBlock
  // then: a full block is flushed at once).
  struct alignas(64) Block {  // one object, as in FrictionRowsImpl
    double d[Dim][kBlock], dv[Dim][kBlock], f[Dim][kBlock];
    double r2[kBlock], inv[kBlock], m[kBlock];
    std::uint32_t q[kBlock], i[kBlock];
  };
  Block blk;

  V max_xi = hn::Zero(df);
  const V K = hn::Set(df, r.stiffness), gamma = hn::Set(df, r.gamma);

  // Local copies of the arrays (stores through one pointer would otherwise make the
  // compiler reload the others from `r`).
  const double* const x = r.x;
  const double* const vp = r.vp;
  const double* const diameter = r.diameter;
  const std::uint32_t* const start = r.start;
  const std::uint32_t* const jl = r.j;
  const std::uint32_t* const mirror = r.mirror;
  const std::uint8_t* const image = r.image;
  const double* const shift = r.shift;
  const double* const inv_dij_p = r.inv_dij;
  const double* const mass = r.mass;
  double* const own_force = r.own_force;
  double* const slot_force = r.slot_force;
  double* const partner = r.partner;

  // The block's m pairs. m is the caller's local, not captured: a count that the lambda
  // shares by reference was kept in memory, so each pair's count waited for the store of
  // the last one (perf put a quarter of the pass there). And the flush is not inlined:
  // inlined into the pack loop, it left the loop's pointers too few registers.
  auto flush = [&](const std::size_t m) __attribute__((noinline)) {
    auto &d_b = blk.d, &dv_b = blk.dv, &f_b = blk.f;
    auto &r2_b = blk.r2, &inv_b = blk.inv, &m_b = blk.m;
    auto &q_b = blk.q, &i_b = blk.i;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = i_b[k], q = q_b[k], jj = jl[q];
      const double* s = shift + Dim * image[q];
      double r2 = 0.0;  // again, as the pack found it: the same operations
      for (int c = 0; c < Dim; ++c) {
        const double d = x[Dim * i + c] - (x[Dim * jj + c] + s[c]);
        d_b[c][k] = d, r2 += d * d;
        dv_b[c][k] = vp[Dim * i + c] - vp[Dim * jj + c];
      }
      r2_b[k] = r2;
      inv_b[k] = inv_dij_p[q], m_b[k] = mass[q];
    }
    const std::size_t padded = (m + lanes - 1) / lanes * lanes;
    for (std::size_t k = m; k < padded; ++k) {  // harmless values, never read back
      for (int c = 0; c < Dim; ++c) d_b[c][k] = c == 0 ? 1.0 : 0.0, dv_b[c][k] = 0.0;
      r2_b[k] = 1.0, inv_b[k] = 1.0, m_b[k] = 0.5;
    }
    for (std::size_t k = 0; k < padded; k += lanes)
      max_xi = NormalLawLanes<Dim, kRelative>(df, blk, k, hn::FirstN(df, m - k), K, gamma, max_xi);
    // The sums in pair order, in memory (a grain's row may span blocks), and the slots
    // or the partners' sums.
    if (partner) {
      for (std::size_t k = 0; k < m; ++k) {
        double* fi = own_force + Dim * static_cast<std::size_t>(i_b[k]);
        double* pj = partner + Dim * static_cast<std::size_t>(jl[q_b[k]]);
        for (int c = 0; c < Dim; ++c) fi[c] += f_b[c][k], pj[c] -= f_b[c][k];
      }
      return;
    }
    for (std::size_t k = 0; k < m; ++k) {
      double* fi = own_force + Dim * static_cast<std::size_t>(i_b[k]);
      double* sf = slot_force + Dim * static_cast<std::size_t>(mirror[q_b[k]]);
      for (int c = 0; c < Dim; ++c) fi[c] += f_b[c][k], sf[c] = -f_b[c][k];
    }
  };

  std::size_t m = 0;  // pairs in the block
  for (std::size_t i = b; i < e; ++i) {
    for (int c = 0; c < Dim; ++c) own_force[Dim * i + c] = 0.0;
    const double* xi_pos = x + Dim * i;
    const double ri = 0.5 * diameter[i];
    for (std::uint32_t q = start[i], qe = start[i + 1]; q < qe; ++q) {
      const std::uint32_t jj = jl[q];
      const double r2 = PairR2<Dim>(xi_pos, x + Dim * jj, shift + Dim * image[q], [](int, double) {});
      const double rj = 0.5 * diameter[jj];
      const double dij = ri + rj;
      // Two stores whose address waits for the count; the touching pairs' geometry is
      // found again in the flush (as many stores per pair here cost more than that).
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
/// test r² < D_ij² as a mask (an apart pair's force +0), then the sums and the partners'
/// sums or slots in pair order. No branch depends on which pairs touch or on where a
/// row ends. The touching pairs' forces are NormalRowsImpl's, added in the same order;
/// an apart pair adds +0, which changes no bit of a sum that starts at +0 (contact_simd.hpp).
template <int Dim, bool kRelative>
double NormalPairsImpl(const FrictionRows& r, std::size_t b, std::size_t e) {
  const hn::ScalableTag<double> df;
  using V = hn::Vec<decltype(df)>;
  const std::size_t lanes = hn::Lanes(df);
  constexpr std::size_t kBlock = 64;
  struct alignas(64) Block {  // one object, as in FrictionRowsImpl
    double d[Dim][kBlock], dv[Dim][kBlock], f[Dim][kBlock];
    double r2[kBlock], ri[kBlock], rj[kBlock], inv[kBlock], m[kBlock];
  };
  Block blk;

  V max_xi = hn::Zero(df);
  const V K = hn::Set(df, r.stiffness), gamma = hn::Set(df, r.gamma);

  // A local copy: no store through its pointers can change it, so its fields stay in
  // registers (through `r`, the compiler would reload them after every store).
  const FrictionRows a = r;
  const std::uint32_t* const jl = a.j;

  for (std::size_t k = Dim * b; k < Dim * e; ++k) a.own_force[k] = 0.0;
  const std::size_t q_end = a.start[e];
  for (std::size_t q0 = a.start[b]; q0 < q_end; q0 += kBlock) {
    const std::size_t m = q_end - q0 < kBlock ? q_end - q0 : kBlock;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t q = q0 + k, i = a.row_of[q], jj = jl[q];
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
    const std::size_t padded = (m + lanes - 1) / lanes * lanes;
    for (std::size_t k = m; k < padded; ++k) {  // apart, never read back
      for (int c = 0; c < Dim; ++c) blk.d[c][k] = c == 0 ? 1.0 : 0.0, blk.dv[c][k] = 0.0;
      blk.r2[k] = 1.0, blk.ri[k] = 0.0, blk.rj[k] = 0.0, blk.inv[k] = 1.0, blk.m[k] = 0.5;
    }
    for (std::size_t k = 0; k < padded; k += lanes) {
      const V dij = hn::Add(hn::Load(df, blk.ri + k), hn::Load(df, blk.rj + k));
      const auto touch = hn::Lt(hn::Load(df, blk.r2 + k), hn::Mul(dij, dij));  // the scalar loop's r² < D_ij²
      max_xi = NormalLawLanes<Dim, kRelative>(df, blk, k, touch, K, gamma, max_xi);
    }
    if (a.partner) {
      for (std::size_t k = 0; k < m; ++k) {
        double* fi = a.own_force + Dim * static_cast<std::size_t>(a.row_of[q0 + k]);
        double* pj = a.partner + Dim * static_cast<std::size_t>(jl[q0 + k]);
        for (int c = 0; c < Dim; ++c) fi[c] += blk.f[c][k], pj[c] -= blk.f[c][k];
      }
      continue;
    }
    for (std::size_t k = 0; k < m; ++k) {
      double* fi = a.own_force + Dim * static_cast<std::size_t>(a.row_of[q0 + k]);
      double* sf = a.slot_force + Dim * static_cast<std::size_t>(a.mirror[q0 + k]);
      for (int c = 0; c < Dim; ++c) fi[c] += blk.f[c][k], sf[c] = -blk.f[c][k];
    }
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

double FrictionRows2(const FrictionRows& r, std::size_t b, std::size_t e) { return FrictionRowsImpl<2>(r, b, e); }
double FrictionRows3(const FrictionRows& r, std::size_t b, std::size_t e) { return FrictionRowsImpl<3>(r, b, e); }

}  // namespace HWY_NAMESPACE
}  // namespace sedonset
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sedonset {

HWY_EXPORT(FrictionRows2);
HWY_EXPORT(FrictionRows3);
HWY_EXPORT(NormalRows2);
HWY_EXPORT(NormalRows3);

double friction_rows_2d(const FrictionRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(FrictionRows2)(r, b, e);
}
double friction_rows_3d(const FrictionRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(FrictionRows3)(r, b, e);
}
double normal_rows_2d(const FrictionRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(NormalRows2)(r, b, e);
}
double normal_rows_3d(const FrictionRows& r, std::size_t b, std::size_t e) {
  return HWY_DYNAMIC_DISPATCH(NormalRows3)(r, b, e);
}

}  // namespace sedonset
#endif
