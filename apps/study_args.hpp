// The arguments of the study commands, and how they map onto [study] keys: every
// option that is a list (or a study-only value) is shorthand for a key, so a study
// folder's config.toml reproduces the study (docs/USAGE.md "Every study option is a [study] key").
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "io/config.hpp"

namespace sedonset {

struct StudyArgs {
  std::string config;
  std::vector<std::string> set;
  std::vector<double> re_star, theta, mu, observation_times;
  std::vector<std::string> materials;
  std::vector<std::string> vary;           // threshold: KEY=v1,v2,… (repeatable; the cartesian product)
  std::vector<std::string> cessation_set;  // hysteresis: KEY=VALUE for the cessation searches alone
  std::vector<double> sizes;               // onset: W or H values (default study.size_*)
  std::vector<std::string> beds;           // onset: prepared beds, one per member
  double theta_c = -1.0;                   // onset: Θc of the Weibull excess (< 0: fitted)
  std::vector<double> lambdas;             // lift: λ values
  std::vector<double> restitutions;        // hysteresis: e_n values
  std::string reference;                   // hysteresis: a second config (S-1 against S-3)
  int onset_members = 0;                   // hysteresis: ramps per (e_n, Re*) (0: study.members)
  std::vector<double> onset_sizes;         // hysteresis: W or H of the onset beds (empty: the config's box)
  int members = 0;                         // 0: study.members
  double tol = 0;                          // 0: study.tol
  int fit_levels = -1;                     // < 0: study.fit_levels
  int jobs = 0;                            // 0: every core (one per MPI rank under mpirun)
  std::string out;
  std::int64_t seed = -1;
  bool quiet = false, no_plot = false;
  long stop_after = -1;
};

/// A study option that is also a [study] key: the command line's value becomes an
/// override, and the resolved config's value (from the file, or the override) is read
/// back into the option.
struct ListOption {
  const char* key;
  std::vector<double>* reals = nullptr;
  std::vector<std::string>* texts = nullptr;
  std::string* text = nullptr;
  double* real = nullptr;  ///< unset below 0
  int* integer = nullptr;  ///< unset at 0

  std::string as_override() const;  ///< "key=value", or empty when the option was not given
  void read_back(const Config& c) const;
};

std::vector<ListOption> list_options(StudyArgs& a);

/// The options of study command `kind` (threshold, plateaus, sweep, lift, hysteresis, onset).
void add_study_options(CLI::App* cmd, StudyArgs& a, const std::string& kind);

}  // namespace sedonset
