#include "io/config.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>

namespace sedonset {

std::string format_value(const Value& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) {
    if (std::isinf(*d)) return *d > 0 ? "inf" : "-inf";
    if (std::isnan(*d)) return "nan";
    std::string s = fmt::format("{}", *d);  // shortest representation that round-trips
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
  }
  auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  };
  if (const auto* s = std::get_if<std::string>(&v)) return quoted(*s);
  std::string out = "[";
  if (const auto* l = std::get_if<std::vector<double>>(&v))
    for (std::size_t k = 0; k < l->size(); ++k) out += (k ? ", " : "") + format_value(Value{(*l)[k]});
  if (const auto* l = std::get_if<std::vector<std::string>>(&v))
    for (std::size_t k = 0; k < l->size(); ++k) out += (k ? ", " : "") + quoted((*l)[k]);
  return out + "]";
}

double Config::real(const std::string& key) const {
  const Value& v = values.at(key);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}
std::int64_t Config::integer(const std::string& key) const { return std::get<std::int64_t>(values.at(key)); }
const std::string& Config::text(const std::string& key) const { return std::get<std::string>(values.at(key)); }
bool Config::flag(const std::string& key) const { return std::get<bool>(values.at(key)); }
const std::vector<double>& Config::reals(const std::string& key) const {
  return std::get<std::vector<double>>(values.at(key));
}
const std::vector<std::string>& Config::texts(const std::string& key) const {
  return std::get<std::vector<std::string>>(values.at(key));
}
bool Config::is_auto(const std::string& key) const {
  const auto* s = std::get_if<std::string>(&values.at(key));
  return s && *s == "auto";
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min(std::min(row[j], row[j - 1]) + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1));
      diag = up;
    }
  }
  return row[b.size()];
}

