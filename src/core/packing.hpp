// The local packing fraction of MODEL.md §4 and the lift asymmetry Δφ.
//
// φ_i = Σ_j |grain_j ∩ P_i| / |P_i|, P_i the probe disk/ball of radius R_i + D_l around
// grain i; the sum runs over every periodic image and includes grain i itself; the part
// of P_i below the floor counts as covered; the result is clamped to ≤ 1.
// Lift: Δφ_i = φ(probe centred R_i below the centre) − φ(probe centred R_i above), same
// radius; l_i = Δφ_i/0.3. Grain i itself lies wholly inside both shifted probes
// (2R_i ≤ R_i + D_l), so its own volume cancels in Δφ and is left out of both.
#pragma once

#include <vector>

#include "core/box.hpp"
#include "core/grains.hpp"
#include "core/neighbor_list.hpp"
#include "fluid/fluid_params.hpp"

namespace sedonset {

/// Largest centre distance at which a grain can touch another grain's probe
/// (R_i + D_l + R_j ≤ 2 D_l), or one of its lift probes (≤ 2.5 D_l).
inline double probe_reach(double d_large, bool lift) { return (lift ? 2.5 : 2.0) * d_large; }

/// Per-slot covered measures of the probe list (see PairList), and the own sum of the
/// upper lift probe per grain; kept between calls so a refresh allocates nothing.
struct PackingScratch {
  std::vector<double> phi, below, above;
  std::vector<double> own_above;
  // local_packing_moved (fluid.phi_skip_scope = "grain"): every pair's own terms, kept
  // with the slots between refreshes; which slots the last pass recomputed; which
  // grains it refreshed.
  std::vector<double> own_pair, own_pair_below, own_pair_above;
  std::vector<unsigned char> slot_fresh, refreshed;
  // The vector pass's partner data per probe pair, R_j and |grain j|, in pair order and
  // padded (the lanes past a row's end read them): fixed between builds, so kept for the
  // list filling `pair_stamp` and the grains' arrays they were read from.
  std::vector<double> pair_rj, pair_vj;
  std::uint64_t pair_stamp = 0;
  const double* pair_of = nullptr;
  // A one-thread vector pass over every pair adds each partner's term straight onto its
  // sum here, per grain, instead of the slots: zero between passes (pass 2 reads each
  // and zeroes it).
  std::vector<double> partner_phi;
  // With keep_lift_phis (Wiberg & Smith's lift on the study's profile), the packing
  // fractions of each grain's two lift probes, R_i below and above its centre, which the
  // lift l_i is the difference of.
  bool keep_lift_phis = false;
  std::vector<double> lift_phi_below, lift_phi_above;
};

/// Sum of slot values b .. e in slot order (the fixed order every per-grain sum uses).
inline double slot_sum(const double* v, std::uint32_t b, std::uint32_t e) {
  double s = 0.0;
  for (std::uint32_t k = b; k < e; ++k) s += v[k];
  return s;
}

/// Which code runs the probe pass: the vector kernel (core/probe_simd.hpp: 3D and 2D,
/// local or others, with or without lift; centres runs the scalar pass) or the scalar reference
/// always. Both give the same bits; the choice exists for tests and benchmarks.
enum class PhiKernel { kVector, kScalar };

/// Fills g.phi (and g.lift when `lift`) from the probe list, exactly. Each pair's lenses
/// are computed once; each grain's value is the sum of its row slots in slot order, so
/// the result does not depend on how the pairs are split over `threads`.
/// `mode` (fluid.phi) changes what is counted, never the lift probes (always exact):
/// kLocal as above; kOthers leaves grain i itself out of its probe; kCentres counts the
/// whole volume of every grain whose centre lies in the probe (grain i included).
template <int D>
void local_packing(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, PackingScratch& scratch,
                   int threads = 1, PhiMode mode = PhiMode::kLocal, PhiKernel kernel = PhiKernel::kVector);

/// local_packing for the pairs with a moved end only (fluid.phi_skip_scope = "grain"):
/// `moved` flags grains (null: every grain, the full pass that must come first after each
/// list build). A pair is recomputed when either of its grains is flagged; every pair's
/// terms are kept in `scratch`, so a grain whose pairs were all kept keeps its φ and
/// lift, and scratch.refreshed flags the grains whose φ was refreshed. Sums keep
/// local_packing's fixed order: with every grain flagged, the same bits as local_packing.
template <int D>
void local_packing_moved(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, PackingScratch& scratch,
                         const unsigned char* moved, int threads = 1, PhiMode mode = PhiMode::kLocal,
                         PhiKernel kernel = PhiKernel::kVector);

/// The horizontally averaged profile φ(z) in bins [k dz, (k+1) dz), from exact slab
/// intersections; `profile` is resized to cover every grain.
template <int D>
void layer_profile(const Grains<D>& g, const Box<D>& box, double dz, std::vector<double>& profile);

/// The horizontal average of the probe φ (fluid.phi = "layer", MODEL.md §4): the covered
/// fraction of a probe of radius `probe_r` centred at height zc, averaged over every
/// horizontal position: the slab profile convolved with the probe's cross-section, plus
/// the probe's part below the floor; exact for the binned profile.
template <int D>
double layer_probe_phi(const std::vector<double>& profile, double dz, double probe_r, double zc);

/// Fills g.phi (and g.lift) with layer_probe_phi at each grain's height, for its own
/// probe radius R_i + D_l; Δφ_i from the same average R_i below and above (kept in
/// `lift_phis` when it asks for them).
template <int D>
void layer_packing(Grains<D>& g, const Box<D>& box, double dz, double d_large, bool lift, std::vector<double>& scratch,
                   PackingScratch* lift_phis = nullptr);

}  // namespace sedonset
