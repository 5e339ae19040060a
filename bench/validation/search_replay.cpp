// sedonset_replay: today's bisection against the hazard-guided search (study.search =
// "hazard") on recorded studies of one bed and Re* (#47 item 4; docs/STUDIES.md "The
// hazard-guided search"). For each seed set (a study's base seed) it replays bisection on
// that study's own records; the reference is the hazard fitted to every recorded member at
// once, and bisection's certainty is the spread of its Θc about that reference over the
// seed sets (its bracket is no confidence interval: with 5 members, seed sets' brackets
// need not overlap). It then replays the hazard-guided search to that relative width
// 2σ/Θc(T), choosing among every study's recorded levels. Costs are the recorded wall
// seconds of the runs each replay used.
//
//   sedonset_replay --re-star 0.3 --members 5 --tol 0.1 --study runs/validation/noise/base/re_0.3
//       --study runs/validation/noise/seeds_6_10/re_0.3 …   (one line)
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/rng.hpp"
#include "io/files.hpp"
#include "study/search_replay.hpp"

using namespace sedonset;

namespace {

/// --synthetic: both searches on beds drawn from a known law (the law of
/// tests/analysis/test_hazard_search.cpp: λ = exp(13.8 − 80Θ), k = 1.5, cap 500 √(0.23/Θ)
/// t0), where Θc(T = cap) = 0.25265 is known: bisection's rms error over `seeds` studies,
/// then the hazard-guided search to 2 rms/Θc, its rms error and both mean costs (Σ min(t_s,
/// cap), t0).
void synthetic(int members, double tol, int seeds) {
  const double truth = 0.25265;
  auto cap = [](double t) { return 500.0 * std::sqrt(0.23 / t); };
  struct Result {
    double cost = 0.0, levels = 0.0, err2 = 0.0;
    int fitted = 0;
  };
  auto run = [&](HazardSearchSettings h, std::uint64_t seed0) {
    Result r;
    for (int i = 0; i < seeds; ++i) {
      const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(i);
      HazardSearch s(h, cap);
      while (!s.done()) {
        const std::vector<double> next = s.next();
        if (next.empty()) break;
        for (double theta : next) {
          Rng rng(seed * 1000003ULL + static_cast<std::uint64_t>(std::llround(theta * 1e6)));
          const double lambda = std::exp(13.8 - 80.0 * theta), c = cap(theta);
          std::vector<ArrestObservation> obs;
          int moving = 0;
          for (int m = 0; m < members; ++m) {
            const double t = std::pow(-std::log(1.0 - rng.uniform()), 1.0 / 1.5) / lambda;
            obs.push_back(t < c ? ArrestObservation{theta, t, true} : ArrestObservation{theta, c, false});
            moving += t < c ? 0 : 1;
            r.cost += std::min(t, c);
          }
          r.levels += 1.0;
          s.report(theta, 2 * moving >= members, obs);
        }
      }
      r.err2 += (s.theta_c() - truth) * (s.theta_c() - truth);
      r.fitted += s.end() == HazardEnd::kTarget ? 1 : 0;
    }
    return r;
  };
  HazardSearchSettings b;
  b.search.tol = tol, b.members = members, b.max_levels = 40;
  b.delay = 1e9;  // nothing at risk: no fit, so bisection level for level
  const Result rb = run(b, 1);
  const double rms_b = std::sqrt(rb.err2 / seeds);
  HazardSearchSettings h = b;
  h.delay = 0.0;
  h.search.tol = 2.0 * rms_b / truth;
  const Result rh = run(h, 100001);  // other seeds: an independent set of studies
  fmt::print(
      "M = {}, bisection tol {:g}: rms error {:.4f} (2 rms/Θc = {:.3f}), {:.1f} levels, {:.0f} t0 | hazard-guided to "
      "that width: rms error {:.4f}, {:.1f} levels, {:.0f} t0, fitted {}/{}; cost ratio {:.2f}\n",
      members, tol, rms_b, 2.0 * rms_b / truth, rb.levels / seeds, rb.cost / seeds, std::sqrt(rh.err2 / seeds),
      rh.levels / seeds, rh.cost / seeds, rh.fitted, seeds, rh.cost / rb.cost);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Replay bisection and the hazard-guided search on recorded threshold studies"};
  double re_star = 0.0, tol = 0.1, range = 0.5;
  int members = 5, max_levels = 20;
  std::vector<std::string> studies;
  std::string csv_out, width = "spread";
  int synthetic_seeds = 0;
  app.add_option("--synthetic", synthetic_seeds,
                 "instead of records: this many studies on a drawn law, for M = 5 and 10 and tol 0.1 and 0.05");
  app.add_option("--re-star", re_star, "the Re* of the records to replay");
  app.add_option("--study", studies, "a study folder (runs.csv, config.toml, study.json); repeat for each seed set");
  app.add_option("--members", members, "members per level (the studies' study.members)")->check(CLI::Range(1, 1000));
  app.add_option("--tol", tol, "the studies' study.tol (bisection's bracket width)")->check(CLI::Range(1e-3, 1.0));
  app.add_option("--range", range, "study.hazard_range")->check(CLI::Range(0.0, 100.0));
  app.add_option("--max-levels", max_levels, "study.max_levels of the hazard-guided search")
      ->check(CLI::Range(3, 1000));
  app.add_option("--width", width,
                 "the hazard-guided search's target 2σ/Θc(T): spread (2 rms of bisection's Θc about the reference, "
                 "the default), own (each seed set's hazard reading of its bisection levels), or a number");
  app.add_option("--csv", csv_out, "write the table as CSV here as well");
  CLI11_PARSE(app, argc, argv);
  if (synthetic_seeds > 0) {
    for (int m : {5, 10})
      for (double t : {0.1, 0.05}) synthetic(m, t, synthetic_seeds);
    return 0;
  }
  if (studies.empty() || !(re_star > 0.0)) {
    std::cerr << "sedonset_replay: --re-star and at least one --study are needed (or --synthetic N)\n";
    return 2;
  }
  try {
    std::vector<std::filesystem::path> dirs(studies.begin(), studies.end());
    const ReplayPool pool = read_replay_pool(dirs, re_star);
    SearchSettings ss;
    ss.tol = tol;
    HazardSettings hz;
    hz.range = range;
    std::size_t recorded = 0;
    for (const auto& [theta, level] : pool.levels) recorded += level.size();
    fmt::print("Re* = {:g}: {} recorded runs at {} levels from {} studies; M = {}, bisection tol {:g}\n", re_star,
               recorded, pool.levels.size(), dirs.size(), members, tol);

    // The reference: every recorded member, the hazard at the run length at its Θc.
    std::vector<std::vector<MemberResult>> all;
    std::vector<HazardLevel> hl;
    all.reserve(pool.levels.size());
    for (const auto& [theta, level] : pool.levels) {
      std::vector<MemberResult> ms;
      for (const auto& [seed, rec] : level) ms.push_back({MemberKey{0, 0, 0, re_star, theta, seed, {}}, rec});
      all.push_back(std::move(ms));
      hl.push_back({theta, &all.back()});
    }
    // Bisection of each seed set on its own records, and the reference.
    std::vector<std::uint64_t> bases;
    std::vector<ReplayOutcome> bis;
    double centre = 0.0;
    for (const std::filesystem::path& dir : dirs) {
      nlohmann::json study = nlohmann::json::parse(std::ifstream(dir / "study.json"));
      bases.push_back(study.value("base_seed", std::uint64_t{1}));
      bis.push_back(replay_bisection(pool, ss, members, bases.back(), {}, hz));
      centre += std::log(bis.back().theta_c) / static_cast<double>(dirs.size());
    }
    centre = std::exp(centre);
    const double cap = pool_cap(pool)(centre);
    const ThresholdHazard ref = threshold_hazard(hl, centre, cap, NAN, hz);
    // Bisection's certainty: the spread of its Θc about the reference over the seed sets
    // (its bracket is no confidence interval), or each set's own hazard reading (--width own).
    double ss2 = 0.0;
    for (const ReplayOutcome& b : bis) ss2 += (b.theta_c - ref.at_cap.theta) * (b.theta_c - ref.at_cap.theta);
    const double rms = std::sqrt(ss2 / static_cast<double>(bis.size()));
    const double spread_width = 2.0 * rms / ref.at_cap.theta;
    fmt::print(
        "reference (every recorded member, levels within {:g}× of {:.4g}): Θc({:.4g} t0) = {:.4g} ± {:.2g} ({}; "
        "{} levels, {} arrests)\n",
        1.0 + range, centre, cap, ref.at_cap.theta, ref.at_cap.se, ref.state(), ref.fit.levels, ref.fit.arrests);
    fmt::print("bisection's Θc about it: rms {:.3g} over {} seed sets, 2 rms/Θc = {:.3f}\n", rms, bis.size(),
               spread_width);
    std::string csv =
        "re_star,base_seed,mode,state,levels,runs,core_seconds,theta_c,theta_lo,theta_hi,theta_c_T,sigma,T,"
        "width,hazard\n";
    fmt::print("{:>5} {:>10} {:>12} {:>5} {:>8} {:>8} {:>20} {:>18} {:>7} {:>7}\n", "seeds", "mode", "state", "runs",
               "core-s", "Θc", "bracket", "Θc(T) ± σ", "2σ/Θc", "T (t0)");
    double cost_b = 0.0, cost_h = 0.0, sh2 = 0.0;
    int nh = 0;
    for (std::size_t i = 0; i < bis.size(); ++i) {
      const ReplayOutcome& b = bis[i];
      const std::uint64_t base = bases[i];
      HazardSearchSettings hs;
      hs.search = ss;
      const double own = std::isfinite(b.sigma) && b.hazard_theta > 0 ? 2.0 * b.sigma / b.hazard_theta : tol;
      hs.search.tol = width == "own" ? own : width == "spread" ? spread_width : std::stod(width);
      hs.members = members, hs.range = range, hs.max_levels = max_levels;
      const ReplayOutcome h = replay_hazard(pool, hs, base, {});
      auto row = [&](const char* mode, const ReplayOutcome& o) {
        const double w = o.hazard_theta > 0 ? 2.0 * o.sigma / o.hazard_theta : NAN;
        fmt::print("{:>5} {:>10} {:>12} {:>5} {:>8.1f} {:>8.4g} {:>20} {:>18} {:>7.3f} {:>7.4g}{}\n",
                   fmt::format("{}–{}", base, base + members - 1), mode, o.state, o.runs, o.core_seconds, o.theta_c,
                   fmt::format("[{:.4g}, {:.4g}]", o.theta_lo, o.theta_hi),
                   std::isfinite(o.sigma) ? fmt::format("{:.4g} ± {:.2g}", o.hazard_theta, o.sigma) : o.hazard_state, w,
                   o.time, o.state == "missing" ? fmt::format("  (Θ = {:.6g} not recorded)", o.missing_theta) : "");
        csv += fmt::format("{:g},{},{},{},{},{},{:.3f},{:.10g},{:.10g},{:.10g},{:.10g},{:.6g},{:.6g},{:.6g},{}\n",
                           re_star, base, mode, o.state, o.levels.size(), o.runs, o.core_seconds, o.theta_c, o.theta_lo,
                           o.theta_hi, o.hazard_theta, o.sigma, o.time, w, o.hazard_state);
      };
      row("bisection", b);
      row("hazard", h);
      cost_b += b.core_seconds, cost_h += h.core_seconds;
      if (h.state != "missing") sh2 += (h.theta_c - ref.at_cap.theta) * (h.theta_c - ref.at_cap.theta), ++nh;
    }
    fmt::print("hazard-guided Θc about the reference: rms {:.3g} over {} seed sets (target 2σ/Θc: {})\n",
               nh ? std::sqrt(sh2 / nh) : NAN, nh, width);
    fmt::print("core-s in all: bisection {:.1f}, hazard {:.1f} (ratio {:.2f})\n", cost_b, cost_h, cost_h / cost_b);
    csv += fmt::format("{:g},,reference,{},{},,,{:.10g},,,{:.10g},{:.6g},{:.6g},{:.6g},\n", re_star, ref.state(),
                       ref.fit.levels, centre, ref.at_cap.theta, ref.at_cap.se, cap, spread_width);
    if (!csv_out.empty()) write_file_atomic(csv_out, csv);
  } catch (const std::exception& e) {
    std::cerr << "sedonset_replay: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
