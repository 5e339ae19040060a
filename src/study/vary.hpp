// `sedonset threshold --vary KEY=v1,v2,…`: a threshold study over the cartesian product
// of configuration values, one search per (combination, Re*), run as the groups of one
// study (the machinery of plateaus and lift). Reduced units as everywhere (MODEL.md §1).
#pragma once

#include <string>
#include <vector>

namespace sedonset {

/// One --vary argument: a configuration key and the values it takes, as written (each
/// value is read as TOML by the override machinery, a bare word as a string).
struct VaryAxis {
  std::string key;
  std::vector<std::string> values;
};

/// One combination of the axes' values.
struct VaryGroup {
  std::string label;                   ///< e.g. "contact.restitution=0.5_fluid.b=2": folder name and `group`
  std::vector<std::string> overrides;  ///< "key=value", one per axis
  std::vector<std::string> values;     ///< the values alone, one per axis (CSV columns)
};

/// Why a study's own value of KEY may not be overridden per group or per step (fluid.theta
/// and run.protocol are the protocol's, fluid.re_star the --re-star list's, run.seed the
/// members', study.* the study's own), or empty when it may.
std::string study_owned_key(const std::string& key);

/// "key=value" overrides for one step of a study (hysteresis --cessation-set): the form, a
/// key given twice or owned by the study, each value planned on the base config with the
/// user's overrides, then all of them together. Errors name the option (e.g.
/// "--cessation-set") and the argument.
std::vector<std::string> step_override_errors(const std::string& option, const std::vector<std::string>& args,
                                              const std::vector<std::string>& forbidden, const std::string& config_text,
                                              const std::string& source, const std::vector<std::string>& overrides);

/// Parses the --vary arguments. Errors (appended) name the argument and the rule: the
/// form KEY=v1,v2,…, a key given twice, keys the study itself sets (fluid.theta,
/// fluid.re_star, run.protocol, run.seed, study.*), empty or repeated values. Whether a
/// key exists and each value is in range is checked by planning (vary_errors).
std::vector<VaryAxis> parse_vary(const std::vector<std::string>& args, std::vector<std::string>& errors);

/// The cartesian product, the first axis varying slowest.
std::vector<VaryGroup> vary_groups(const std::vector<VaryAxis>& axes);

/// Every value planned on the base config with the user's overrides: each config error
/// comes back prefixed by its --vary argument, as a config error would read.
std::vector<std::string> vary_errors(const std::vector<VaryAxis>& axes, const std::string& config_text,
                                     const std::string& source, const std::vector<std::string>& overrides);

}  // namespace sedonset
