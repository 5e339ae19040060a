#include "core/packing.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "core/probe_simd.hpp"
#include "fluid/geometry.hpp"

namespace sedonset {

namespace {

/// One probe-list pair q of grain i, scalar: the part of its partner j in i's probe (and,
/// with lift, in i's two shifted probes) is returned for i; the part of i in j's probes
/// is written to j's slot. The reference every other kernel must equal.
struct OwnTerms {
  double phi = 0.0, below = 0.0, above = 0.0;
};

template <int D, PhiMode M>
inline OwnTerms pair_terms(const Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift,
                           PackingScratch& scratch, std::size_t i, std::uint32_t q) {
  constexpr int Z = kZ<D>;
  const PairList& list = nl.probe();
  OwnTerms t;
  const double ri = 0.5 * g.diameter[i];
  const double pi = ri + d_large;
  const std::uint32_t j = list.j[q];
  const std::uint32_t sj = list.mirror[q];
  const double rj = 0.5 * g.diameter[j];
  const double pj = rj + d_large;
  const Vec<D> d = g.x[i] - (g.x[j] + nl.shift(list.image[q]));
  const double d2 = norm2(d);
  double& cov = scratch.phi[sj];
  // Probe i ∩ grain j and probe j ∩ grain i; both probes reach the other grain out to
  // the same distance, pi + rj = pj + ri. Every test is on d², known before the root,
  // and a neighbour inside the other's probe needs no root at all. (A third of the
  // listed pairs are out of reach, so skipping their root and division wins over the
  // mispredictions of the branch: docs/PERFORMANCE.md, "Tried and not kept".)
  const double in_i = (pi - rj) * (pi - rj), in_j = (pj - ri) * (pj - ri);
  if constexpr (M == PhiMode::kCentres) {
    t.phi = d2 < pi * pi ? g.volume[j] : 0.0;
    cov = d2 < pj * pj ? g.volume[i] : 0.0;
  } else if (d2 >= (pi + rj) * (pi + rj)) {
    cov = 0.0;
  } else if (d2 <= in_i && d2 <= in_j) {
    t.phi = g.volume[j];
    cov = g.volume[i];
  } else {
    const double dist = std::sqrt(d2);
    if constexpr (D == 3) {
      const double inv12d = 1.0 / (12.0 * dist);
      t.phi = d2 <= in_i ? g.volume[j] : geometry::ball_lens(pi, rj, dist, inv12d);
      cov = d2 <= in_j ? g.volume[i] : geometry::ball_lens(pj, ri, dist, inv12d);
    } else {
      t.phi = d2 <= in_i ? g.volume[j] : geometry::disk_lens(pi, rj, dist);
      cov = d2 <= in_j ? g.volume[i] : geometry::disk_lens(pj, ri, dist);
    }
  }
  if (!lift) return t;
  // Lift probes sit R_i below/above their grain: they reach one radius further.
  const double lift_reach = pi + rj + std::max(ri, rj);
  if (d2 >= lift_reach * lift_reach) {
    scratch.below[sj] = scratch.above[sj] = 0.0;
    return t;
  }
  using geometry::overlap;
  Vec<D> dlo = d, dhi = d;  // probe centre minus the other grain's centre
  dlo[Z] -= ri;
  dhi[Z] += ri;
  t.below = overlap<D>(pi, rj, norm(dlo));
  t.above = overlap<D>(pi, rj, norm(dhi));
  Vec<D> elo = d, ehi = d;  // j's probes at x_j ∓ R_j ẑ, seen from x_i: −(d ± R_j ẑ)
  elo[Z] += rj;
  ehi[Z] -= rj;
  scratch.below[sj] = overlap<D>(pj, ri, norm(elo));
  scratch.above[sj] = overlap<D>(pj, ri, norm(ehi));
  return t;
}

/// Pass 1 of the probe pass, scalar, over every pair: each grain's own terms summed in
/// pair order (adding a 0 for a pair out of reach changes no bit of a sum ≥ +0), and with
/// `keep` also kept per pair (local_packing_moved).
template <int D, PhiMode M>
void pass1_scalar(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, PackingScratch& scratch, int T,
                  bool keep) {
  const PairList& list = nl.probe();
  parallel_for(T, g.size(), [&](std::size_t i) {
    OwnTerms own;
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      const OwnTerms t = pair_terms<D, M>(g, nl, d_large, lift, scratch, i, q);
      own.phi += t.phi;
      if (lift) own.below += t.below, own.above += t.above;
      if (keep) {
        scratch.own_pair[q] = t.phi;
        if (lift) scratch.own_pair_below[q] = t.below, scratch.own_pair_above[q] = t.above;
      }
    }
    // Parked in the outputs until pass 2 adds the slots.
    g.phi[i] = own.phi;
    if (lift) {
      g.lift[i] = own.below;
      scratch.own_above[i] = own.above;
    }
  });
}

/// Pass 2, over grains: own sum, then the slots in slot order.
/// `only` (per grain, or null for every grain): the grains to finish; the others keep
/// their φ and lift.
/// `partner` (or null: the slots): the partner sums of pass 1, zeroed once read.
template <int D, PhiMode M>
void finish_packing(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, PackingScratch& scratch, int T,
                    const unsigned char* only = nullptr, double* partner = nullptr) {
  // The part of the probe below the floor counts as covered; grain i itself lies inside
  // its probe. A self-image pair (j == i) counts once in the own sum and once in a slot:
  // both images ±shift.
  using geometry::below_plane;
  const PairList& list = nl.probe();
  const double *cov = scratch.phi.data(), *lo = scratch.below.data(), *hi = scratch.above.data();
  parallel_for(T, g.size(), [&](std::size_t i) {
    if (only && !only[i]) return;
    const double r = 0.5 * g.diameter[i];
    const double p = r + d_large;
    const double inv = 1.0 / geometry::measure<D>(p);
    const double z = g.x[i][kZ<D>];
    const std::uint32_t b = list.row[i], e = list.row[i + 1];
    const double self = M == PhiMode::kOthers ? 0.0 : g.volume[i];
    double others = 0.0;
    if (partner)
      others = partner[i], partner[i] = 0.0;
    else
      others = slot_sum(cov, b, e);
    g.phi[i] = std::min(1.0, (self + below_plane<D>(p, z) + g.phi[i] + others) * inv);
    if (lift) {
      const double l = below_plane<D>(p, z - r) + g.lift[i] + slot_sum(lo, b, e);
      const double h = below_plane<D>(p, z + r) + scratch.own_above[i] + slot_sum(hi, b, e);
      const double phi_below = std::min(1.0, l * inv), phi_above = std::min(1.0, h * inv);
      g.lift[i] = (phi_below - phi_above) / 0.3;
      if (scratch.keep_lift_phis) scratch.lift_phi_below[i] = phi_below, scratch.lift_phi_above[i] = phi_above;
    } else {
      g.lift[i] = 0.0;
    }
  });
}

/// The probe list's partner data per pair for the vector pass (PackingScratch::pair_rj),
/// filled again only when the list or the grains' arrays are not those it was read from.
template <int D>
void partner_data(const Grains<D>& g, const PairList& list, PackingScratch& s, int T) {
  constexpr std::size_t kPad = 64;  // ProbeRows::pair_rj
  if (s.pair_stamp == list.stamp && s.pair_of == g.diameter.data() && s.pair_rj.size() == list.pairs() + kPad) return;
  s.pair_rj.assign(list.pairs() + kPad, 0.5);
  s.pair_vj.assign(list.pairs() + kPad, 0.0);
  parallel_for(T, g.size(), [&](std::size_t i) {
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      s.pair_rj[q] = 0.5 * g.diameter[list.j[q]];
      s.pair_vj[q] = g.volume[list.j[q]];
    }
  });
  s.pair_stamp = list.stamp;
  s.pair_of = g.diameter.data();
}

