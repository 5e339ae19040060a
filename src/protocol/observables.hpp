// Observables of MODEL.md §7: instantaneous samples (flux, mobile grains, energies, maxima)
// and time-averaged z profiles from exact slab intersections. Reduced units; the flux
// q = Σ V_i v_x,i / A is reported as q* = q/sqrt(g' D³), numerically the same here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/engine.hpp"

namespace sedonset {

struct Sample {
  double t = 0.0;
  double q_star = 0.0;          ///< flux per unit width
  long mobile = 0;              ///< grains with |v| > v_thresh
  double kinetic_energy = 0.0;  ///< m g' D
  double a_max = 0.0;           ///< max |a_i|, g'
  double v_max = 0.0;           ///< max |v_i|, sqrt(g'D)
  double z_top = 0.0;           ///< highest grain centre
  double z_max_mobile = 0.0;    ///< highest centre of a mobile grain (0 if none)
};

template <int D>
Sample measure(const Engine<D>& e, double v_thresh);

/// Time-averaged profiles: bin k covers [k dz, (k+1) dz).
struct Profiles {
  double dz = 0.25;
  std::vector<double> z;                ///< bin centre
  std::vector<double> phi;              ///< packing fraction (exact slab intersection)
  std::vector<double> vx_grain;         ///< solid-volume-weighted grain v_x
  std::vector<double> vx_fluid;         ///< model fluid v0 f(φ(z)) at the bin's φ
  std::vector<double> ax_over_theta_g;  ///< solid-weighted horizontal grain acceleration / (Θ g')
  int samples = 0;
};

/// Keeps profile samples in a bounded buffer (decimated by 2 when full, so memory stays
/// fixed however long the run) and averages those in the final window of the run.
class ProfileAccumulator {
 public:
  ProfileAccumulator(double dz, double height, double theta, std::size_t capacity = 256);

  template <int D>
  void add(const Engine<D>& e);

  /// Average over the kept samples with t ≥ t_from (the last sample if none is).
  Profiles average(double t_from) const;

  /// The kept frames and the decimation state, for checkpoints (core/state_io.hpp).
  template <class A>
  void transfer(A& a) {
    a.field("profiles.offered", offered_);
    a.field("profiles.stride", stride_);
    std::uint64_t frames = frames_.size();
    a.field("profiles.frames", frames);
    if constexpr (A::kLoading) {
      if (frames > capacity_ || stride_ < 1) a.invalid("profile frames out of range");
      frames_.resize(static_cast<std::size_t>(frames));
    }
    for (Frame& fr : frames_) {
      a.field("profiles.t", fr.t);
      for (std::vector<double>* v : {&fr.phi, &fr.solid, &fr.vx, &fr.ax, &fr.fluid}) {
        a.field("profiles.bins", *v);
        if constexpr (A::kLoading)
          if (v->size() != bins_) a.invalid("a profile frame of another bin count");
      }
    }
  }

 private:
  struct Frame {
    double t;
    std::vector<double> phi, solid, vx, ax, fluid;  // solid: Σ overlap (weights for vx, ax)
  };
  double dz_, theta_;
  std::size_t bins_, capacity_;
  long offered_ = 0, stride_ = 1;
  std::vector<Frame> frames_;
};

/// Bed characterisation from a φ profile and the solid height H_s = Σ V_i / A:
/// φ_bulk = mean φ over bins centred in [1, max(1.5, H_s)] (above the floor layering,
/// inside the bed for any φ < 1); the surface is the highest z with φ ≥ φ_bulk/2.
struct BedShape {
  double phi_bulk;
  double surface;
};
BedShape bed_shape(const Profiles& p, double solid_height);

}  // namespace sedonset
