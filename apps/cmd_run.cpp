// `sedonset run`: one simulation, cessation or an onset ramp, into its folder (run/run.hpp).
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <ostream>

#include "command.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

namespace sedonset {

namespace {

struct RunArgs {
  std::string config;
  std::vector<std::string> set;
  std::string out;
  std::int64_t seed = -1;
  bool quiet = false;
  bool force = false;
  bool resume = false;
  double stop_at = HUGE_VAL;
  int threads = 1;
};

int cmd_run(const RunArgs& a, std::ostream& out, std::ostream& err) {
  std::vector<std::string> overrides = a.set;
  if (a.seed >= 0) overrides.push_back(fmt::format("run.seed={}", a.seed));
  std::string stem;
  const std::optional<RunPlan> plan = load_plan(a.config, overrides, err, &stem);
  if (!plan) return 2;
  const std::filesystem::path dir = a.out.empty() ? std::filesystem::path("runs") / stem : std::filesystem::path(a.out);
  const bool resumable = a.resume && std::filesystem::exists(dir / kCheckpointFile);
  if (std::filesystem::exists(dir / "summary.json") && !a.force && !resumable) {
    err << fmt::format(
        "sedonset: {} already holds a finished run; choose another --out or pass --force to overwrite it\n",
        dir.string());
    return 2;
  }
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = !a.quiet && isatty(STDERR_FILENO);
  opt.interrupt = &g_interrupted;
  opt.threads = a.threads;
  opt.resume = a.resume ? RunOptions::Resume::kRequired : RunOptions::Resume::kNever;
  opt.stop_at = a.stop_at;
  InterruptScope scope;
  RunOutcome o;
  try {
    o = execute_run(*plan, opt, err);
  } catch (const std::exception& e) {
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
  if (o.onset) {
    const OnsetResult& ramp = o.onset->ramp;
    if (!ramp.message.empty()) err << "sedonset: " << ramp.message << "\n";
    if (!a.quiet) {
      out << fmt::format("{}: {}", dir.string(), to_string(ramp.status));
      if (ramp.status == OnsetStatus::kMobilised)
        out << fmt::format(" at Θ_f = {:.5g}, t_m = {}", ramp.theta_f,
                           std::isfinite(ramp.t_m) ? fmt::format("{:.4g}", ramp.t_m) : "–");
      else if (!ramp.levels.empty())
        out << fmt::format(" up to Θ = {:.5g}", ramp.levels.back().theta);
      out << fmt::format(", {} levels, t = {:.6g}, {:.3g} particle-steps/s of ramp\n", ramp.levels.size(), ramp.t_end,
                         o.onset->wall_seconds > 0 ? static_cast<double>(plan->n) *
                                                         static_cast<double>(o.onset->steps) / o.onset->wall_seconds
                                                   : 0.0);
    }
    return o.exit_code;
  }
  const CessationResult& r = o.result;
  if (!r.message.empty()) err << "sedonset: " << r.message << "\n";
  if (!a.quiet) {
    out << fmt::format("{}: {} ", dir.string(), to_string(r.status));
    if (r.status == RunStatus::kStopped)
      out << fmt::format("at t = {:.6g}", r.t_stop);
    else
      out << fmt::format("at t = {:.6g}", r.t_end);
    out << fmt::format(
        ", q* = {:.4g}, phi_bulk = {:.3f}, {:.3g} particle-steps/s\n", r.q_star, r.bed.phi_bulk,
        r.wall_seconds > 0 ? static_cast<double>(plan->n * static_cast<std::size_t>(r.steps)) / r.wall_seconds : 0.0);
  }
  return o.exit_code;
}

}  // namespace

Command run_command() {
  auto ra = std::make_shared<RunArgs>();
  return {"run", "run one simulation: cessation (mobile → static), or an onset ramp with run.protocol = \"onset\"",
          [ra](CLI::App& c) {
            c.add_option("config", ra->config, "TOML file or preset name (e.g. S-1-quick)")->required();
            c.add_option("--set", ra->set, "override a key: section.key=value (repeatable)")
                ->allow_extra_args(false);  // one key=value per --set, so the config may follow
            c.add_option("--out", ra->out, "output folder (default runs/NAME)");
            c.add_option("--seed", ra->seed, "random seed (overrides run.seed)")->check(CLI::NonNegativeNumber);
            c.add_flag("--quiet", ra->quiet, "no progress line and no summary line");
            c.add_flag("--force", ra->force, "overwrite a finished run in --out");
            c.add_flag("--resume", ra->resume,
                       "continue from --out's checkpoint.ckpt (starts afresh when there is none)");
            c.add_option("--stop-at", ra->stop_at,
                         "stop at this simulated time (t0) as on SIGTERM, writing a checkpoint for --resume")
                ->check(CLI::NonNegativeNumber);
            c.add_option("--threads", ra->threads, "OpenMP threads for this run (same results for any number)")
                ->check(CLI::Range(1, 1024));
          },
          [ra](std::ostream& out, std::ostream& err) { return cmd_run(*ra, out, err); }};
}

}  // namespace sedonset