/// The vector pass 1 (core/probe_simd) over grains [b, e), for D's lens.
template <int D>
void probe_rows(const ProbeRows& rows, std::size_t b, std::size_t e) {
  if constexpr (D == 3)
    probe_rows_ball(rows, b, e);
  else
    probe_rows_disk(rows, b, e);
}

/// The probe pass, for one way of counting a neighbour: kLocal (the exact lens),
/// kOthers (the same, without the grain itself) or kCentres (a whole grain when its
/// centre lies in the probe). The mode is a template argument: no branch on it per pair.
/// Pass 1, over the pairs of each grain i: the part of j in i's probe (and, with lift, in
/// its two shifted probes) is summed for i, the part of i in j's probes goes to j's slot.
template <int D, PhiMode M>
void probe_packing(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, PackingScratch& scratch,
                   int threads, PhiKernel kernel, bool keep = false) {
  const std::size_t n = g.size();
  const PairList& list = nl.probe();
  scratch.phi.resize(list.slots());
  if (lift) {
    scratch.below.resize(list.slots());
    scratch.above.resize(list.slots());
    scratch.own_above.resize(n);
  }
  if (keep) {  // every pair's own terms too (local_packing_moved)
    scratch.own_pair.resize(list.pairs());
    if (lift) {
      scratch.own_pair_below.resize(list.pairs());
      scratch.own_pair_above.resize(list.pairs());
    }
  }
  const int T = team_size(threads, n);
  bool done = false;
  double* partner = nullptr;
  if constexpr (M != PhiMode::kCentres) {
    if (kernel == PhiKernel::kVector) {
      ProbeRows rows{g.x.data()->c, g.diameter.data(),  g.volume.data(),   list.start.data(),
                     list.j.data(), list.mirror.data(), list.image.data(), nl.shift(0).c,
                     d_large,       g.phi.data(),       scratch.phi.data()};
      rows.own_pair = keep ? scratch.own_pair.data() : nullptr;
      if (lift) {  // parked in the outputs until pass 2, as in pass1_scalar
        rows.own_below = g.lift.data(), rows.own_above = scratch.own_above.data();
        rows.cov_below = scratch.below.data(), rows.cov_above = scratch.above.data();
        if (keep)
          rows.own_pair_below = scratch.own_pair_below.data(), rows.own_pair_above = scratch.own_pair_above.data();
      }
      // One thread, no terms kept per pair: the partner sums straight on (the same bits:
      // a grain's slots are its partners' pairs in pair order, and both sums start at 0).
      if (T == 1 && !keep) {
        if (scratch.partner_phi.size() != n) scratch.partner_phi.assign(n, 0.0);
        partner = rows.partner = scratch.partner_phi.data();
      }
      partner_data(g, list, scratch, T);
      rows.pair_rj = scratch.pair_rj.data(), rows.pair_vj = scratch.pair_vj.data();
      parallel_for(T, static_cast<std::size_t>(T), [&](std::size_t t) {
        probe_rows<D>(rows, block_begin(n, static_cast<int>(t), T), block_begin(n, static_cast<int>(t) + 1, T));
      });
      done = true;
    }
  }
  if (!done) pass1_scalar<D, M>(g, nl, d_large, lift, scratch, T, keep);
  finish_packing<D, M>(g, nl, d_large, lift, scratch, T, nullptr, partner);
}

