// The probe pass of the local packing fraction (MODEL.md §4) in portable vector code:
// Highway with runtime dispatch, so one binary runs AVX-512 here, AVX2 or SSE4 on older
// x86-64 nodes and NEON/SVE on ARM. It covers the common case, exact lenses
// (fluid.phi = "local" or "others"), with or without lift, of 3D balls and of 2D disks; the scalar
// pass in packing.cpp stays the reference, and both give the same bits (same operations
// in the same order, no fused multiply-adds, the disks' acos a polynomial of our own,
// geometry::acos_poly; tested in Packing.VectorKernelGivesTheScalarBits and …In2D).
#pragma once

#include <cstddef>
#include <cstdint>

namespace sedonset {

/// Pass 1 of the probe pass over a range of grains, as plain arrays (Grains<D> and the
/// probe PairList, see packing.cpp).
struct ProbeRows {
  const double* x;         ///< D per grain
  const double* diameter;  ///< per grain
  const double* volume;    ///< per grain
  const std::uint32_t* start;
  const std::uint32_t* j;
  const std::uint32_t* mirror;
  const std::uint8_t* image;
  const double* shift;  ///< D per image code
  double d_large;
  double* own;  ///< per grain: Σ_j |P_i ∩ grain_j| over i's own pairs (null: not written)
  double* cov;  ///< per slot: |P_j ∩ grain_i|
  /// fluid.phi_skip_scope = "grain" (null otherwise): per grain, whether it moved; only
  /// the pairs with a moved grain are computed (own is then left unwritten, pass null).
  const unsigned char* moved = nullptr;
  double* own_pair = nullptr;  ///< per pair: |P_i ∩ grain_j|, kept (null: not written)
  /// Per pair, R_j and |grain j| (the partner's radius and measure), with at least 64
  /// entries of padding past the last pair: the pass loads them in place of packing them.
  const double* pair_rj = nullptr;
  const double* pair_vj = nullptr;
  /// Non-null (one thread over every pair, `moved` null): instead of writing the slots,
  /// each pair's |P_j ∩ grain_i| is added to partner[j], in pair order (the slot order:
  /// the same sum; the entries start at zero).
  double* partner = nullptr;
  /// Lift (MODEL.md §4: the probes shifted R below and above each grain; null: no lift).
  /// Per grain, Σ_j over i's own pairs of |P_i^∓ ∩ grain_j|; per slot, |P_j^∓ ∩ grain_i|;
  /// and with own_pair, per pair, i's two terms. Written only where the phi terms are.
  double* own_below = nullptr;
  double* own_above = nullptr;
  double* cov_below = nullptr;
  double* cov_above = nullptr;
  double* own_pair_below = nullptr;
  double* own_pair_above = nullptr;
};

/// For grains [b, e): own[i] and the slots of every pair of theirs (of every selected
/// pair, with `moved`), exactly as the scalar pass computes them. Each pair's distance
/// and partner data are packed into a small block on the stack (no gathers), then the
/// roots, divisions and lens polynomials run on whole vectors, the cases chosen by masks.
void probe_rows_ball(const ProbeRows& r, std::size_t b, std::size_t e);

/// The same for 2D disks (x and shift with 2 per entry).
void probe_rows_disk(const ProbeRows& r, std::size_t b, std::size_t e);

/// The instruction set the dispatch chose on this CPU (e.g. "AVX3", "AVX2", "SSE4").
const char* probe_simd_target();

}  // namespace sedonset
