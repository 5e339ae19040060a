// One bed of grains advanced in time: contacts, floor, gravity and the model fluid,
// integrated by velocity Verlet with a predicted velocity for the velocity-dependent
// forces (MODEL.md §5). See docs/ARCHITECTURE.md for the data flow of one step.
// Reduced units throughout (MODEL.md §1).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/contact_history.hpp"
#include "core/contact_law.hpp"
#include "core/contact_simd.hpp"
#include "core/grains.hpp"
#include "core/kernel_choice.hpp"
#include "core/near_list.hpp"
#include "core/neighbor_list.hpp"
#include "core/packing.hpp"
#include "core/state_io.hpp"
#include "core/turbulence.hpp"
#include "fluid/fluid_params.hpp"
#include "fluid/wall_law.hpp"

namespace sedonset {

/// The fluid as the engine sees it: coefficients of the mean grain and the profile.
struct FluidModel {
  bool enabled = true;
  bool still = false;   ///< fluid at rest: u = 0 everywhere, no φ (settling, bed preparation)
  double B1 = 0.0;      ///< m/t0
  double B2 = 0.0;      ///< m/D
  double v0 = 0.0;      ///< sqrt(g'D)
  double lambda = 0.0;  ///< lift/drag ratio λ
  FluidProfile profile{0.5, 0.7, 5.0};
  PhiMode phi_mode = PhiMode::kLocal;
  int phi_interval = 1;  ///< steps between refreshes of φ (MODEL.md §4 allows a few)
  /// D: a scheduled refresh of φ is skipped while no grain has moved this far since the
  /// last refresh (a bed at rest keeps its φ); 0: every refresh is made.
  double phi_skip = 0.0;
  /// fluid.phi_skip_scope = "grain": instead of the whole bed, only the probe pairs with
  /// a grain moved δ/2 since that grain's last refresh are recomputed (every pair's
  /// terms are kept), so a few moving grains no longer refresh a bed at rest.
  bool phi_skip_per_grain = false;
  double layer_dz = 0.25;  ///< bin height of the `layer` φ(z), D
  /// The probe pass's code (core/packing.hpp): vector where it applies, or the scalar
  /// reference; the same bits either way (`sedonset bench --scalar-phi` compares them).
  PhiKernel phi_kernel = PhiKernel::kVector;