/// The probe pass over the pairs with a moved end (every pair when `moved` is null: the
/// full pass, keeping the terms), each pair's own terms kept per pair (scratch.own_pair…)
/// and its partner's in the slots, then pass 2 for the grains with a recomputed pair. Own sums are the kept terms
/// summed in pair order from 0, as pass1_scalar sums them: the same bits.
template <int D, PhiMode M>
void probe_packing_moved(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, PackingScratch& s,
                         const unsigned char* moved, int threads, PhiKernel kernel) {
  const std::size_t n = g.size();
  if (!moved) {  // the full pass, keeping every pair's terms
    probe_packing<D, M>(g, nl, d_large, lift, s, threads, kernel, true);
    s.refreshed.assign(n, 1);
    return;
  }
  const PairList& list = nl.probe();
  s.slot_fresh.resize(list.slots());
  s.refreshed.resize(n);
  const int T = team_size(threads, n);
  // The vector kernel where it applies (as in probe_packing): it computes the selected
  // pairs only, and this pass just marks them.
  bool vector = false;
  if constexpr (M != PhiMode::kCentres) vector = kernel == PhiKernel::kVector;
  parallel_for(T, n, [&](std::size_t i) {
    const unsigned char mi = moved[i];
    unsigned char fresh = mi;
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      const unsigned char redo = mi | moved[list.j[q]];  // no branch: the marking alone
      s.slot_fresh[list.mirror[q]] = redo;
      fresh |= redo;
      if (vector || !redo) continue;
      const OwnTerms t = pair_terms<D, M>(g, nl, d_large, lift, s, i, q);
      s.own_pair[q] = t.phi;
      if (lift) s.own_pair_below[q] = t.below, s.own_pair_above[q] = t.above;
    }
    s.refreshed[i] = fresh;
  });
  if (vector) {
    ProbeRows rows{g.x.data()->c,      g.diameter.data(), g.volume.data(), list.start.data(), list.j.data(),
                   list.mirror.data(), list.image.data(), nl.shift(0).c,   d_large,           nullptr,
                   s.phi.data()};
    rows.moved = moved;
    rows.own_pair = s.own_pair.data();
    if (lift) {
      rows.cov_below = s.below.data(), rows.cov_above = s.above.data();
      rows.own_pair_below = s.own_pair_below.data(), rows.own_pair_above = s.own_pair_above.data();
    }
    partner_data(g, list, s, T);
    rows.pair_rj = s.pair_rj.data(), rows.pair_vj = s.pair_vj.data();
    parallel_for(T, static_cast<std::size_t>(T), [&](std::size_t t) {
      probe_rows<D>(rows, block_begin(n, static_cast<int>(t), T), block_begin(n, static_cast<int>(t) + 1, T));
    });
  }
  parallel_for(T, n, [&](std::size_t i) {
    const std::uint32_t b = list.start[i], e = list.start[i + 1];
    if (!s.refreshed[i]) {
      unsigned char any = 0;
      for (std::uint32_t k = list.row[i]; k < list.row[i + 1]; ++k) any |= s.slot_fresh[k];
      if (!any) return;
      s.refreshed[i] = 1;
    }
    g.phi[i] = slot_sum(s.own_pair.data(), b, e);  // parked for pass 2, as in pass1_scalar
    if (lift) {
      g.lift[i] = slot_sum(s.own_pair_below.data(), b, e);
      s.own_above[i] = slot_sum(s.own_pair_above.data(), b, e);
    }
  });
  finish_packing<D, M>(g, nl, d_large, lift, s, T, s.refreshed.data());
}

}  // namespace

