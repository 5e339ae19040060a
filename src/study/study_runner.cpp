#include "study/study_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "io/files.hpp"
#include "io/run_output.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

namespace sedonset {

namespace {
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

StudyRunner::StudyRunner(Executor& executor, const StudyInput& input, std::atomic<bool>* interrupt, std::ostream& log)
    : executor_(executor), input_(input), interrupt_(interrupt), log_(log), started_(now_seconds()) {}

std::filesystem::path StudyRunner::run_dir(const MemberKey& k) const {
  std::filesystem::path base = input_.out / "runs";
  if (k.group < labels_.size()) base /= labels_[k.group];
  base /= fmt::format("re_{:.6g}", k.re_star);
  if (!onset_) base /= fmt::format("theta_{:.7g}", k.theta);
  return base / fmt::format("m{:02}", k.member);
}

void StudyRunner::submit(const MemberKey& key) {
  RunSpec spec;
  spec.id = next_id_++;
  spec.config_text = input_.config_text;
  spec.source = input_.source;
  spec.overrides = input_.overrides;
  if (key.group < group_overrides_.size())
    spec.overrides.insert(spec.overrides.end(), group_overrides_[key.group].begin(), group_overrides_[key.group].end());
  // {:.17g}: the run sees exactly the Θ and Re* the study chose.
  spec.overrides.push_back(fmt::format("fluid.re_star={:.17g}", key.re_star));
  if (onset_) {
    spec.overrides.push_back("run.protocol=\"onset\"");
    if (!key.bed.empty()) spec.overrides.push_back(fmt::format("onset.bed={}", nlohmann::json(key.bed).dump()));
  } else {
    spec.overrides.push_back(fmt::format("fluid.theta={:.17g}", key.theta));
  }
  spec.overrides.push_back(fmt::format("run.seed={}", key.seed));
  spec.dir = run_dir(key).string();
  keys_[spec.id] = key;
  if (std::optional<RunRecord> r = reuse_run(spec)) {
    ready_.push_back(std::move(*r));
    return;
  }
  executor_.submit(std::move(spec));
}

void StudyRunner::withdraw_level(std::size_t group, std::size_t sequence) {
  std::vector<std::size_t> ids;
  for (const auto& [id, k] : keys_)
    if (k.group == group && k.sequence == sequence) ids.push_back(id);
  for (std::size_t id : executor_.withdraw(ids)) keys_.erase(id);
  // The rest have started: stopped at their next check, they come back interrupted (not
  // a result, dropped by wait()) with a checkpoint, or finished if they beat the request.
  ids.clear();
  for (const auto& [id, k] : keys_)
    if (k.group == group && k.sequence == sequence) ids.push_back(id);
  executor_.cancel(ids);
}

void StudyRunner::forget(const MemberKey& key) {
  const std::tuple<std::size_t, std::size_t, int> k{key.group, key.sequence, key.member};
  done_.erase(k);
  unwritten_.erase(std::remove(unwritten_.begin(), unwritten_.end(), k), unwritten_.end());
}

std::vector<MemberResult> StudyRunner::wait() {
  std::vector<RunRecord> got;
  got.swap(ready_);
  while (got.empty() && executor_.in_flight() > 0) {
    got = executor_.collect(0.25);
    if (input_.progress) draw_progress();
  }
  std::vector<MemberResult> out;
  for (RunRecord& r : got) {
    auto it = keys_.find(r.id);
    if (it == keys_.end()) continue;
    MemberResult m{it->second, std::move(r)};
    keys_.erase(it);
    if (!finished(m.record)) {
      if (m.record.status == "error") {
        interrupt_->store(true);  // a run that cannot run stops the study; the caller reports it
        out.push_back(std::move(m));
      }
      continue;  // interrupted: not a result; resumed next time
    }
    if (m.record.reused) {
      ++reused_;
    } else {
      ++fresh_;
      fresh_wall_ += m.record.wall_seconds;
      if (input_.stop_after >= 0 && static_cast<long>(fresh_) >= input_.stop_after) interrupt_->store(true);
    }
    done_[{m.key.group, m.key.sequence, m.key.member}] = m;
    unwritten_.push_back({m.key.group, m.key.sequence, m.key.member});
    out.push_back(std::move(m));
  }
  if (input_.progress) draw_progress();
  return out;
}

void StudyRunner::note(const std::string& line) {
  if (input_.quiet) return;
  if (drawn_) log_ << "\r\033[K";
  log_ << line << "\n";
  drawn_ = false;
  if (input_.progress) draw_progress();
}

void StudyRunner::draw_progress() {
  const std::size_t done = done_.size(), running = executor_.in_flight();
  const std::size_t left = remaining_ ? remaining_() : 0;
  const std::size_t total = done + running + left;
  const double frac = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
  // ETA from this session's own runs: mean wall time of a new run, over the slots.
  const double per_run = fresh_ > 0 ? fresh_wall_ / static_cast<double>(fresh_) : NAN;
  const double eta = per_run * static_cast<double>(running + left) / std::max(1, executor_.slots());
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(std::lround(frac * kWidth));
  log_ << fmt::format("\r\033[K[{}{}] {}/~{} runs ({} reused) · {} running · {} elapsed · ETA {}",
                      std::string(static_cast<std::size_t>(filled), '#'),
                      std::string(static_cast<std::size_t>(kWidth - filled), '.'), done, total, reused_, running,
                      format_duration(now_seconds() - started_), format_duration(eta))
       << std::flush;
  drawn_ = true;
}

void StudyRunner::finish_progress() {
  if (drawn_) log_ << "\n";
  drawn_ = false;
}

std::vector<MemberResult> StudyRunner::results() const {
  std::vector<MemberResult> out;
  for (const auto& [k, m] : done_) out.push_back(m);
  return out;
}

std::string StudyRunner::runs_header() const {
  return group_header() + (onset_ ? "re_star,member,seed,status,theta_f,t_m,t_end,wall_seconds,dir\n"
                                  : "re_star,theta,member,seed,status,stopped,t_stop,t_end,q_star,wall_seconds,dir\n");
}

std::string StudyRunner::runs_row(const MemberResult& m) const {
  const RunRecord& r = m.record;
  const std::string dir = std::filesystem::relative(run_dir(m.key), input_.out).string();
  if (onset_)
    return group_cells(m.key.group) + fmt::format("{:.10g},{},{},{},{},{},{:.10g},{:.3f},{}\n", m.key.re_star,
                                                  m.key.member, m.key.seed, r.status, csv_number(r.theta_f),
                                                  csv_number(r.t_m), r.t_end, r.wall_seconds, dir);
  const std::string t_stop = r.t_stop >= 0 ? fmt::format("{:.10g}", r.t_stop) : "";
  return group_cells(m.key.group) + fmt::format("{:.10g},{:.10g},{},{},{},{},{},{:.10g},{:.10g},{:.3f},{}\n",
                                                m.key.re_star, m.key.theta, m.key.member, m.key.seed, r.status,
                                                r.status == "stopped" ? "true" : "false", t_stop, r.t_end, r.q_star,
                                                r.wall_seconds, dir);
}

void StudyRunner::append_runs_csv() {
  if (!runs_csv_started_) {
    write_runs_csv();
    return;
  }
  if (unwritten_.empty()) return;
  std::string rows;
  for (const auto& k : unwritten_) rows += runs_row(done_.at(k));
  unwritten_.clear();
  // One write of whole lines: a study killed mid-write leaves at most a partial last line,
  // and the sorted rewrite at the end (or on resume) replaces the file.
  std::ofstream f(input_.out / "runs.csv", std::ios::app | std::ios::binary);
  f << rows;
  f.flush();
  if (!f) throw std::runtime_error("cannot append to " + (input_.out / "runs.csv").string());
  runs_csv_bytes_ += rows.size();
}

void StudyRunner::write_runs_csv() {
  std::string csv = runs_header();
  for (const auto& [k, m] : done_) csv += runs_row(m);
  write_file_atomic(input_.out / "runs.csv", csv);
  runs_csv_bytes_ += csv.size();
  runs_csv_started_ = true;
  unwritten_.clear();
}

std::string StudyRunner::group_header() const {
  if (labels_.empty()) return "";
  std::string h = "group,";
  for (const std::string& c : columns_) h += c + ",";
  return h;
}

std::string StudyRunner::group_cells(std::size_t g) const {
  if (labels_.empty()) return "";
  std::string row = labels_[g] + ",";
  if (g < column_values_.size())
    for (const std::string& v : column_values_[g]) row += v + ",";
  return row;
}

void write_study_header(const StudyInput& in, const nlohmann::ordered_json& settings) {
  std::filesystem::create_directories(in.out);
  PlanResult pr = plan_from_text(in.config_text, in.source, in.overrides);
  if (pr.plan) write_file_atomic(in.out / "config.toml", resolved_toml(*pr.plan, true));
  write_file_atomic(in.out / "study.json", settings.dump(2) + "\n");
}

void drain(StudyRunner& runner) {
  while (runner.in_flight() > 0) runner.wait();
}

std::string error_of(const std::vector<MemberResult>& got) {
  for (const MemberResult& m : got)
    if (m.record.status == "error")
      return m.key.theta > 0 ? fmt::format("run at Re* = {:g}, Θ = {:g}, seed {} could not run: {}", m.key.re_star,
                                           m.key.theta, m.key.seed, m.record.message)
                             : fmt::format("onset run at Re* = {:g}, seed {} could not run: {}", m.key.re_star,
                                           m.key.seed, m.record.message);
  return "";
}

int interrupted_exit(StudyRunner& runner, const StudyInput& in, std::ostream& log) {
  drain(runner);
  runner.write_runs_csv();
  runner.finish_progress();
  log << fmt::format(
      "sedonset: interrupted; {} finished runs are kept in {}, and the runs that were under way keep checkpoints. "
      "Run the same command again to resume.\n",
      runner.results().size(), in.out.string());
  return 130;
}

int error_exit(StudyRunner& runner, const std::string& message, std::ostream& log) {
  drain(runner);
  runner.write_runs_csv();
  runner.finish_progress();
  log << "sedonset: " << message << "\n";
  return 2;
}

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }

}  // namespace sedonset
