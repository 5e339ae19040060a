#include "study/vary.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "io/run_plan.hpp"

namespace sedonset {

namespace {
std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}
/// A value as a label shows it: without TOML's quotes, and with no character that a
/// folder name or an unquoted CSV field cannot hold.
std::string label_text(std::string v) {
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) v = v.substr(1, v.size() - 2);
  for (char& c : v)
    if (c == '/' || c == ',' || c == ' ' || c == '\\' || c == '"') c = '-';
  return v;
}
}  // namespace

std::string study_owned_key(const std::string& key) {
  const bool study_key = key.rfind("study.", 0) == 0;
  if (!study_key && key != "fluid.theta" && key != "fluid.re_star" && key != "run.protocol" && key != "run.seed")
    return "";
  return fmt::format("{} is set by the study itself ({})", key,
                     key == "fluid.re_star" ? "use --re-star"
                     : study_key            ? "give it with --set or the [study] table"
                                            : "Θ is searched, seeds are run.seed + member");
}

std::vector<std::string> step_override_errors(const std::string& option, const std::vector<std::string>& args,
                                              const std::vector<std::string>& forbidden, const std::string& config_text,
                                              const std::string& source, const std::vector<std::string>& overrides) {
  std::vector<std::string> errors, keys;
  for (const std::string& a : args) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size()) {
      errors.push_back(fmt::format("{} {}: expected KEY=VALUE (e.g. system.n=1600)", option, a));
      continue;
    }
    const std::string key = trim(a.substr(0, eq));
    if (std::string why = study_owned_key(key); !why.empty() || std::count(forbidden.begin(), forbidden.end(), key)) {
      if (why.empty()) why = fmt::format("{} is set per entry of the study", key);
      errors.push_back(fmt::format("{} {}: {}", option, a, why));
      continue;
    }
    if (std::count(keys.begin(), keys.end(), key)) {
      errors.push_back(fmt::format("{} {}: {} is given twice", option, a, key));
      continue;
    }
    keys.push_back(key);
    std::vector<std::string> o = overrides;
    o.push_back(key + "=" + trim(a.substr(eq + 1)));
    for (const std::string& e : plan_from_text(config_text, source, o).errors)
      errors.push_back(fmt::format("{} {}: {}", option, a, e));
  }
  // Each value valid alone, all of them together (a derived check may join two keys).
  if (errors.empty() && args.size() > 1) {
    std::vector<std::string> o = overrides;
    o.insert(o.end(), args.begin(), args.end());
    for (const std::string& e : plan_from_text(config_text, source, o).errors)
      errors.push_back(fmt::format("{} (all {} together): {}", option, args.size(), e));
  }
  return errors;
}

std::vector<VaryAxis> parse_vary(const std::vector<std::string>& args, std::vector<std::string>& errors) {
  std::vector<VaryAxis> axes;
  for (const std::string& a : args) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size()) {
      errors.push_back(fmt::format("--vary {}: expected KEY=v1,v2,… (e.g. contact.restitution=0.1,0.5,0.9)", a));
      continue;
    }
    VaryAxis ax{trim(a.substr(0, eq)), {}};
    const std::string list = a.substr(eq + 1);
    std::size_t from = 0;
    for (;;) {
      const auto comma = list.find(',', from);
      ax.values.push_back(trim(list.substr(from, comma == std::string::npos ? std::string::npos : comma - from)));
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
    if (const std::string why = study_owned_key(ax.key); !why.empty()) {
      errors.push_back(fmt::format("--vary {}: {}", a, why));
      continue;
    }
    if (std::any_of(axes.begin(), axes.end(), [&](const VaryAxis& o) { return o.key == ax.key; })) {
      errors.push_back(fmt::format("--vary {}: {} is varied twice (give all its values in one --vary)", a, ax.key));
      continue;
    }
    bool ok = true;
    for (std::size_t i = 0; i < ax.values.size(); ++i) {
      if (ax.values[i].empty()) {
        errors.push_back(fmt::format("--vary {}: empty value", a));
        ok = false;
        break;
      }
      if (std::find(ax.values.begin(), ax.values.begin() + static_cast<long>(i), ax.values[i]) !=
          ax.values.begin() + static_cast<long>(i)) {
        errors.push_back(fmt::format("--vary {}: value {} given twice", a, ax.values[i]));
        ok = false;
        break;
      }
    }
    if (ok) axes.push_back(std::move(ax));
  }
  return axes;
}

std::vector<VaryGroup> vary_groups(const std::vector<VaryAxis>& axes) {
  std::vector<VaryGroup> out(1);
  for (const VaryAxis& ax : axes) {
    std::vector<VaryGroup> next;
    for (const VaryGroup& g : out)
      for (const std::string& v : ax.values) {
        VaryGroup h = g;
        h.label += (h.label.empty() ? "" : "_") + ax.key + "=" + label_text(v);
        h.overrides.push_back(ax.key + "=" + v);
        h.values.push_back(label_text(v));
        next.push_back(std::move(h));
      }
    out = std::move(next);
  }
  return axes.empty() ? std::vector<VaryGroup>{} : out;
}

std::vector<std::string> vary_errors(const std::vector<VaryAxis>& axes, const std::string& config_text,
                                     const std::string& source, const std::vector<std::string>& overrides) {
  std::vector<std::string> errors;
  for (const VaryAxis& ax : axes) {
    // An unknown key is said once (with the nearest valid one), not once per value.
    const std::size_t n = find_key(ax.key) ? ax.values.size() : 1;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::string> o = overrides;
      o.push_back(ax.key + "=" + ax.values[i]);
      const PlanResult pr = plan_from_text(config_text, source, o);
      for (const std::string& e : pr.errors) errors.push_back(fmt::format("--vary {}={}: {}", ax.key, ax.values[i], e));
    }
    if (std::any_of(overrides.begin(), overrides.end(),
                    [&](const std::string& o) { return o.rfind(ax.key + "=", 0) == 0; }))
      errors.push_back(fmt::format("--vary {}: also given with --set (the varied values replace it)", ax.key));
  }
  return errors;
}

}  // namespace sedonset