  // Beyond the study (MODEL.md §12), each off by default.
  /// fluid.profile = "wall": u_i = u* ⟨u⁺⟩ over the grain's exposed height above the bed's
  /// zero plane, instead of v0 f(φ_i).
  bool wall = false;
  WallLaw wall_law;     ///< the law's constants and the run's textbook Re*
  double u_star = 0.0;  ///< shear velocity sqrt(s Θ), sqrt(g'D)
  /// fluid.lift_model = "wiberg-smith": F_l = C_l ½ ρ_f (u_t² − u_b²) A_i ẑ from the
  /// profile in use at the grain's top and bottom, instead of the study's λ term.
  bool wiberg_smith = false;
  double lift_coefficient = 0.2;  ///< C_l
  double density_ratio = 3.0;     ///< s, for ρ_f = ρ_g/s
  /// fluid.turbulence: the driving stress Θ X(t) ("stress"), or a velocity field u′
  /// added to the flow a grain sees ("field"); core/turbulence.hpp.
  TurbulenceParams turbulence;
  /// Whether φ is needed R_i below and above each grain (the lift probes): for the study's
  /// lift, and for Wiberg & Smith's on the study's profile.
  bool lift_probes() const { return lambda != 0.0 || (wiberg_smith && !wall); }
};

/// How the contact pass forms each grain's partner sum, the −F (and torques) of the pairs
/// listed under its partners (core/neighbor_list.hpp): kAuto adds them straight onto the
/// partner's sum when the pass runs on one thread, in pair order, and writes them to the
/// slots for pass 2 to add, in slot order (the same order), when it runs on several;
/// kSlots always writes the slots (for tests and `sedonset bench --ab sums`). Either
/// way the partner sum starts at +0 and is added to the grain's own once, so every form
/// gives the same bits.
enum class PartnerSums { kAuto, kSlots };

/// Velocity Verlet with a predicted velocity (default), or Gear's sixth-order
/// predictor–corrector (MODEL.md §5: the paper's choice for 2D Cundall–Strack runs).
enum class Integrator { kVerlet, kGear6 };

struct EngineParams {
  Integrator integrator = Integrator::kVerlet;
  NormalLaw normal{5000.0, 0.0};
  /// contact.restitution_model = "stokes": each contact's γ from its impact's Stokes
  /// number (round grains; the scalar contact pass), instead of normal.gamma.
  WetRestitution wet;
  Friction friction = Friction::kNone;
  TangentialLaw tangential;  ///< μ of Cundall–Strack friction
  AsperityModel asperity;    ///< shape of Friction::kAsperity grains (2D only)
  double dt = 1e-3;          ///< t0
  double gravity = 1.0;      ///< g' (0 only for verification)
  bool floor = true;
  double skin = 0.3;      ///< neighbor-list skin, D
  int sort_interval = 8;  ///< list builds between spatial re-sorts of the grains (0: never)
  /// The contact pass (round grains) tests only the pairs within D_ij + a margin of at
  /// least near_skin (at most skin), adapted to the bed's speed, taken again when a
  /// grain has moved half the margin (core/near_list.hpp): numerics only, the same bits
  /// for any value; 0: every listed pair at every evaluation.
  double near_skin = 0.02;
  double d_large = 1.0;  ///< largest grain diameter: sets the probe radius and cut-offs
  int threads = 1;       ///< OpenMP threads per engine; results do not depend on it
  /// contact.damping = "relative": −γ m_ij (v_i − v_j), the whole relative velocity,
  /// instead of its normal part (frictionless grains only; no torque, as they do not spin).
  bool relative_damping = false;
  /// Pass 1 of the contact pass (core/contact_simd.hpp): vector code, the scalar
  /// reference, or (kAuto) whichever is faster; the same bits in every case.
  ContactKernel contact_kernel = ContactKernel::kAuto;
  KernelChoice::Schedule contact_choice;  ///< kAuto's trial schedule (core/kernel_choice.hpp)
  PartnerSums partner_sums = PartnerSums::kAuto;
  FluidModel fluid;
};

/// The engine's own per-grain arrays that outlive a step, in the grains' memory order.
/// A re-sort permutes every one of them together with Grains (for_each_array: the one
/// list; tests/core/test_grains.cpp fails when a member is missing from it). Arrays of
/// features that are off stay empty.
template <int D>
struct CarriedArrays {
  std::vector<double> b1, b2, lift_force;  ///< fluid constants B1 D_i, B2 D_i², λ (B1_i v0 + B2_i v0²)
  std::vector<Spin<D>> wp;                 ///< predicted spin ω + τ/I dt/2 (friction)
  std::vector<Vec<D>> external;            ///< set_external_force (verification)
  /// Gear-6: scaled derivatives r_k = x^(k) dt^k / k!, k = 2 … 5 (x and v are the
  /// grains' own), and the same for the rotation angle (ω is the grains' own; 3D spheres
  /// carry an angle only as the integral of ω).
  std::array<std::vector<Vec<D>>, 4> gear;
  std::array<std::vector<Spin<D>>, 4> gear_spin;
  std::vector<Spin<D>> angle;              ///< 2D: mirrors Grains::orientation; 3D: ∫ω dt
  std::vector<unsigned char> floor_touch;  ///< asperity clusters: an asperity touches the floor
  std::vector<Vec<D>> x_phi;               ///< fluid.phi_skip: continuous positions at the last φ refresh
  std::vector<Vec<D>> u_turb;              ///< fluid.turbulence = "field": u′ at the grain, sqrt(g'D)
  std::vector<double> floor_gamma;         ///< contact.restitution_model = "stokes": γ with the floor (0: apart)

