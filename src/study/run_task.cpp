#include "study/run_task.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

namespace sedonset {

namespace {

/// A number that may be null or absent (NaN then).
double optional_number(const nlohmann::json& j, const char* key) {
  auto it = j.find(key);
  return it == j.end() || it->is_null() ? NAN : it->get<double>();
}

RunRecord record_from_summary(std::size_t id, const nlohmann::json& j) {
  RunRecord r;
  r.id = id;
  r.status = j.at("status").get<std::string>();
  r.t_stop = j.at("t_stop").is_null() ? -1.0 : j.at("t_stop").get<double>();
  r.t_end = j.at("t_end").get<double>();
  r.q_star = j.at("q_star").get<double>();
  r.wall_seconds = j.value("wall_seconds", 0.0);
  r.message = j.value("message", std::string());
  r.theta_f = optional_number(j, "theta_f");
  r.t_m = optional_number(j, "t_m");
  return r;
}

}  // namespace

RunRecord perform_run(const RunSpec& spec, const std::atomic<bool>* interrupt, const std::atomic<bool>* cancel) {
  RunRecord r;
  r.id = spec.id;
  try {
    PlanResult pr = plan_from_text(spec.config_text, spec.source, spec.overrides);
    if (!pr.plan) {
      r.status = "error";
      for (const auto& e : pr.errors) r.message += (r.message.empty() ? "" : "; ") + e;
      return r;
    }
    RunOptions opt;
    opt.out_dir = spec.dir;
    opt.interrupt = interrupt;
    opt.cancel = cancel;
    opt.threads = 1;
    opt.resume = RunOptions::Resume::kIfValid;  // a run interrupted earlier continues from its checkpoint
    std::ostringstream log;
    const RunOutcome o = execute_run(*pr.plan, opt, log);
    r.status = to_string(o.result.status);
    r.t_stop = o.result.t_stop;
    r.t_end = o.result.t_end;
    r.q_star = o.result.q_star;
    r.wall_seconds = o.result.wall_seconds;
    r.message = o.result.message;
    if (o.onset) {
      const OnsetResult& ramp = o.onset->ramp;
      r.status = to_string(ramp.status);
      r.theta_f = ramp.theta_f;
      r.t_m = ramp.t_m;
      r.t_stop = -1.0;
      r.t_end = ramp.t_end;
      r.q_star = std::isfinite(ramp.q_steady) ? ramp.q_steady : 0.0;
      r.wall_seconds = o.onset->wall_seconds;
      r.message = ramp.message;
    }
  } catch (const std::exception& e) {
    r.status = "error";
    r.message = e.what();
  }
  return r;
}

std::optional<RunRecord> reuse_run(const RunSpec& spec) {
  namespace fs = std::filesystem;
  const fs::path dir(spec.dir);
  if (!fs::is_regular_file(dir / "summary.json") || !fs::is_regular_file(dir / "config.toml")) return std::nullopt;
  try {
    PlanResult pr = plan_from_text(spec.config_text, spec.source, spec.overrides);
    if (!pr.plan || read_file(dir / "config.toml") != resolved_toml(*pr.plan, false)) return std::nullopt;
    RunRecord r = record_from_summary(spec.id, nlohmann::json::parse(read_file(dir / "summary.json")));
    if (!finished(r)) return std::nullopt;
    r.reused = true;
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or from another version: run it again
  }
}

std::string to_json(const RunSpec& s) {
  return nlohmann::json{
      {"id", s.id}, {"config_text", s.config_text}, {"source", s.source}, {"overrides", s.overrides}, {"dir", s.dir}}
      .dump();
}

RunSpec spec_from_json(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  RunSpec s;
  s.id = j.at("id").get<std::size_t>();
  s.config_text = j.at("config_text").get<std::string>();
  s.source = j.at("source").get<std::string>();
  s.overrides = j.at("overrides").get<std::vector<std::string>>();
  s.dir = j.at("dir").get<std::string>();
  return s;
}

std::string to_json(const RunRecord& r) {
  return nlohmann::json{{"id", r.id},
                        {"status", r.status},
                        {"t_stop", r.t_stop},
                        {"t_end", r.t_end},
                        {"q_star", r.q_star},
                        {"wall_seconds", r.wall_seconds},
                        {"theta_f", std::isfinite(r.theta_f) ? nlohmann::json(r.theta_f) : nlohmann::json(nullptr)},
                        {"t_m", std::isfinite(r.t_m) ? nlohmann::json(r.t_m) : nlohmann::json(nullptr)},
                        {"reused", r.reused},
                        {"message", r.message}}
      .dump();
}

RunRecord record_from_json(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  RunRecord r;
  r.id = j.at("id").get<std::size_t>();
  r.status = j.at("status").get<std::string>();
  r.t_stop = j.at("t_stop").get<double>();
  r.t_end = j.at("t_end").get<double>();
  r.q_star = j.at("q_star").get<double>();
  r.wall_seconds = j.at("wall_seconds").get<double>();
  r.theta_f = optional_number(j, "theta_f");
  r.t_m = optional_number(j, "t_m");
  r.reused = j.at("reused").get<bool>();
  r.message = j.at("message").get<std::string>();
  return r;
}

}  // namespace sedonset
