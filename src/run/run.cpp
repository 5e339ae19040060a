#include "run/run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "core/state_hash.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"
#include "io/run_output.hpp"
#include "run/resume.hpp"

namespace sedonset {

namespace {

template <int D>
RunOutcome run_dim(const RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  namespace fs = std::filesystem;
  const fs::path dir = opt.out_dir;
  fs::create_directories(dir);
  const fs::path checkpoint_file = dir / kCheckpointFile;
  CheckpointHead head{"cessation", resolved_toml(plan, false)};

  std::optional<Engine<D>> engine;
  std::optional<CessationRun<D>> run;
  std::optional<StreamingFile> ts, trajectory;  // trajectory: output.trajectory_interval > 0
  const bool frames = plan.cessation.frame_interval > 0.0;
  CessationHooks hooks;
  hooks.interrupt = opt.interrupt;
  hooks.cancel = opt.cancel;
  hooks.stop_at = opt.stop_at;
  if (frames) hooks.on_frame = [&] { trajectory->stream() << xyz_frame(*engine); };
  hooks.on_sample = [&](const Sample& s) {
    ts->stream() << fmt::format("{:.10g},{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", s.t, s.q_star, s.mobile,
                                s.kinetic_energy, s.a_max, s.v_max, s.z_top, s.z_max_mobile);
  };
  if (opt.progress) {
    double last_print = -1.0;
    hooks.on_check = [&, last_print](const Sample& s, double wall) mutable {
      if (last_print >= 0.0 && wall - last_print < 0.5) return;  // at most two lines a second
      last_print = wall;
      const double frac = s.t / plan.cessation.t_max;
      const double eta = frac > 0 ? wall * (1.0 - frac) / frac : NAN;
      log << fmt::format("\r  t = {:.1f}/{:.0f} ({:3.0f}%)  q* = {:.4g}  mobile = {}/{}  ETA {}   ", s.t,
                         plan.cessation.t_max, 100.0 * frac, s.q_star, s.mobile, plan.n, format_duration(eta))
          << std::flush;
    };
  }
  hooks.checkpoint_interval = plan.checkpoint_interval;
  hooks.checkpoint_wall = plan.checkpoint_wall;
  hooks.on_checkpoint = [&] {
    head.timeseries_bytes = ts->offset();
    head.trajectory_bytes = trajectory ? trajectory->offset() : 0;
    StateWriter w;
    head.transfer(w);
    engine->save(w);
    run->save(w);
    write_checkpoint(checkpoint_file, w);
  };

  // Resume: the checkpoint's head, then the engine and the loop, then the files cut back
  // to what the checkpoint had seen. Anything wrong is an error (--resume) or a fresh start.
  const bool resumed = resume_from(opt, checkpoint_file, head, log, [&](StateReader& r, const CheckpointHead& saved) {
    engine.emplace(build_engine<D>(plan, opt.threads));
    run.emplace(*engine, plan.cessation, hooks);
    engine->load(r);
    run->load(r);
    ts = continue_file(dir / "timeseries.csv", saved.timeseries_bytes);
    if (frames) trajectory = continue_file(dir / "trajectory.xyz", saved.trajectory_bytes);
    if (opt.progress) log << fmt::format("  resuming at t = {:.6g}\n", engine->time());
  });
  if (!resumed) {
    remove_checkpoint(checkpoint_file);  // a stale checkpoint must never be resumed later
    engine.emplace(build_engine<D>(plan, opt.threads));
    run.emplace(*engine, plan.cessation, hooks);
    ts.emplace(dir / "timeseries.csv");
    ts->stream() << "t,q_star,mobile,kinetic_energy,a_max,v_max,z_top,z_max_mobile\n";
    if (frames) trajectory.emplace(dir / "trajectory.xyz");
  }
  write_file_atomic(dir / "config.toml", head.config);

  CessationResult r = run->run();
  if (opt.progress) log << "\n";
  ts->commit();
  if (trajectory) trajectory->commit();
  write_file_atomic(dir / "profiles.csv", profiles_csv(r.profiles));
  write_file_atomic(dir / "final.xyz", xyz_frame(*engine));
  if (r.status == RunStatus::kInterrupted)
    r.message += fmt::format("; {} holds a checkpoint: the same command with --resume continues the run",
                             checkpoint_file.string());

  const auto& c = plan.coeffs;
  nlohmann::ordered_json j;
  j["status"] = to_string(r.status);
  j["stopped"] = r.status == RunStatus::kStopped;
  j["t_stop"] = r.t_stop >= 0 ? nlohmann::ordered_json(r.t_stop) : nlohmann::ordered_json(nullptr);
  j["t_end"] = r.t_end;
  j["q_star"] = r.q_star;
  j["mobile"] = r.mobile;
  j["z_max"] = r.z_max;
  j["phi_bulk"] = r.bed.phi_bulk;
  // Hops in the final window (protocol/hops.hpp); the means are null without hops.
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  j["hops"] = r.hops.hops;
  j["hop_rate"] = r.hops.rate;
  j["hop_duration"] = finite(r.hops.mean_duration);
  j["hop_length"] = finite(r.hops.mean_length);
  j["hop_height"] = finite(r.hops.mean_height);
  j["bed_surface"] = r.bed.surface;
  j["theta"] = plan.fluid_inputs.theta;
  add_run_fields(j, plan, r.steps);
  for (const NamedValue& nv : named_values(c)) j[nv.name] = nv.value;
  j["neighbor_builds"] = engine->lists().builds();
  j["message"] = r.message;
  j["state_hash"] = hex64(state_hash(engine->grains()));  // core/state_hash.hpp
  j["wall_seconds"] = r.wall_seconds;
  j["particle_steps_per_second"] =
      r.wall_seconds > 0 ? static_cast<double>(plan.n) * static_cast<double>(r.steps) / r.wall_seconds : 0.0;
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
  if (r.status != RunStatus::kInterrupted) remove_checkpoint(checkpoint_file);  // complete: nothing to resume

  RunOutcome out{std::move(r), std::nullopt, 0};
  if (out.result.status == RunStatus::kFailed) out.exit_code = 3;
  if (out.result.status == RunStatus::kInterrupted) out.exit_code = 130;
  return out;
}

}  // namespace

RunOutcome execute_run(const RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  if (plan.protocol == Protocol::kOnset) return execute_onset(plan, opt, log);
  return plan.dim == 2 ? run_dim<2>(plan, opt, log) : run_dim<3>(plan, opt, log);
}

}  // namespace sedonset