  template <class Visit>
  void for_each_array(Visit&& visit) {
    visit(b1), visit(b2), visit(lift_force), visit(wp), visit(external);
    for (auto& a : gear) visit(a);
    for (auto& a : gear_spin) visit(a);
    visit(angle), visit(floor_touch), visit(x_phi), visit(u_turb), visit(floor_gamma);
  }
  static constexpr std::size_t kArrays = 18;
};

template <int D>
class Engine {
 public:
  /// Takes the grains at their initial state; builds the lists and the first forces.
  /// Throws std::invalid_argument if the box is too small for the cut-offs.
  Engine(Grains<D> grains, const Box<D>& box, const EngineParams& params);

  /// Advances one time step dt.
  void step();

  /// A constant force on each grain (in the grains' current order; re-sorts carry it),
  /// for verification set-ups: a grain pressed and pushed by a known load. Empty: none.
  void set_external_force(std::vector<Vec<D>> f) { carried_.external = std::move(f); }

  /// Recomputes φ_i, l_i and u_i now (also done on the φ schedule inside step()).
  void refresh_fluid();
  /// Scheduled refreshes of φ made and skipped (fluid.phi_skip) since this engine was built;
  /// with fluid.phi_skip_scope = "grain" a refresh is one of some grains' pairs.
  long phi_refreshes() const { return phi_refreshes_; }
  long phi_skips() const { return phi_skips_; }
  /// Grains whose φ the scheduled refreshes recomputed, summed (N per whole-bed refresh).
  long phi_grains_refreshed() const { return phi_grains_refreshed_; }

  /// New fluid coefficients of the mean grain (the onset ramp changes Θ at fixed Re*):
  /// the per-grain drag and lift constants and u_i now. The forces of the last
  /// evaluation are kept (recomputing them would advance the Cundall–Strack springs a
  /// second time), so the new Θ acts from the next step's force evaluation on.
  /// u_star: the shear velocity at the new Θ, for fluid.profile = "wall" (0: unchanged).
  void set_fluid_coefficients(double B1, double B2, double v0, double u_star = 0.0);
  /// The bed's zero plane at the last φ refresh (fluid.profile = "wall"; 0 otherwise), D.
  double zero_plane() const { return zero_plane_; }
  /// fluid.turbulence = "stress": X(t) = Θ(t)/Θ now (1 otherwise).
  double stress_factor() const { return p_.fluid.turbulence.kind == Turbulence::kStress ? std::exp(turb_y_) : 1.0; }
  /// fluid.turbulence = "field": u′ at each grain now, in memory order (empty otherwise),
  /// and the field itself.
  const std::vector<Vec<D>>& fluctuations() const { return carried_.u_turb; }
  const FluctuationField<D>& fluctuation_field() const { return field_; }
  /// Steps between updates of u′ at the grains: T/20 at the current u*, at least one.
  int fluctuation_interval() const { return turb_interval_; }

  /// The whole state that the next step depends on, for checkpoints (core/state_io.hpp):
  /// the grains in memory order, the carried arrays (Gear-6 derivatives included), the
  /// lists of the last build, the Cundall–Strack springs, time, step and sort counts, and
  /// the fluid coefficients an onset ramp changes. An engine built from the same plan and
  /// then loaded makes bit for bit the steps the saved one would have made, with any
  /// number of threads. load() throws StateError when the state is not for this engine
  /// (number of grains, asperities, lists out of range).
  void save(StateWriter& w) const;
  void load(StateReader& r);

  double time() const { return time_; }
  long steps() const { return steps_; }
  const Grains<D>& grains() const { return g_; }
  const Box<D>& box() const { return box_; }
  const EngineParams& params() const { return p_; }
  const NeighborLists<D>& lists() const { return lists_; }
  /// The contact pass's near rows (run.near_skin; never taken for asperity clusters).
  const NearRows<D>& near_rows() const { return near_; }
  /// Spatial re-sorts done so far (run.sort_interval).
  long sorts() const { return sorts_; }
  /// The timed choice of the frictionless contact pass (kernel 0 scalar, 1 vector; only
  /// with ContactKernel::kAuto and round frictionless grains).
  const KernelChoice& contact_choice() const { return contact_choice_; }
  /// Switches the contact pass from the next evaluation on; safe mid-run, as every pass
  /// gives the same bits (bench/perf/settling.cpp times one after the other).
  void set_contact_kernel(ContactKernel k) { p_.contact_kernel = k; }
  /// The same for the partner sums (PartnerSums; the same bits either way).
  void set_partner_sums(PartnerSums s) { p_.partner_sums = s; }
  /// Threads the per-grain loops actually use (params().threads, fewer for small beds).
  int threads_in_use() const { return team_; }

