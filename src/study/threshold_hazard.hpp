// The arrest hazard of each Re* of a threshold study (MODEL.md §8 "The arrest hazard",
// SPEC §13), for threshold.csv: the Weibull law with its rate log-linear in Θ fitted to
// every member of the levels near the search's Θc (stopped at t_s, or still moving at
// its cap: censored), and from it Θc(T), the Θ at which half the beds still move after
// an observation time T, at the study's own cap and at each study.observation_times.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/arrest_hazard.hpp"
#include "study/study_runner.hpp"

namespace sedonset {

struct HazardSettings {
  /// The fit takes the levels with |ln(Θ/Θc)| ≤ ln(1 + range), Θc the search's.
  double range = 0.5;
  double delay = 0.0;         ///< t_d, t0 (study.arrest_delay)
  std::vector<double> times;  ///< study.observation_times, t0
};

/// One level of the search: its Θ and its members' records.
struct HazardLevel {
  double theta = 0.0;
  const std::vector<MemberResult>* members = nullptr;
};

struct ThresholdHazard {
  ArrestHazardFit fit;
  double cap = 0.0;             ///< the run length at the search's Θc, t0
  double cap_advective = 0.0;   ///< the same in D/v0 (NaN without the fluid)
  ThetaAtTime at_cap;           ///< Θc(T) at T = cap
  std::vector<ThetaAtTime> at;  ///< at each settings.times
  /// What threshold.csv's `hazard` column says: "fitted", "rejected" (the log-linear form
  /// does not describe the levels; the values are still the fit's), or why there is no fit.
  std::string state() const;
};

/// The run length (t0) at Θ of a config with overrides (its Re* among them): a member still
/// moving then is censored. NaN when the config makes no plan. Plans are built once per Θ.
std::function<double(double)> run_length_at(std::string config_text, std::string source,
                                            std::vector<std::string> overrides);

/// A level's members as observations of the hazard: a stopped member is an arrest at t_s,
/// a moving one is censored at t_end; blown-up and unfinished members are left out.
std::vector<ArrestObservation> arrest_observations(double theta, const std::vector<MemberResult>& members);

/// The fit at one Re*. Blown-up and unfinished members are left out; a stopped member is
/// an arrest at t_s, a moving one is censored at t_end.
ThresholdHazard threshold_hazard(const std::vector<HazardLevel>& levels, double theta_c, double cap,
                                 double cap_advective, const HazardSettings& s);

/// One line of the table printed at the end: the fit and Θc(T) at the cap and at each time.
std::string hazard_line(const std::string& label, double re_star, const ThresholdHazard& h,
                        const std::vector<double>& times);

/// threshold.csv's columns for the hazard (names carry the observation times, in t0).
std::string hazard_csv_header(const std::vector<double>& times);
/// The same columns' cells, with a leading comma; empty cells where there is no value.
std::string hazard_csv_cells(const ThresholdHazard& h);

}  // namespace sedonset
