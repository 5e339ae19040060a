// Run configuration: parse → validate → build (STYLE.md). A TOML file plus
// `--set section.key=value` overrides become a resolved Config holding every key
// (defaults filled in, derived lengths computed), or the full list of errors, each as
// `key = value: rule (hint)`. The schema in config_schema.cpp is the one place where
// keys, units, defaults and ranges live; docs/CONFIG.md's table is printed from it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace sedonset {

using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>, std::vector<std::string>>;

/// kRealOrAuto: a number in the key's range, or the string "auto" (the plan derives it).
/// kRealList: a non-empty list of numbers, each in the key's range (a single number is a
/// list of one); kTextList: a non-empty list of strings (TOML arrays, `--set k=[a, b]`).
enum class Kind { kBool, kInt, kReal, kRealOrAuto, kChoice, kText, kRealList, kTextList };
enum class Missing {
  kDefault,   ///< a default applies
  kRequired,  ///< must be given
  kDerived,   ///< computed from other keys when not given
  kOptional,  ///< may be absent (e.g. the [physical] form)
};

struct KeySpec {
  std::string key;  ///< "section.name"
  Kind kind;
  Missing missing;
  std::optional<Value> default_2d, default_3d;
  double lo = 0.0, hi = 0.0;  ///< numeric range (kInt, kReal)
  bool lo_open = false, hi_open = false;
  std::vector<std::string> choices;  ///< kChoice
  int only_dim = 0;                  ///< 0: both, 2 or 3: that dimension only
  std::string unit;
  std::string doc;
  /// Physics beyond the study (MODEL.md §12), off by default: a run's resolved config
  /// lists the key only when it differs from its default, so the files of the study's
  /// model stay as they were (the stored reference, reused study runs).
  bool extension = false;
};

const std::vector<KeySpec>& schema();
const KeySpec* find_key(std::string_view key);

/// The schema as a Markdown table (for docs/CONFIG.md and `sedonset keys`).
std::string schema_markdown();

class Config {
 public:
  int dim = 3;
  std::map<std::string, Value> values;  ///< every key that applies, resolved
  std::string source;                   ///< file name or preset, for messages

  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::vector<double>& reals(const std::string& key) const;
  const std::vector<std::string>& texts(const std::string& key) const;
  /// A kRealOrAuto key given as "auto".
  bool is_auto(const std::string& key) const;
  bool has(const std::string& key) const { return values.count(key) != 0; }
};

struct ConfigResult {
  std::optional<Config> config;
  std::vector<std::string> errors;
};

/// Parses, applies overrides ("section.key=value", value read as a TOML value, else a
/// string), fills defaults, validates every key and the cross-field rules.
ConfigResult load_config(std::string_view toml_text, std::string_view source,
                         const std::vector<std::string>& overrides = {});

/// Formats a value the way the resolved config.toml writes it (floats round-trip exactly).
std::string format_value(const Value& v);

/// Nearest valid key to a misspelt one (empty if nothing is close).
std::string suggest_key(std::string_view key);

}  // namespace sedonset