  /// Largest overlap fraction ξ = 1 − r/D_ij (grain or floor) of the last force evaluation.
  double max_overlap() const { return max_overlap_; }

  // Diagnostics, O(N) or O(pairs), not used in the step.
  double kinetic_energy() const;  ///< translational + rotational
  /// Σ K D_ij ξ²/2 over contacts and the floor, + Σ k_t |u_t|²/2 (Cundall–Strack); for round
  /// grains only: asperity-cluster contacts are not included.
  double elastic_energy() const;
  /// The deepest contact now (pair or floor; round grains: for asperity clusters, the
  /// grains' own overlap is not the asperities', so `found` stays false), with the speed
  /// of the impact that made it, from its approach speed and depth as if undamped:
  /// v = sqrt(v_n² + ω0² δ²), ω0² = K/(m_ij d_c). For the summary of a blown-up run.
  struct DeepestContact {
    bool found = false;
    bool floor = false;
    double overlap = 0.0;       ///< ξ
    double impact_speed = 0.0;  ///< sqrt(g'D)
    double m_ij = 0.0, d_c = 0.0;
  };
  DeepestContact deepest_contact() const;
  /// Largest |v_i| now.
  double max_speed() const;
  Vec<D> momentum() const;
  /// Σ (x_i × m_i v_i + I_i ω_i), about the origin, with x unwrapped (no periodic wrap
  /// between list builds); exact only while no grain is wrapped.
  Spin<D> angular_momentum() const;
  /// contact.restitution_model = "stokes": γ of each contact-list pair (0: not touching
  /// since its last separation), in list order; and of each grain with the floor.
  const std::vector<double>& pair_damping() const { return damping_.values(); }
  const std::vector<double>& floor_damping() const { return carried_.floor_gamma; }
  /// Tangential spring u_t of each contact-list pair (Cundall–Strack), in list order.
  const std::vector<Vec<D>>& tangential_springs() const { return history_.values(); }
  /// Whether grain i touches the floor (z_i < R_i).
  /// Asperity clusters: whether any of its asperities touched the floor at the last force
  /// evaluation.
  bool on_floor(std::size_t i) const {
    if (p_.friction == Friction::kAsperity) return p_.floor && carried_.floor_touch[i] != 0;
    return p_.floor && g_.x[i][kZ<D>] < 0.5 * g_.diameter[i];
  }
  /// x_i + image_i L: the position with the periodic wraps undone.
  Vec<D> continuous_position(std::size_t i) const {
    Vec<D> x = g_.x[i];
    for (int a = 0; a < Box<D>::kPeriodic; ++a) x[a] += g_.image[i][a] * box_.length[a];
    return x;
  }
  /// Asperity k of grain i relative to the grain centre, at the last force evaluation.
  Vec<D> asperity_offset(std::size_t i, int k) const { return asp_off_[i * p_.asperity.n + k]; }

