// The studies of MODEL.md §8 that compare threshold searches (docs/STUDIES.md):
//   sedonset lift        Θc(Re*) per λ = F_l/F_d, and the constant c of
//                        Θc(λ) = Θc(0)/(1 + c Θc(0) λ): lift.csv, lift.png
//   sedonset hysteresis  per e_n and Re*: Θc from cessation, then onset ramps from beds
//                        prepared at half of it: hysteresis.csv, hysteresis.png
//   sedonset profiles    bed profiles of a threshold study's runs at Θ ≈ Θc:
//                        profiles_by_re.csv, profiles_at_threshold.csv, profiles.png
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "study/onset_study.hpp"
#include "study/threshold_study.hpp"

namespace sedonset {

/// The group label of lift factor λ in a lift study's threshold.csv.
std::string lift_label(double lambda);

/// lift.csv (and lift.png) from a finished lift study's threshold.csv. Returns false,
/// saying why, if no Re* has λ = 0 and some λ > 0 bracketed.
bool write_lift(const std::filesystem::path& dir, const std::vector<double>& lambdas, int bootstrap, std::uint64_t seed,
                bool plot, std::ostream& out, std::ostream& log);

struct HysteresisOptions {
  std::vector<double> re_stars;
  std::vector<double> restitutions;  ///< e_n values of the main config
  ThresholdOptions threshold;        ///< members, search, seed (re_stars and labels are filled in)
  int onset_members = 10;
  /// Sizes of the onset beds (W or H, the config's study.size_axis), or empty: the box.
  /// Two or more give the large-bed limit: the joint Weibull fit's Θc (onset_theta_c).
  std::vector<double> onset_sizes;
  SizeAxis axis = SizeAxis::kLength;
  int bootstrap = 200;
  /// "key=value" overrides for the cessation searches alone (both sets'), e.g. a larger N
  /// or a longer run cap than the onset ramps have (study.cessation_set).
  std::vector<std::string> cessation_overrides;
  /// A second configuration (S-1 against S-3) searched and ramped at its own e_n.
  std::optional<StudyInput> reference;
};

/// Runs OUT/cessation (threshold per e_n and Re*), then OUT/onset (ramps from beds
/// prepared at Θ_prep = Θc_lo/2), the same for the reference under OUT/reference/, and
/// writes OUT/hysteresis.csv and the plot. Exit codes as run_threshold's.
int run_hysteresis(Executor& ex, const StudyInput& in, const HysteresisOptions& opt, std::atomic<bool>* interrupt,
                   std::ostream& out, std::ostream& log);

/// Profiles of a finished threshold study: for each Re* (and group), the moving members
/// at the lowest mobile level (the bracket's top, Θ ≈ Θc) averaged; their z_max, mobile-
/// layer velocity ratio and acceleration. Writes into out_dir (the study folder by default).
bool write_profiles(const std::filesystem::path& study_dir, const std::filesystem::path& out_dir, bool plot,
                    std::ostream& out, std::ostream& log);

}  // namespace sedonset