template <int D>
void local_packing_moved(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, PackingScratch& scratch,
                         const unsigned char* moved, int threads, PhiMode mode, PhiKernel kernel) {
  switch (mode) {
    case PhiMode::kOthers:
      return probe_packing_moved<D, PhiMode::kOthers>(g, nl, d_large, lift, scratch, moved, threads, kernel);
    case PhiMode::kCentres:
      return probe_packing_moved<D, PhiMode::kCentres>(g, nl, d_large, lift, scratch, moved, threads, kernel);
    default:
      return probe_packing_moved<D, PhiMode::kLocal>(g, nl, d_large, lift, scratch, moved, threads, kernel);
  }
}

template <int D>
void local_packing(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, PackingScratch& scratch,
                   int threads, PhiMode mode, PhiKernel kernel) {
  switch (mode) {
    case PhiMode::kOthers:
      return probe_packing<D, PhiMode::kOthers>(g, nl, d_large, lift, scratch, threads, kernel);
    case PhiMode::kCentres:
      return probe_packing<D, PhiMode::kCentres>(g, nl, d_large, lift, scratch, threads, kernel);
    default:
      return probe_packing<D, PhiMode::kLocal>(g, nl, d_large, lift, scratch, threads, kernel);
  }
}

template <int D>
void layer_profile(const Grains<D>& g, const Box<D>& box, double dz, std::vector<double>& profile) {
  constexpr int Z = kZ<D>;
  double top = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) top = std::max(top, g.x[i][Z] + 0.5 * g.diameter[i]);
  profile.assign(static_cast<std::size_t>(std::ceil(top / dz)) + 1, 0.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = 0.5 * g.diameter[i];
    const double zc = g.x[i][Z];
    const auto k0 = static_cast<std::size_t>(std::max(0.0, std::floor((zc - r) / dz)));
    const auto k1 = std::min(profile.size() - 1, static_cast<std::size_t>(std::max(0.0, std::floor((zc + r) / dz))));
    for (std::size_t k = k0; k <= k1; ++k)
      profile[k] += geometry::in_slab<D>(r, zc, static_cast<double>(k) * dz, static_cast<double>(k + 1) * dz);
  }
  const double inv = 1.0 / (box.area() * dz);
  for (double& v : profile) v = std::min(1.0, v * inv);
}