 private:
  /// The forces of the current state. With kick_h > 0, each grain also gets velocity
  /// Verlet's second half kick as soon as its force is summed, v += F/m · kick_h (and ω
  /// with friction), held at the floor: the same operations as a separate pass, without
  /// streaming the grains once more.
  void compute_forces(double kick_h = 0.0);
  /// The φ schedule's refresh, skipped while no grain has moved fluid.phi_skip since the last.
  void refresh_fluid_on_schedule();
  /// The same for fluid.phi_skip_scope = "grain": only the pairs of moved grains.
  void refresh_moved_grains();
  /// Whether φ is refreshed pair by pair (fluid.phi_skip_scope = "grain" with a probe list).
  bool phi_per_grain() const {
    return p_.fluid.phi_skip > 0.0 && p_.fluid.phi_skip_per_grain && p_.fluid.phi_mode != PhiMode::kLayer;
  }
  void set_grain_fluid_constants();  ///< carried_.b1, b2, lift_force from p_.fluid
  /// fluid.turbulence: X(t) and u′ at the grains, before each force evaluation of a step.
  void start_turbulence();
  void advance_turbulence();
  void set_flow_scale();        ///< flow_scale_ from X(t) and the mean Θ of p_.fluid
  void refresh_fluctuations();  ///< carried_.u_turb at the current time
  /// The fluid velocity (and Wiberg & Smith's lift term) of grains from their φ: the
  /// study's v0 f(φ_i), or the wall law above the zero plane; `only` (or null: every
  /// grain) the grains whose φ was refreshed.
  void set_fluid_velocities(const unsigned char* only = nullptr);
  /// Whether the packing pass keeps the lift probes' φ (Wiberg & Smith on the study's profile).
  void keep_lift_phis();
  void step_verlet();
  void step_gear6();
  template <bool kFriction, bool kRelativeDamping = false>
  void compute_forces_with(double kick_h);
  // compute_forces_with's stages, in their order (core/engine_forces.cpp).
  /// The rows one evaluation's contact pass goes over: the near rows while they are thin,
  /// else the whole contact list, with their per-pair constants.
  struct ContactRows {
    const PairList* list;
    const double* inv_dij;          ///< per pair: 1/D_ij
    const double* mass;             ///< per pair: m_ij
    const std::uint32_t* spring_q;  ///< near rows: each pair's list pair (its spring); null: the same
    const std::uint32_t* row_of;    ///< near rows: each pair's grain i; null for the whole list
    bool thin;                      ///< the near rows, not the whole list
  };
  /// Which code runs the contact pass, and whether the timed choice (kAuto) takes part.
  struct ContactPass {
    bool choose = false, timed = false;  ///< KernelChoice picks it / times this evaluation
    bool vector = false;                 ///< the vector pass (else the scalar loop)
    bool branch_free = false;            ///< Cundall–Strack's vector pass without its branch
  };
  template <bool kFriction>
  ContactRows contact_rows();
  template <bool kFriction>
  bool prepare_partner_sums(const PairList& list);
  ContactPass choose_contact_pass(bool friction, bool thin) const;
  std::uint8_t* friction_flags(const PairList& list, bool scatter, const ContactPass& pass);
  template <bool kFriction, bool kRelativeDamping, bool kScatter, bool kWet = false>
  double scalar_contact_pass(const ContactRows& rows);
  template <bool kFriction, bool kRelativeDamping>
  double vector_contact_pass(const ContactRows& rows, bool scatter, std::uint8_t* touched);
  template <bool kFriction, bool kScatter, bool kExtras = false>
  double finish_forces(const PairList& list, double kick_h);
  // The asperity clusters' evaluation and its stages (core/engine_asperity.cpp).
  void compute_forces_asperity(double kick_h);
  void asperity_offsets();
  double asperity_pairs();
  double asperity_finish(double kick_h);
  /// Rebuilds the lists, first re-sorting the grains into the last build's cell order
  /// when it is due.
  void rebuild();
  /// Builds the lists and the per-pair constants that go with them.
  void rebuild_lists();
  void set_pair_constants();  ///< 1/D_ij and m_ij of every contact-list pair
  template <class A>
  void transfer(A& a);  ///< save() and load(): one list of the fields

