#include "study/study_setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "study/vary.hpp"

namespace sedonset {

namespace {

constexpr std::string_view kNames[] = {"threshold", "plateaus", "sweep", "lift", "hysteresis", "onset"};

std::vector<double> sorted_unique(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::vector<double> reals_or(const Config& c, const std::string& key, std::vector<double> fallback) {
  return c.has(key) ? c.reals(key) : std::move(fallback);
}

SizeAxis size_axis(const Config& c) {
  return c.text("study.size_axis") == "fill" ? SizeAxis::kFill : SizeAxis::kLength;
}

std::string list_text(const std::vector<double>& v) { return format_value(Value{v}); }

OnsetStudyOptions onset_options(const Config& c, std::vector<double> re_stars, std::vector<std::string>& errors) {
  OnsetStudyOptions o;
  o.re_stars = std::move(re_stars);
  o.axis = size_axis(c);
  o.members = static_cast<int>(c.integer("study.members"));
  o.base_seed = static_cast<std::uint64_t>(c.integer("run.seed"));
  o.bootstrap = static_cast<int>(c.integer("study.bootstrap"));
  if (c.has("study.theta_c")) o.theta_c = c.real("study.theta_c");
  if (c.has("study.sizes")) {
    o.sizes = c.reals("study.sizes");
  } else if (c.has("study.size_min")) {
    const double lo = c.real("study.size_min");
    o.sizes = log_grid(lo, c.has("study.size_max") ? c.real("study.size_max") : lo, c.integer("study.size_points"), 3);
  }
  o.sizes = sorted_unique(o.sizes);
  if (c.has("study.beds")) {
    const std::vector<std::string>& beds = c.texts("study.beds");
    if (o.sizes.size() > 1)
      errors.push_back(
          fmt::format("study.beds: prepared beds have one size, but the study has {} ({}; give --sizes once or leave "
                      "study.size_min out)",
                      o.sizes.size(), list_text(o.sizes)));
    o.members = static_cast<int>(beds.size());
    for (const std::string& b : beds) {
      if (!std::filesystem::is_regular_file(b))
        errors.push_back(fmt::format("study.beds: {}: no such file (--bed)", b));
      else
        o.beds.push_back(std::filesystem::absolute(b).string());
    }
  }
  return o;
}

std::vector<double> lift_lambdas(const Config& c, std::vector<std::string>& errors) {
  const std::vector<double> l = sorted_unique(reals_or(c, "study.lambdas", {0.0, 1.0, 2.0, 3.0}));
  if (l.front() != 0.0)
    errors.push_back(
        fmt::format("study.lambdas = {}: must hold 0, the reference of the fit of c (--lambda)", list_text(l)));
  else if (l.size() < 2)
    errors.push_back(fmt::format("study.lambdas = {}: needs at least one λ > 0 besides 0 (--lambda)", list_text(l)));
  return l;
}

}  // namespace

std::optional<StudyKind> study_kind(std::string_view name) {
  for (std::size_t k = 0; k < std::size(kNames); ++k)
    if (kNames[k] == name) return static_cast<StudyKind>(k);
  return std::nullopt;
}

std::string_view study_name(StudyKind k) { return kNames[static_cast<std::size_t>(k)]; }

std::vector<double> log_grid(double lo, double hi, std::int64_t n, int digits) {
  std::vector<double> out;
  for (std::int64_t k = 0; k < n; ++k) {
    const double v = n == 1 ? lo : lo * std::pow(hi / lo, static_cast<double>(k) / static_cast<double>(n - 1));
    out.push_back(std::stod(fmt::format("{:.{}g}", v, digits)));
  }
  return out;
}

std::vector<double> study_re_stars(StudyKind k, const Config& c) {
  if (c.has("study.re_stars")) return sorted_unique(c.reals("study.re_stars"));
  switch (k) {
    case StudyKind::kPlateaus:
      return {0.1, 100.0};
    case StudyKind::kOnset:
      return {c.real("fluid.re_star")};
    default:
      return sorted_unique(
          log_grid(c.real("study.re_star_min"), c.real("study.re_star_max"), c.integer("study.re_star_points"), 2));
  }
}

SearchSettings search_settings(const Config& c) {
  SearchSettings s;
  s.theta_lo = c.real("study.theta_lo");
  s.theta_hi = c.real("study.theta_hi");
  s.theta_min = c.real("study.theta_min");
  s.theta_max = c.real("study.theta_max");
  s.tol = c.real("study.tol");
  s.fit_levels = static_cast<int>(c.integer("study.fit_levels"));
  return s;
}

VerdictRule verdict_rule(const Config& c) {
  return {c.real("study.mobile_fraction"), c.text("study.blowup") == "mobile"};
}

StudySetup setup_study(StudyKind k, const Config& c, const StudySource& src, std::vector<std::string>& errors) {
  StudySetup s;
  s.kind = k;
  s.re_stars = study_re_stars(k, c);
  const auto seed = static_cast<std::uint64_t>(c.integer("run.seed"));
  const int members = static_cast<int>(c.integer("study.members"));
  if (k == StudyKind::kOnset) {
    s.onset = onset_options(c, s.re_stars, errors);
    return s;
  }
  if (k == StudyKind::kSweep) {
    if (!c.has("study.thetas")) errors.push_back("study.thetas: the sweep needs a list of Θ values (--theta)");
    s.sweep = {s.re_stars, sorted_unique(reals_or(c, "study.thetas", {})), members, seed, verdict_rule(c)};
    return s;
  }
  ThresholdOptions& o = s.threshold;
  o.members = members;
  o.verdict = verdict_rule(c);
  o.early_verdict = c.flag("study.early_verdict");
  o.search = search_settings(c);
  o.base_seed = seed;
  o.hazard.range = c.real("study.hazard_range");
  o.hazard.delay = c.real("study.arrest_delay");
  o.hazard.times = sorted_unique(reals_or(c, "study.observation_times", {}));
  o.hazard_search = c.text("study.search") == "hazard";
  o.max_levels = static_cast<int>(c.integer("study.max_levels"));
  o.search_time = c.real("study.search_time");
  if (o.hazard_search && o.search.fit_levels > 0)
    errors.push_back(
        fmt::format("study.fit_levels = {}: the extra levels of the power-law fits belong to bisection; "
                    "with study.search = \"hazard\" it must be 0",
                    o.search.fit_levels));
  if (o.hazard_search && o.search_time > 0.0 && !(o.search_time > o.hazard.delay))
    errors.push_back(fmt::format("study.search_time = {:g} t0: must be after study.arrest_delay = {:g} t0",
                                 o.search_time, o.hazard.delay));
  for (double t : o.hazard.times)
    if (!(t > o.hazard.delay))
      errors.push_back(
          fmt::format("study.observation_times: {:g} t0 is not after study.arrest_delay = {:g} t0", t, o.hazard.delay));
  for (const std::string& e : validate(o.search)) errors.push_back(e);
  // Each kind below runs one search per (group, Re*): the groups' labels and overrides.
  auto add_group = [&](const std::string& label, const std::vector<std::string>& overrides) {
    for (double r : s.re_stars) {
      o.re_stars.push_back(r);
      o.labels.push_back(label);
      o.overrides.push_back(overrides);
    }
  };
  switch (k) {
    case StudyKind::kPlateaus:
      s.plateaus = plateau_settings(reals_or(c, "study.mu", {}),
                                    c.has("study.materials") ? c.texts("study.materials") : std::vector<std::string>{},
                                    c.dim, errors);
      for (const PlateauSetting& st : s.plateaus) add_group(st.label, st.overrides);
      break;
    case StudyKind::kLift:
      s.lambdas = lift_lambdas(c, errors);
      for (double l : s.lambdas) add_group(lift_label(l), {fmt::format("fluid.lift={:.17g}", l)});
      break;
    case StudyKind::kHysteresis: {
      HysteresisOptions& h = s.hysteresis;
      h.re_stars = s.re_stars;
      h.restitutions = reals_or(c, "study.restitutions", {0.1, 0.2, 0.5, 0.8, 0.9});
      h.threshold = o;
      const int onset_members = static_cast<int>(c.integer("study.onset_members"));
      h.onset_members = onset_members > 0 ? onset_members : members;
      h.onset_sizes = sorted_unique(reals_or(c, "study.onset_sizes", {}));
      h.axis = size_axis(c);
      h.bootstrap = static_cast<int>(c.integer("study.bootstrap"));
      if (c.has("study.cessation_set")) {
        const std::vector<std::string> set = c.texts("study.cessation_set");
        const std::vector<std::string> e =
            step_override_errors("--cessation-set", set, {"contact.restitution"}, src.text, src.source, src.overrides);
        errors.insert(errors.end(), e.begin(), e.end());
        if (e.empty()) h.cessation_overrides = set;
      }
      break;
    }
    default:
      if (c.has("study.vary")) {
        const std::vector<VaryAxis> axes = parse_vary(c.texts("study.vary"), errors);
        if (!errors.empty()) break;
        for (const std::string& e : vary_errors(axes, src.text, src.source, src.overrides)) errors.push_back(e);
        for (const VaryAxis& ax : axes) o.columns.push_back(ax.key);
        for (const VaryGroup& g : vary_groups(axes)) {
          add_group(g.label, g.overrides);
          o.column_values.resize(o.labels.size(), g.values);
        }
      } else {
        o.re_stars = s.re_stars;
      }
  }
  return s;
}

}  // namespace sedonset
