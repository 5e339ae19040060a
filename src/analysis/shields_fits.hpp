// Published empirical fits of the Shields curve, for the comparison curves on the
// Shields plot (MODEL.md §10, REFERENCES.md). Each fit is written in the variable its paper
// uses (Re*, D* or Re_p) and carries its source and validity range.
//
// Conversions (REFERENCES.md): R = s − 1, D* = d (R g/ν²)^(1/3), Re_p = sqrt(R g d³)/ν
// = D*^(3/2), Θ = u*²/(R g d), Re* = u* d/ν, hence Re* = sqrt(Θ) · D*^(3/2). A fit in D*
// or Re_p becomes a curve in the (Re*, Θc) plane through Re* = sqrt(Θc(D*)) D*^(3/2),
// which increases monotonically with D* for every fit below.
#pragma once

#include <string>
#include <vector>

namespace sedonset {

enum class FitVariable { kReStar, kDStar, kReP };

struct ShieldsFit {
  std::string id;     ///< short key, e.g. "paphitis2001"
  std::string label;  ///< legend text with the source
  FitVariable variable;
  double valid_lo, valid_hi;      ///< validity range, in `variable` (Paphitis D*-form: in Re*)
  bool range_in_re_star = false;  ///< the validity range is stated in Re* although the fit is in D*
  double (*theta_c)(double);      ///< Θc as a function of `variable`
};

/// Paphitis (2001), Coastal Eng. 43, 227, Re* form: 0.01 < Re* < 10^4.
double paphitis_re_star(double re_star);
/// Paphitis (2001), D* form: 0.1 < Re* < 10^4.
double paphitis_d_star(double d_star);
/// Soulsby & Whitehouse (1997), Proc. Pacific Coasts and Ports: all D*.
double soulsby_whitehouse(double d_star);
/// Brownlie (1981), Caltech report KH-R-43A, in Re_p: 3 < Re_p < 9000.
double brownlie(double re_p);
/// Cao, Pender & Meng (2006), J. Hydraul. Eng. 132, 1097, in Re_p: all Re_p, continuous at both joins.
double cao_pender_meng(double re_p);
/// van Rijn (1984), J. Hydraul. Eng. 110, 1431, piecewise in D*: all D*.
double van_rijn(double d_star);

/// Every fit, in the order they are drawn.
const std::vector<ShieldsFit>& shields_fits();

struct CurvePoint {
  double re_star, theta_c;
};

/// The fit as (Re*, Θc) points, only inside its validity range and inside
/// [re_min, re_max]; about `points` points, evenly spaced in log of the fit's variable.
std::vector<CurvePoint> shields_curve(const ShieldsFit& fit, double re_min, double re_max, int points = 200);

/// Every fit's curve as CSV: fit,label,re_star,theta_c.
std::string shields_fits_csv(double re_min, double re_max);

}  // namespace sedonset