template <int D>
double layer_probe_phi(const std::vector<double>& profile, double dz, double probe_r, double zc) {
  // ⟨φ⟩ over horizontal positions of a probe of radius P centred at height zc:
  // |P|⁻¹ [∫ φ(z) A_P(z − zc) dz + |P below z = 0|], A_P the probe's cross-section
  // (3D π(P² − t²), 2D 2 sqrt(P² − t²)). φ is constant in each bin, so each bin adds
  // φ_k times the probe's part in that slab, exactly.
  double covered = geometry::below_plane<D>(probe_r, zc);
  const double lo = std::max(0.0, zc - probe_r), hi = zc + probe_r;
  const auto k0 = static_cast<std::size_t>(lo / dz);
  for (std::size_t k = k0; k < profile.size() && static_cast<double>(k) * dz < hi; ++k)
    covered +=
        profile[k] * geometry::in_slab<D>(probe_r, zc, static_cast<double>(k) * dz, static_cast<double>(k + 1) * dz);
  return std::min(1.0, covered / geometry::measure<D>(probe_r));
}

template <int D>
void layer_packing(Grains<D>& g, const Box<D>& box, double dz, double d_large, bool lift, std::vector<double>& scratch,
                   PackingScratch* lift_phis) {
  layer_profile(g, box, dz, scratch);
  const bool keep = lift && lift_phis && lift_phis->keep_lift_phis;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double z = g.x[i][kZ<D>];
    const double r = 0.5 * g.diameter[i];
    const double probe = r + d_large;
    g.phi[i] = layer_probe_phi<D>(scratch, dz, probe, z);
    if (!lift) {
      g.lift[i] = 0.0;
      continue;
    }
    const double below = layer_probe_phi<D>(scratch, dz, probe, z - r),
                 above = layer_probe_phi<D>(scratch, dz, probe, z + r);
    g.lift[i] = (below - above) / 0.3;
    if (keep) lift_phis->lift_phi_below[i] = below, lift_phis->lift_phi_above[i] = above;
  }
}

template void local_packing<2>(Grains<2>&, const NeighborLists<2>&, double, bool, PackingScratch&, int, PhiMode,
                               PhiKernel);
template void local_packing<3>(Grains<3>&, const NeighborLists<3>&, double, bool, PackingScratch&, int, PhiMode,
                               PhiKernel);
template void local_packing_moved<2>(Grains<2>&, const NeighborLists<2>&, double, bool, PackingScratch&,
                                     const unsigned char*, int, PhiMode, PhiKernel);
template void local_packing_moved<3>(Grains<3>&, const NeighborLists<3>&, double, bool, PackingScratch&,
                                     const unsigned char*, int, PhiMode, PhiKernel);
template double layer_probe_phi<2>(const std::vector<double>&, double, double, double);
template double layer_probe_phi<3>(const std::vector<double>&, double, double, double);
template void layer_profile<2>(const Grains<2>&, const Box<2>&, double, std::vector<double>&);
template void layer_profile<3>(const Grains<3>&, const Box<3>&, double, std::vector<double>&);
template void layer_packing<2>(Grains<2>&, const Box<2>&, double, double, bool, std::vector<double>&, PackingScratch*);
template void layer_packing<3>(Grains<3>&, const Box<3>&, double, double, bool, std::vector<double>&, PackingScratch*);

}  // namespace sedonset