  Grains<D> g_;
  Box<D> box_;
  EngineParams p_;
  NeighborLists<D> lists_;
  PackingScratch packing_scratch_;
  ContactHistory<D, Vec<D>> history_;  // Cundall–Strack u_t, one per contact pair
  ContactHistory<D, double> damping_;  // contact.restitution_model = "stokes": γ, one per contact pair
  std::vector<Spin<D>> own_torque_;    // as own_force_ (friction)
  /// A slot with friction (Cundall–Strack, asperities): the partner's force and torque in
  /// one place, so the contact pass writes one place per pair and pass 2 reads one stream.
  struct FrictionSlot {
    Vec<D> f;
    Spin<D> t;
  };
  static_assert(sizeof(FrictionSlot) == sizeof(double) * (D + (D == 3 ? 3 : 1)), "friction_rows' slot layout");
  std::vector<FrictionSlot> pair_ft_;  // one per contact-list slot, with friction
  NearRows<D> near_;                   // the pairs that the contact pass tests (round grains)
  // max_i |x_i − x_i at the near rows' take|², from step_verlet's pass over the grains,
  // for the next force evaluation only (−1: not taken, the evaluation finds it itself).
  double near_moved2_ = -1.0;
  CarriedArrays<D> carried_;  // b1, b2, …: re-sorted with the grains
  bool gear_started_ = false;
  // Scratch, rewritten at every force evaluation before it is read, so re-sorts need
  // not carry it: asperity offsets (n per grain), per-grain sums over own pairs.
  std::vector<Vec<D>> asp_off_;     // asperity offsets, n per grain (Friction::kAsperity)
  std::vector<Vec<D>> asp_unit_;    // the ring at orientation 0: (cos 2πk/n, sin 2πk/n)
  std::vector<Vec<D>> pair_force_;  // one per contact-list slot, frictionless
  std::vector<Vec<D>> own_force_;   // per grain: the sum over its own pairs
  // Per grain, the partner sum added straight on by a one-thread pass (PartnerSums):
  // zero between evaluations (pass 2 reads each and zeroes it), so re-sorts need not
  // carry them. The frictionless pass uses partner_force_, Cundall–Strack partner_ft_.
  std::vector<Vec<D>> partner_force_;
  std::vector<FrictionSlot> partner_ft_;
  // Whether an evaluation has added onto the partners since Cundall–Strack's vector pass
  // last wrote the slots: its flags (touched_) then no longer say which slots hold zeros.
  bool scattered_ = false;
  std::vector<double> pair_inv_dij_, pair_mass_;  // one per contact pair: 1/D_ij, m_ij
  // Cundall–Strack's vector pass: per listed pair, whether it touched at the last
  // evaluation, valid for the list whose stamp is touched_stamp_ (0: for none). While
  // valid, an apart pair's slots and spring are zero from an earlier evaluation.
  std::vector<std::uint8_t> touched_;
  std::uint64_t touched_stamp_ = 0;
  std::vector<double> layer_scratch_;
  // fluid.profile = "wall": the law tabulated per grain size (not state: a function of the
  // plan), and the zero plane of the last refresh (not state: each refresh finds it anew).
  std::vector<WallTable> wall_tables_;
  double zero_plane_ = 0.0;
  // fluid.phi_skip_scope = "grain": grains moved δ/2 since their last refresh (scratch),
  // and whether packing_scratch_ holds the pair terms of the current lists (state).
  std::vector<unsigned char> phi_moved_;
  bool phi_terms_valid_ = false;
  // fluid.turbulence: ln X(t) ("stress"; state), and what follows from it and the plan:
  // the multipliers of u_i and of the lift, the field's modes and its update interval.
  double turb_y_ = 0.0;
  struct FlowScale {
    double u = 1.0, lift = 1.0;
  } flow_scale_;
  FluctuationField<D> field_;
  int turb_interval_ = 1;
  // "field": the modes' time, t_f = s + (t − t_c) u*/u*_0 with (t_c, s) set where an
  // onset ramp changed u* (state; t_f = t while u* is the plan's), and u*_0 the plan's.
  struct FieldClock {
    double t_change = 0.0, s = 0.0, rate = 1.0;
  } field_clock_;
  double field_u0_ = 0.0;
  double field_time() const { return field_clock_.s + (time_ - field_clock_.t_change) * field_clock_.rate; }
  void retime_field(double u_star);
  std::vector<double> turb_scratch_;  // the modes' cosines and sines, per thread (scratch)
  std::vector<double> turb_phases_;   // the modes' phases at the last update (scratch)
  double time_ = 0.0;
  long steps_ = 0;
  long sorts_ = 0;
  int team_ = 1;  // threads for the per-grain loops (team_size of p_.threads and N)
  double max_overlap_ = 0.0;
  KernelChoice contact_choice_;  // not state: a resumed run times the kernels afresh
  long phi_refreshes_ = 0, phi_skips_ = 0, phi_grains_refreshed_ = 0;
};

extern template class Engine<2>;
extern template class Engine<3>;

}  // namespace sedonset
