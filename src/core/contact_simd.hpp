// Pass 1 of the contact pass (MODEL.md §3), Cundall–Strack and frictionless, in portable
// vector code: Highway with runtime dispatch, like the probe pass (probe_simd.hpp). The
// scalar loop (Engine::scalar_contact_pass) stays the reference. Both call the same laws
// (core/contact_kernels.hpp) and add in the same order, so they give the same bits
// (ContactKernelBits.VectorGivesTheScalarBits confirms it).
//
// Neither frictionless pass wins everywhere: the normal law has little arithmetic per
// pair, and in a small settled bed the predictor learns which pairs touch, so the scalar
// loop's branch costs nothing there, while in a large or moving bed it does.
// ContactKernel::kAuto times the two as the run goes, on the whole list. On the near
// rows, where most pairs touch, the vector pass goes over the pairs flat, with no
// packing loop (row_of), and kAuto takes it untimed. The Cundall–Strack law has several
// times the arithmetic per touching pair, and its vector pass is the one kAuto runs.
// docs/PERFORMANCE.md gives the measurements behind these rules.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sedonset {

/// The contact pass's code, the same bits whichever runs (`sedonset bench
/// --scalar-contacts`, `--vector-contacts` and `--ab contacts` time them). kAuto: whichever
/// of two measures faster on the bed as it runs (core/kernel_choice.hpp): for
/// frictionless grains the scalar loop or the vector pass (on thin near rows the flat
/// vector pass, untimed), for Cundall–Strack the vector pass with its touching test as a
/// branch or without (FrictionRows::touched); kVector:
/// the vector pass for both (Cundall–Strack's branch-free); kScalar: the scalar reference
/// for both.
enum class ContactKernel { kAuto, kVector, kScalar };

/// The contact list and the grains as plain arrays (Grains<D>, PairList, the springs;
/// see Engine::compute_forces_with). Vectors have `dim` components and spins one (2D,
/// about y) or three, stored contiguously.
struct FrictionRows {
  const double* x;         ///< dim per grain
  const double* vp;        ///< dim per grain: the predicted velocity
  const double* wp;        ///< spin per grain: the predicted angular velocity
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
  double mu;              ///< μ
  double dt;              ///< the time step
  double* spring;         ///< dim per pair: u_t, updated (zero for a pair not touching)
  /// When the rows are a sub-list of the contact list (its near rows): per pair of the
  /// rows, the index of its spring (its list pair). Null: the rows' own index.
  const std::uint32_t* spring_q;
  double* own_force;   ///< dim per grain: Σ F over the grain's own pairs, in pair order
  double* own_torque;  ///< spin per grain: the same for the torques
  /// −F per slot (zero for a pair not touching), dim doubles per slot for normal_rows.
  /// For friction_rows a slot is dim + spin doubles, the force and then the partner's
  /// torque (zero when not touching), and slot_torque is slot_force + dim.
  double* slot_force;
  double* slot_torque;
  bool relative_damping = false;  ///< normal_rows: contact.damping = "relative"
  /// friction_rows: one byte per listed pair, 1 when the pair touched at the last
  /// evaluation (or is not known to have been apart then): a pair that was apart has
  /// zero slots and spring already, so an apart pair's zeros are written only when it
  /// has just come apart. Null: every apart pair's zeros are written.
  std::uint8_t* touched = nullptr;
  /// Non-null (one thread only): instead of writing the slots, each touching pair's −F
  /// (and the partner's torque) is added to grain j's entry here, in pair order, with
  /// the stride of a slot (dim doubles, or dim + spin with friction); slot_force and
  /// slot_torque are then not used. The entries start at zero.
  double* partner = nullptr;
  /// normal_rows: per pair of the rows, the grain whose row holds it (NearRows::row_of).
  /// Non-null: the pass goes over the pairs in one flat loop, every pair on whole vectors
  /// and an apart one's force masked to +0 (see normal_rows_3d). Null: row by row.
  const std::uint32_t* row_of = nullptr;
};

/// For grains [b, e): the forces, torques, slots and springs of every pair of theirs,
/// exactly as the scalar loop computes them; returns the largest overlap ξ of a touching
/// pair (0 if none). A scalar loop tests each pair for touching and packs only the
/// touching ones into a block on the stack: with a branch (the scalar loop's own, writing
/// an apart pair's zeros at once) when `touched` is null, else without one (every pair is
/// packed and kept by advancing the count, and the zeros go only to pairs that have just
/// come apart). Whole vectors then run the normal law, the contact point's velocity and
/// the spring's update; a last scalar loop adds each grain's forces and torques in pair
/// order and writes the slots.
double friction_rows_2d(const FrictionRows& r, std::size_t b, std::size_t e);
double friction_rows_3d(const FrictionRows& r, std::size_t b, std::size_t e);

/// The frictionless pass over grains [b, e) (wp, spring and the torques unused, may be
/// null): the forces and slots exactly as the scalar loop computes them, and the largest
/// overlap. Every listed pair is packed without a branch and kept when it touches. With
/// `row_of`, for rows in which most pairs touch (the near rows), there is no packing
/// loop: blocks of consecutive pairs go through the law whole, the touching test a mask,
/// and an apart pair's force is +0. It is added to the sums like any other, and changes
/// no bit: a sum that starts at +0 is never −0, so adding +0 leaves it as it is (and a
/// slot of −0 is added to such a sum too).
double normal_rows_2d(const FrictionRows& r, std::size_t b, std::size_t e);
double normal_rows_3d(const FrictionRows& r, std::size_t b, std::size_t e);

}  // namespace sedonset
