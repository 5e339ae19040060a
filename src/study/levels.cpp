#include "study/levels.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace sedonset {

void mean_sem(const std::vector<double>& v, double& mean, double& sem) {
  if (v.empty()) return;
  double s = 0;
  for (double x : v) s += x;
  mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return;
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  sem = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
}

LevelSummary summarise_level(const std::vector<MemberResult>& members, const VerdictRule& rule) {
  LevelSummary s;
  std::vector<double> ts, q;
  for (const MemberResult& m : members) {
    s.re_star = m.key.re_star;
    s.theta = m.key.theta;
    ++s.members;
    if (m.record.status == "moving") ++s.moving, q.push_back(m.record.q_star), s.time_observed += m.record.t_end;
    if (m.record.status == "stopped") ++s.stopped, ts.push_back(m.record.t_stop), s.time_observed += m.record.t_stop;
    if (m.record.status == "failed") ++s.failed;
  }
  const int in_motion = s.moving + (rule.blowup_mobile ? s.failed : 0);
  const int voters = in_motion + s.stopped;
  s.decided = voters > 0;
  s.fraction_moving = s.decided ? static_cast<double>(in_motion) / voters : NAN;
  // in_motion ≥ f·voters, with a margin far below one member for the rounding of f·voters.
  s.mobile = s.decided && static_cast<double>(in_motion) >= rule.mobile_fraction * voters - 1e-9;
  mean_sem(ts, s.mean_t_stop, s.sem_t_stop);
  mean_sem(q, s.mean_q, s.sem_q);
  if (s.time_observed > 0.0) {
    s.arrest_rate = s.stopped / s.time_observed;
    // −ln(0.32) = 1.14: no arrest in E is 32 % likely at λ = 1.14/E.
    s.arrest_rate_err = s.stopped > 0 ? s.arrest_rate / std::sqrt(s.stopped) : 1.14 / s.time_observed;
  }
  return s;
}

int deciding_prefix(const std::vector<MemberResult>& members, int size, const VerdictRule& rule) {
  // Outcome by member index: +1 moving (or blown up, counted as moving), 0 stopped, −1 not
  // voting (blown up, rule "error"), −2 not in yet.
  std::vector<int> outcome(static_cast<std::size_t>(size), -2);
  for (const MemberResult& m : members) {
    if (m.key.member < 0 || m.key.member >= size) continue;
    const std::string& s = m.record.status;
    outcome[static_cast<std::size_t>(m.key.member)] = s == "moving" || (s == "failed" && rule.blowup_mobile) ? 1
                                                      : s == "stopped"                                       ? 0
                                                                                                             : -1;
  }
  const double f = rule.mobile_fraction;
  int moving = 0, voters = 0;
  for (int j = 1; j <= size; ++j) {
    const int o = outcome[static_cast<std::size_t>(j - 1)];
    if (o == -2) return 0;  // the prefix has a gap: wait for it
    if (o >= 0) ++voters, moving += o;
    if (j == size) return size;
    // The margin of summarise_level's test, moving ≥ f · voters − 1e-9, at its worst and
    // best over the other size − j members.
    const double margin = moving - f * voters, rest = size - j;
    const bool surely_mobile = margin - f * rest >= -1e-9;
    const bool surely_static = margin + std::max(1.0 - f, 0.0) * rest < -1e-9;
    if (voters > 0 && (surely_mobile || surely_static)) return j;
  }
  return size;
}

std::string verdict_text(const VerdictRule& rule) {
  return fmt::format("Θ is mobile if at least {:g} of the members {} still move at the end of their run",
                     rule.mobile_fraction,
                     rule.blowup_mobile ? "(a member that blew up counting as moving)" : "that did not blow up");
}

std::string level_csv_header() {
  return "re_star,theta,members,moving,stopped,failed,fraction_moving,mobile,mean_t_stop,sem_t_stop,mean_q_moving,"
         "sem_q_moving,time_observed,arrest_rate,arrest_rate_err\n";
}

std::string level_csv_row(const LevelSummary& s) {
  return fmt::format("{:.10g},{:.10g},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.re_star, s.theta, s.members,
                     s.moving, s.stopped, s.failed, csv_number(s.fraction_moving), s.mobile ? "true" : "false",
                     csv_number(s.mean_t_stop), csv_number(s.sem_t_stop), csv_number(s.mean_q), csv_number(s.sem_q),
                     csv_number(s.time_observed), csv_number(s.arrest_rate), csv_number(s.arrest_rate_err));
}

}  // namespace sedonset