std::string_view name_part(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

std::optional<Value> from_node(const toml::node& n) {
  if (auto b = n.as_boolean()) return Value{b->get()};
  if (auto i = n.as_integer()) return Value{i->get()};
  if (auto d = n.as_floating_point()) return Value{d->get()};
  if (auto s = n.as_string()) return Value{s->get()};
  if (auto a = n.as_array()) {
    // A list of numbers, or of strings; an empty or mixed one is left to the key's check.
    std::vector<double> nums;
    std::vector<std::string> texts;
    for (const toml::node& e : *a) {
      if (auto i = e.as_integer())
        nums.push_back(static_cast<double>(i->get()));
      else if (auto d = e.as_floating_point())
        nums.push_back(d->get());
      else if (auto s = e.as_string())
        texts.push_back(s->get());
      else
        return std::nullopt;
    }
    if (!nums.empty() && !texts.empty()) return std::nullopt;
    if (!texts.empty()) return Value{texts};
    return Value{nums};
  }
  return std::nullopt;
}

std::string describe(const KeySpec& k) {
  switch (k.kind) {
    case Kind::kBool:
      return "must be true or false";
    case Kind::kText:
      return "must be a string";
    case Kind::kTextList:
      return "must be a non-empty list of strings";
    case Kind::kChoice: {
      std::string s = "must be one of";
      for (const auto& c : k.choices) s += " \"" + c + "\"";
      return s;
    }
    default: {
      auto num = [](double v) { return std::isinf(v) ? std::string("inf") : fmt::format("{:g}", v); };
      if (k.kind == Kind::kRealList)
        return fmt::format("must be a non-empty list of numbers, each in {}{}, {}{}", k.lo_open ? "(" : "[", num(k.lo),
                           num(k.hi), k.hi_open || std::isinf(k.hi) ? ")" : "]");
      return fmt::format("must be {}{}in {}{}, {}{}", k.kind == Kind::kRealOrAuto ? "\"auto\" or a number " : "",
                         k.kind == Kind::kInt ? "an integer " : "", k.lo_open ? "(" : "[", num(k.lo), num(k.hi),
                         k.hi_open || std::isinf(k.hi) ? ")" : "]");
    }
  }
}

/// Checks type and range; converts integers given for real keys.
std::optional<std::string> check(const KeySpec& k, Value& v) {
  const std::string shown = k.key + " = " + format_value(v);
  switch (k.kind) {
    case Kind::kBool:
      if (!std::holds_alternative<bool>(v)) return shown + ": " + describe(k);
      return std::nullopt;
    case Kind::kText:
      if (!std::holds_alternative<std::string>(v)) return shown + ": " + describe(k);
      return std::nullopt;
    case Kind::kChoice: {
      const auto* s = std::get_if<std::string>(&v);
      if (!s || std::find(k.choices.begin(), k.choices.end(), *s) == k.choices.end()) return shown + ": " + describe(k);
      return std::nullopt;
    }
    case Kind::kInt: {
      if (const double* d = std::get_if<double>(&v); d && std::floor(*d) == *d && std::abs(*d) < 9e18)
        v = static_cast<std::int64_t>(*d);
      const auto* i = std::get_if<std::int64_t>(&v);
      if (!i) return shown + ": " + describe(k);
      const auto x = static_cast<double>(*i);
      if (x < k.lo || x > k.hi) return shown + ": " + describe(k);
      return std::nullopt;
    }
    case Kind::kRealList: {
      if (const auto* i = std::get_if<std::int64_t>(&v)) v = std::vector<double>{static_cast<double>(*i)};
      if (const auto* d = std::get_if<double>(&v)) v = std::vector<double>{*d};
      const auto* l = std::get_if<std::vector<double>>(&v);
      if (!l || l->empty()) return shown + ": " + describe(k);
      for (double x : *l)
        if (!(std::isfinite(x) && (k.lo_open ? x > k.lo : x >= k.lo) && (k.hi_open ? x < k.hi : x <= k.hi)))
          return shown + ": " + describe(k);
      return std::nullopt;
    }
    case Kind::kTextList: {
      if (const auto* s = std::get_if<std::string>(&v)) v = std::vector<std::string>{*s};
      const auto* l = std::get_if<std::vector<std::string>>(&v);
      if (!l || l->empty()) return shown + ": " + describe(k);
      return std::nullopt;
    }
    case Kind::kRealOrAuto:
      if (const auto* s = std::get_if<std::string>(&v)) {
        if (*s == "auto") return std::nullopt;
        return shown + ": " + describe(k);
      }
      [[fallthrough]];
    case Kind::kReal: {
      if (const auto* i = std::get_if<std::int64_t>(&v)) v = static_cast<double>(*i);
      const double* d = std::get_if<double>(&v);
      if (!d) return shown + ": " + describe(k);
      const double x = *d;
      const bool ok = std::isfinite(x) && (k.lo_open ? x > k.lo : x >= k.lo) && (k.hi_open ? x < k.hi : x <= k.hi);
      if (!ok) return shown + ": " + describe(k);
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace

std::string suggest_key(std::string_view key) {
  // No key is near anything this long (and the quadratic distance would cost).
  if (key.size() > 64) return std::string();
  std::string best;
  std::size_t best_d = 1000;
  auto gap = [](std::string_view a, std::string_view b) {
    return a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  };
  for (const KeySpec& k : schema()) {
    // The length difference bounds each distance from below: skip keys that cannot win.
    if (std::min(gap(key, k.key), gap(name_part(key), name_part(k.key)) + 1) >= best_d) continue;
    const std::size_t d = std::min(edit_distance(key, k.key), edit_distance(name_part(key), name_part(k.key)) + 1);
    if (d < best_d) {
      best_d = d;
      best = k.key;
    }
  }
  return best_d <= std::max<std::size_t>(3, key.size() / 3) ? best : std::string();
}

ConfigResult load_config(std::string_view toml_text, std::string_view source,
                         const std::vector<std::string>& overrides) {
  ConfigResult out;
  std::vector<std::string>& err = out.errors;
  std::map<std::string, Value> given;

  int unknown = 0;
  auto take = [&](const std::string& key, std::optional<Value> v, const std::string& where) {
    if (!find_key(key)) {
      // A hint for the first few unknown keys: a file with dozens is not a typo.
      const std::string hint = ++unknown <= 8 ? suggest_key(key) : std::string();
      err.push_back(
          fmt::format("{}: unknown key{}{}", key, hint.empty() ? "" : " (did you mean " + hint + "?)", where));
      return;
    }
    if (!v) {
      err.push_back(
          fmt::format("{}: must be a number, string, boolean or a list of numbers or of strings, not a "
                      "table or a mixed list{}",
                      key, where));
      return;
    }
    given[key] = *v;
  };

  try {
    const toml::table root = toml::parse(toml_text, source);
    for (auto&& [section, node] : root) {
      const std::string sec(section.str());
      const auto* table = node.as_table();
      if (!table) {
        const std::string hint = suggest_key(sec);
        err.push_back(fmt::format("{}: top-level keys must sit in a section such as [fluid]{}", sec,
                                  hint.empty() ? "" : " (did you mean " + hint + "?)"));
        continue;
      }
      if (sec == "derived") continue;  // written by sedonset for information; recomputed
      for (auto&& [name, value] : *table) {
        const auto line = value.source().begin.line;
        take(sec + "." + std::string(name.str()), from_node(value), fmt::format(" (line {})", line));
      }
    }
  } catch (const toml::parse_error& e) {
    err.push_back(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line, e.source().begin.column,
                              e.description()));
    return out;
  }

  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      err.push_back(fmt::format("--set {}: expected section.key=value", o));
      continue;
    }
    const std::string key = o.substr(0, eq);
    const std::string text = o.substr(eq + 1);
    std::optional<Value> v;
    try {
      const toml::table t = toml::parse("v = " + text);
      v = from_node(*t.get("v"));
    } catch (const toml::parse_error&) {
      v = Value{text};  // a bare word: take it as a string (e.g. fluid.drag=linear)
    }
    take(key, v, " (--set)");
  }

  Config cfg;
  cfg.source = std::string(source);
  if (auto it = given.find("system.dim"); it != given.end()) {
    if (auto e = check(*find_key("system.dim"), it->second)) {
      err.push_back(*e);
      return out;  // everything else depends on the dimension
    }
    cfg.dim = static_cast<int>(std::get<std::int64_t>(it->second));
  }

  for (const KeySpec& k : schema()) {
    auto it = given.find(k.key);
    if (k.only_dim && k.only_dim != cfg.dim) {
      if (it != given.end())
        err.push_back(
            fmt::format("{} = {}: only applies to system.dim = {}", k.key, format_value(it->second), k.only_dim));
      continue;
    }
    if (it != given.end()) {
      if (auto e = check(k, it->second))
        err.push_back(*e);
      else
        cfg.values[k.key] = it->second;
      continue;
    }
    if (k.missing == Missing::kDefault) cfg.values[k.key] = cfg.dim == 2 ? *k.default_2d : *k.default_3d;
  }

  // The physical input form replaces Θ, Re* and s.
  static const char* const kPhysical[] = {"physical.diameter", "physical.grain_density", "physical.fluid_density",
                                          "physical.viscosity", "physical.u_star"};
  int n_phys = 0;
  for (const char* k : kPhysical) n_phys += given.count(k) ? 1 : 0;
  const bool physical = n_phys > 0 || given.count("physical.g");
  if (physical && cfg.has("run.protocol") && cfg.text("run.protocol") == "onset")
    err.push_back(
        "run.protocol = \"onset\": the [physical] form fixes Θ, but an onset ramp raises it; give "
        "fluid.re_star (and fluid.density_ratio) instead");
  if (physical) {
    for (const char* k : kPhysical)
      if (!given.count(k))
        err.push_back(
            fmt::format("{}: missing (the [physical] form needs all five of diameter, grain_density, fluid_density, "
                        "viscosity, u_star)",
                        k));
    for (const char* k : {"fluid.theta", "fluid.re_star", "fluid.density_ratio"})
      if (given.count(k))
        err.push_back(
            fmt::format("{} = {}: not allowed with the [physical] form, which sets it", k, format_value(given.at(k))));
    if (cfg.has("physical.grain_density") && cfg.has("physical.fluid_density") &&
        cfg.real("physical.grain_density") <= cfg.real("physical.fluid_density"))
      err.push_back(fmt::format(
          "physical.grain_density = {}: must exceed physical.fluid_density = {} (grains must sink)",
          format_value(cfg.values["physical.grain_density"]), format_value(cfg.values["physical.fluid_density"])));
    // Physical input means the grain's real drag, B1 = 3πρ_f ν D: Re* = u*D/ν is then the
    // "stokes" convention exactly (MODEL.md §4). The study's √3 convention would give a B1
    // about 6× off at s = 2.65. A config that names its convention keeps it.
    if (!given.count("fluid.re_star_convention")) cfg.values["fluid.re_star_convention"] = std::string("stokes");
  } else {
    // An onset ramp sets Θ itself (from onset.theta_prep up), so it needs only Re*.
    const bool onset = cfg.has("run.protocol") && cfg.text("run.protocol") == "onset";
    for (const char* k : {"fluid.theta", "fluid.re_star"})
      if (!given.count(k) && !(onset && std::string_view(k) == "fluid.theta"))
        err.push_back(fmt::format("{}: missing (required, or give the [physical] form)", k));
  }

  if (cfg.dim == 3 && cfg.has("fluid.phi_m") && cfg.has("fluid.phi_t") &&
      cfg.real("fluid.phi_m") <= cfg.real("fluid.phi_t"))
    err.push_back(fmt::format("fluid.phi_m = {}: must exceed fluid.phi_t = {}", format_value(cfg.values["fluid.phi_m"]),
                              format_value(cfg.values["fluid.phi_t"])));

  if (!err.empty()) return out;
  out.config = std::move(cfg);
  return out;
}

}  // namespace sedonset
