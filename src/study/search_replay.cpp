#include "study/search_replay.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "io/files.hpp"
#include "io/run_plan.hpp"

namespace sedonset {

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read it (a study folder has config.toml)", p.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The recorded level nearest Θ (recorded Θ carry 10 digits), or nullptr.
const std::map<std::uint64_t, RunRecord>* level_at(const ReplayPool& pool, double theta) {
  auto it = pool.levels.lower_bound(theta * (1.0 - 1e-8));
  if (it == pool.levels.end() || std::abs(it->first / theta - 1.0) > 1e-8) return nullptr;
  return &it->second;
}

/// The members of a level: seeds base … base + M − 1 if recorded, else the first block of
/// M consecutive recorded seeds; empty when there is none.
std::vector<MemberResult> members_at(const ReplayPool& pool, double theta, int members, std::uint64_t base) {
  const auto* level = level_at(pool, theta);
  if (!level) return {};
  auto block = [&](std::uint64_t b) {
    std::vector<MemberResult> out;
    for (int m = 0; m < members; ++m) {
      auto it = level->find(member_seed(b, m));
      if (it == level->end()) return std::vector<MemberResult>{};
      MemberResult r;
      r.key.member = m, r.key.theta = theta, r.key.seed = it->first, r.key.re_star = pool.re_star;
      r.record = it->second;
      out.push_back(r);
    }
    return out;
  };
  if (auto own = block(base); !own.empty()) return own;
  for (const auto& [seed, rec] : *level)
    if (auto other = block(seed); !other.empty()) return other;
  return {};
}

void count(ReplayOutcome& o, const std::vector<MemberResult>& ms) {
  o.runs += static_cast<int>(ms.size());
  for (const MemberResult& m : ms) o.core_seconds += m.record.wall_seconds;
}

}  // namespace

ReplayPool read_replay_pool(const std::vector<std::filesystem::path>& studies, double re_star) {
  ReplayPool pool;
  pool.re_star = re_star;
  for (const std::filesystem::path& dir : studies) {
    const auto rows = read_csv_table(dir / "runs.csv");
    if (pool.config_text.empty()) pool.config_text = slurp(dir / "config.toml");
    int here = 0;
    for (const auto& row : rows) {
      auto get = [&](const char* key) -> const std::string& {
        auto it = row.find(key);
        if (it == row.end()) throw std::runtime_error(fmt::format("{}: runs.csv has no column {}", dir.string(), key));
        return it->second;
      };
      if (std::abs(std::stod(get("re_star")) / re_star - 1.0) > 1e-8) continue;
      RunRecord r;
      r.status = get("status");
      if (!finished(r)) continue;
      r.t_stop = get("t_stop").empty() ? -1.0 : std::stod(get("t_stop"));  // empty: still moving
      r.t_end = std::stod(get("t_end"));
      r.wall_seconds = std::stod(get("wall_seconds"));
      const double theta = std::stod(get("theta"));
      const auto seed = static_cast<std::uint64_t>(std::stoull(get("seed")));
      auto& level = pool.levels[theta];
      if (level.count(seed)) continue;  // the same run in two folders: the first
      level[seed] = r;
      ++here;
    }
    if (here == 0)
      throw std::runtime_error(fmt::format("{}: runs.csv has no finished run at Re* = {:g}", dir.string(), re_star));
  }
  pool.overrides = {fmt::format("fluid.re_star={:.17g}", re_star)};
  return pool;
}

std::function<double(double)> pool_cap(const ReplayPool& pool) {
  auto cap = run_length_at(pool.config_text, "config.toml", pool.overrides);
  return [cap](double theta) {
    const double t = cap(theta);
    if (!std::isfinite(t)) throw std::runtime_error("the study's config.toml does not make a run plan");
    return t;
  };
}

ReplayOutcome replay_bisection(const ReplayPool& pool, const SearchSettings& s, int members, std::uint64_t base,
                               const VerdictRule& rule, const HazardSettings& hazard) {
  ReplayOutcome o;
  ThresholdSearch search(s);
  std::vector<std::vector<MemberResult>> kept;
  std::vector<double> thetas;
  for (int step = 0; step < 1000 && !search.done(); ++step) {
    const std::vector<double> next = search.next();
    if (next.empty()) break;
    for (double theta : next) {
      std::vector<MemberResult> ms = members_at(pool, theta, members, base);
      if (ms.empty()) {
        o.state = "missing", o.missing_theta = theta;
        return o;
      }
      count(o, ms);
      o.levels.push_back(theta);
      search.report(theta, summarise_level(ms, rule).mobile);
      kept.push_back(std::move(ms));
      thetas.push_back(theta);
    }
  }
  o.state = to_string(search.state());
  o.theta_c = search.theta_c(), o.theta_lo = search.theta_lo(), o.theta_hi = search.theta_hi();
  std::vector<HazardLevel> hl;
  for (std::size_t i = 0; i < kept.size(); ++i) hl.push_back({thetas[i], &kept[i]});
  const double cap = pool_cap(pool)(o.theta_c);
  const ThresholdHazard h = threshold_hazard(hl, o.theta_c, cap, NAN, hazard);
  o.hazard_state = h.state();
  o.hazard_theta = h.at_cap.theta, o.sigma = h.at_cap.se, o.time = cap;
  return o;
}

ReplayOutcome replay_hazard(const ReplayPool& pool, HazardSearchSettings s, std::uint64_t base,
                            const VerdictRule& rule) {
  ReplayOutcome o;
  s.candidates.clear();
  for (const auto& [theta, level] : pool.levels) s.candidates.push_back(theta);
  HazardSearch search(s, pool_cap(pool));
  for (int step = 0; step < 1000 && !search.done(); ++step) {
    const std::vector<double> next = search.next();
    if (next.empty()) break;
    for (double theta : next) {
      const std::vector<MemberResult> ms = members_at(pool, theta, s.members, base);
      if (ms.empty()) {
        o.state = "missing", o.missing_theta = theta;
        return o;
      }
      count(o, ms);
      o.levels.push_back(theta);
      search.report(theta, summarise_level(ms, rule).mobile, arrest_observations(theta, ms));
    }
  }
  o.state = to_string(search.end());
  o.theta_c = search.theta_c(), o.theta_lo = search.theta_lo(), o.theta_hi = search.theta_hi();
  o.hazard_state = search.usable() ? (search.fit().rejected ? "rejected" : "fitted") : search.fit().why;
  o.hazard_theta = search.usable() ? search.theta_c() : NAN;
  o.sigma = search.theta_c_err(), o.time = search.time();
  return o;
}

}  // namespace sedonset
