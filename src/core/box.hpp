// The simulation domain: periodic in x (and y in 3D), bounded below by the floor z = 0,
// open above. Lengths in units of the mean diameter D.
#pragma once

#include <cmath>

#include "core/vec.hpp"

namespace sedonset {

template <int D>
struct Box {
  /// Periodic lengths; component kZ is unused (z is not periodic).
  Vec<D> length{};

  static constexpr int kPeriodic = D - 1;  ///< x, or x and y

  /// Horizontal area (3D: L_x L_y) or length (2D: L_x): the "A" of the flux q.
  double area() const {
    double a = 1.0;
    for (int k = 0; k < kPeriodic; ++k) a *= length[k];
    return a;
  }

  /// Maps the periodic components of p into [0, L).
  void wrap(Vec<D>& p) const {
    for (int k = 0; k < kPeriodic; ++k) {
      p[k] -= length[k] * std::floor(p[k] / length[k]);
      if (p[k] >= length[k]) p[k] = 0.0;  // −tiny/L rounds to 1.0 above
    }
  }
};

}  // namespace sedonset
