// Geometry of the 2D asperity clusters of MODEL.md §3: a grain is n equal disks
// ("asperities") of diameter d whose centres sit on a circle of radius a around the grain
// centre, evenly spaced by 2π/n. Lengths in any unit; the functions that take the
// effective diameter D return lengths in units of it.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace sedonset {

/// Area and polar second moment ∫∫ r² dA (about the origin) of a union of equal disks.
/// Exact boundary integrals (Green's theorem) over the arcs of each circle that no other
/// covers, each traversed anticlockwise about its own centre, so holes come out right:
/// area in closed form, the moment by Gauss–Legendre quadrature on each arc (its
/// integrand is a trigonometric polynomial of degree 4: round-off accuracy).
struct UnionMoments {
  double area;
  double polar_moment;
};
UnionMoments union_of_disks(const std::vector<Vec<2>>& centres, double radius);

/// The asperity centres of a cluster at orientation 0: a (cos 2πk/n, sin 2πk/n).
std::vector<Vec<2>> asperity_centres(int n, double a);

/// A cluster scaled so that its union area is that of a disk of diameter D = 1 (MODEL.md §3:
/// D_i = sqrt(4 A_i/π)): asperity diameter d, ring radius a, and the union's polar
/// moment per unit area (so I = m · inertia_per_mass for a uniform cluster of mass m).
struct ClusterShape {
  int n;
  double a_over_d;
  double d;  ///< D
  double a;  ///< D
  double area;
  double inertia_per_mass;  ///< D²
};
/// Throws std::invalid_argument naming the bad value (n outside 2…5, a/d outside [0, 10]).
ClusterShape cluster_shape(int n, double a_over_d);

/// The geometric friction μ_eff(n, a/d) of MODEL.md §3. One asperity P of a grain rests in
/// the groove of two adjacent asperities B1, B2 of an identical grain, touching both.
/// The force a frictionless contact P–B1 carries points along B1→P; "normal" is the line
/// from the contact point (the midpoint of B1 and P) to that grain's centre. μ_eff is
/// the tangent of the angle between the two. With φ = π/n, the centre at the origin,
/// B1 = a(cos φ, −sin φ), P = (a cos φ + sqrt(d² − a² sin² φ), 0).
/// For n = 2 this is tan(2 asin(a/d)).
double mu_eff(int n, double a_over_d);

/// Largest a/d with a groove that holds P against a normal push: beyond it the angle
/// above passes 90° (n = 2: 1/√2), or P no longer touches both (a sin φ ≥ d).
double max_a_over_d(int n);

/// The inverse of mu_eff on (0, max_a_over_d(n)), where μ_eff rises from 0 to ∞.
double a_over_d_for_mu_eff(int n, double mu);

}  // namespace sedonset
