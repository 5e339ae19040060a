// What a study command runs, read from the resolved configuration: every study option is a
// [study] key (the command line's lists are shorthand for them, apps/study_args.hpp), so
// the defaults, ranges and rules of a study live in the schema and here, never in the CLI.
// Errors read as config errors do: `study.key = value: rule (--option)` (MODEL.md §8).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/config.hpp"
#include "study/comparison_studies.hpp"
#include "study/onset_study.hpp"
#include "study/plateau_study.hpp"
#include "study/threshold_study.hpp"

namespace sedonset {

enum class StudyKind { kThreshold, kPlateaus, kSweep, kLift, kHysteresis, kOnset };

std::optional<StudyKind> study_kind(std::string_view name);
std::string_view study_name(StudyKind k);

/// `n` values log-spaced from lo to hi (lo alone when n = 1), each rounded to `digits`
/// significant digits so that folder names stay readable.
std::vector<double> log_grid(double lo, double hi, std::int64_t n, int digits);

/// The Re* values of a study: study.re_stars, else the kind's default (plateaus 0.1 and
/// 100, onset fluid.re_star, the others study.re_star_points from re_star_min to
/// re_star_max); sorted, without repeats.
std::vector<double> study_re_stars(StudyKind k, const Config& c);

/// study.theta_lo … study.fit_levels.
SearchSettings search_settings(const Config& c);
/// study.mobile_fraction and study.blowup: how a level's members vote.
VerdictRule verdict_rule(const Config& c);

/// The planned config's text, source and the user's overrides: what --vary re-plans
/// each of its values against.
struct StudySource {
  std::string text, source;
  std::vector<std::string> overrides;
};

/// Everything a study runs; only the part of its kind is filled in.
struct StudySetup {
  StudyKind kind = StudyKind::kThreshold;
  std::vector<double> re_stars;
  /// threshold (with --vary: one entry per group and Re*), plateaus, lift; the
  /// cessation part of hysteresis.
  ThresholdOptions threshold;
  std::vector<PlateauSetting> plateaus;  ///< plateaus
  std::vector<double> lambdas;           ///< lift: sorted, 0 first
  HysteresisOptions hysteresis;          ///< hysteresis (its reference config is the caller's)
  OnsetStudyOptions onset;               ///< onset
  SweepOptions sweep;                    ///< sweep
};

/// The study of kind k on the resolved config c (of dimension dim). Bad study options
/// are appended to errors, each naming its key, its value and the rule.
StudySetup setup_study(StudyKind k, const Config& c, const StudySource& src, std::vector<std::string>& errors);

}  // namespace sedonset
