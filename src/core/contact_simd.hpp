// Pass 1 of the contact pass (MODEL.md §3) in portable vector code: Highway with runtime
// dispatch, like the probe pass (probe_simd.hpp). It covers frictionless round grains,
// the case of every S-1-like study (normal damping, or contact.damping = "relative");
// friction and asperity clusters keep the scalar loops of engine_forces.cpp, which stay
// the reference. Both give the same bits: the same operations in the same order and no
// fused multiply-adds (tested in ContactKernelBits.VectorGivesTheScalarBits).
#pragma once

#include <cstddef>
#include <cstdint>

namespace sedonset {

/// The contact pass's code: vector where it applies, or the scalar reference (the same
/// bits either way; `sedonset bench --scalar-contacts` times the two).
enum class ContactKernel { kVector, kScalar };

/// The contact list and the grains as plain arrays (Grains<D>, PairList, see
/// Engine::compute_forces_with); vectors have `dim` components, stored contiguously.
struct ContactRows {
  const double* x;         ///< dim per grain
  const double* vp;        ///< dim per grain: the predicted velocity
  const double* diameter;  ///< per grain
  const std::uint32_t* start;
  const std::uint32_t* j;
  const std::uint32_t* mirror;
  const std::uint8_t* image;
  const double* shift;    ///< dim per image code
  const double* inv_dij;  ///< per pair: 1/D_ij
  const double* mass;     ///< per pair: m_ij
  double stiffness;       ///< K
  double gamma;           ///< γ
  bool relative_damping;  ///< −γ m_ij (v_i − v_j): damping on the whole relative velocity
  double* own_force;      ///< dim per grain: the sum of F over the grain's own pairs, in pair order
  double* slot_force;     ///< dim per slot: −F (+0 for a pair not touching)
};

/// For grains [b, e): own_force of each and the slot of every pair of theirs, exactly as
/// the scalar loop computes them; returns the largest overlap ξ of a touching pair (0 if
/// none). The pairs are taken in blocks across rows (a row holds ≈ 6 contact pairs):
/// a scalar loop packs each pair's separation and relative velocity (plain loads, no
/// gathers), whole vectors compute the roots, divisions and forces with the touching
/// test as a mask (no branch to mispredict), and a last scalar loop sums each grain's
/// forces in pair order and writes the slots.
double contact_rows_2d(const ContactRows& r, std::size_t b, std::size_t e);
double contact_rows_3d(const ContactRows& r, std::size_t b, std::size_t e);

}  // namespace sedonset
