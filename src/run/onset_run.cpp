// An onset run (MODEL.md §6, S-M): prepare a static bed by cessation at Θ_prep (new seeds
// until one stops), or read one (onset.bed); then ramp Θ at fixed Re* (protocol/onset.hpp).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "core/state_hash.hpp"
#include "io/bed_file.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"
#include "io/run_output.hpp"
#include "protocol/blowup.hpp"
#include "run/resume.hpp"
#include "run/run.hpp"

namespace sedonset {

namespace {

/// The engine as the ramp's Bed: Θ changes the fluid coefficients at fixed Re* (MODEL.md §4:
/// "recomputed at each Θ level, holding Re* constant"), and with them v0 and v_thresh.
template <int D>
class EngineBed {
 public:
  EngineBed(Engine<D>& e, const RunPlan& plan, std::function<void(double theta, double t)> on_level,
            std::function<void()> on_frame = {})
      : e_(e), plan_(plan), on_level_(std::move(on_level)), on_frame_(std::move(on_frame)) {
    if (on_frame_ && plan.cessation.frame_interval > 0.0)
      frame_every_ = std::max(1L, std::lround(plan.cessation.frame_interval / plan.engine.dt));
  }

  void set_theta(double theta) {
    const FluidCoefficients c = coefficients(theta);
    e_.set_fluid_coefficients(c.B1, c.B2, c.v0, shear_velocity(theta, plan_.fluid_inputs.density_ratio));
    v_thresh_ = plan_.onset.v_thresh * c.v0;
    if (on_level_) on_level_(theta, e_.time());
  }

  /// A ramp resumed at level θ: the engine's coefficients came back with its state.
  void restore_theta(double theta) {
    v_thresh_ = plan_.onset.v_thresh * coefficients(theta).v0;
    if (on_level_) on_level_(theta, e_.time());
  }

  OnsetCheck advance(double duration) {
    const long steps = std::max(1L, std::lround(duration / plan_.engine.dt));
    OnsetCheck c;
    for (long k = 0; k < steps; ++k) {
      e_.step();
      if (frame_every_ && e_.steps() % frame_every_ == 0) on_frame_();
      if (e_.max_overlap() > plan_.cessation.max_overlap) {
        c.ok = false;
        c.message = blowup_message(e_, plan_.cessation.max_overlap, 0.1, "lower onset.theta_max");
        break;
      }
    }
    const Sample s = measure(e_, v_thresh_);
    c.t = e_.time();
    c.q_star = s.q_star;
    c.a_max = s.a_max;
    c.v_max = s.v_max;
    c.v_thresh = v_thresh_;
    c.mobile = s.mobile;
    if (c.ok && !(std::isfinite(s.kinetic_energy) && std::isfinite(s.a_max))) {
      c.ok = false;
      c.message = fmt::format("numerical blow-up at t = {:.6g}: non-finite velocity or force", e_.time());
    }
    return c;
  }

  double time() const { return e_.time(); }

 private:
  FluidCoefficients coefficients(double theta) const {
    FluidInputs fi = plan_.fluid_inputs;
    fi.theta = theta;
    return derive_coefficients(fi);
  }

  Engine<D>& e_;
  const RunPlan& plan_;
  std::function<void(double, double)> on_level_;
  std::function<void()> on_frame_;  ///< output.trajectory_interval: a frame of the ramp
  long frame_every_ = 0;
  double v_thresh_ = 0.0;
};

std::string ramp_csv(const OnsetResult& r) {
  std::string out = "t,theta,level,phase,q_star,a_max,v_max,mobile\n";
  for (const RampRow& h : r.history)
    out += fmt::format("{:.10g},{:.10g},{},{},{:.10g},{:.10g},{:.10g},{}\n", h.t, h.theta, h.level,
                       h.hold ? "hold" : "dwell", h.q_star, h.a_max, h.v_max, h.mobile);
  return out;
}

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

/// What an onset checkpoint holds besides the engine and the ramp: how the bed came to be.
template <class A>
void transfer_outcome(A& a, OnsetOutcome& oo, long& steps0, double& wall_before) {
  a.field("onset_run.bed_from_file", oo.bed_from_file);
  a.field("onset_run.prep_runs", oo.prep_runs);
  a.field("onset_run.prep_seed", oo.prep_seed);
  a.field("onset_run.prep_t_stop", oo.prep_t_stop);
  a.field("onset_run.note", oo.note);
  a.field("onset_run.steps0", steps0);
  a.field("onset_run.wall_seconds", wall_before);
}

template <int D>
RunOutcome onset_dim(const RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  namespace fs = std::filesystem;
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const fs::path dir = opt.out_dir;
  fs::create_directories(dir);
  const fs::path checkpoint_file = dir / kCheckpointFile;
  CheckpointHead head{"onset", resolved_toml(plan, false)};

  RunOutcome out;
  OnsetOutcome oo;
  std::optional<Engine<D>> engine;
  RampState saved_ramp;
  long steps0 = 0;           // engine steps when the ramp began
  double wall_before = 0.0;  // wall seconds of the sessions before a resume
  auto wall = [&] { return wall_before + std::chrono::duration<double>(clock::now() - start).count(); };
  auto finish = [&](int code) {
    oo.wall_seconds = wall();
    out.onset = oo;
    out.exit_code = code;
    return out;
  };
  const bool frames = plan.cessation.frame_interval > 0.0;
  std::optional<StreamingFile> trajectory;  // the ramp's frames (output.trajectory_interval)

  // 0. A checkpoint of this run: continue its preparation or its ramp, whichever it was in.
  enum Phase : int { kPrep = 0, kRamp = 1 };
  int phase = kPrep, attempt = 0;
  auto prep_plan = [&](int k) {
    RunPlan prep = plan;
    prep.seed = plan.seed + 1000003ULL * static_cast<std::uint64_t>(k);
    return prep;
  };
  std::optional<CessationRun<D>> prep_run;
  CessationHooks prep_hooks;
  prep_hooks.interrupt = opt.interrupt;
  prep_hooks.cancel = opt.cancel;
  prep_hooks.stop_at = opt.stop_at;
  prep_hooks.checkpoint_interval = plan.checkpoint_interval;
  prep_hooks.checkpoint_wall = plan.checkpoint_wall;
  prep_hooks.on_checkpoint = [&] {
    double wall_now = wall();
    int ph = kPrep;
    StateWriter w;
    CheckpointHead h = head;
    h.transfer(w);
    transfer_outcome(w, oo, steps0, wall_now);
    w.field("onset_run.phase", ph);
    w.field("onset_run.prep_attempt", attempt);
    engine->save(w);
    prep_run->save(w);
    write_checkpoint(checkpoint_file, w);
  };
  const bool resumed = resume_from(opt, checkpoint_file, head, log, [&](StateReader& r, const CheckpointHead& saved) {
    transfer_outcome(r, oo, steps0, wall_before);
    r.field("onset_run.phase", phase);
    r.field("onset_run.prep_attempt", attempt);
    if ((phase != kPrep && phase != kRamp) || attempt < 0 || attempt >= plan.onset.prep_attempts)
      r.invalid("an onset phase out of range");
    engine.emplace(build_engine<D>(phase == kPrep ? prep_plan(attempt) : plan, opt.threads));
    engine->load(r);
    if (phase == kPrep) {
      prep_run.emplace(*engine, plan.cessation, prep_hooks);
      prep_run->load(r);
    } else {
      saved_ramp.transfer(r);
      if (frames) trajectory = continue_file(dir / "trajectory.xyz", saved.trajectory_bytes);
    }
    if (opt.progress)
      log << fmt::format("  resuming the {} at t = {:.6g}\n", phase == kPrep ? "preparation" : "ramp", engine->time());
  });
  if (!resumed) remove_checkpoint(checkpoint_file);
  const bool resumed_ramp = resumed && phase == kRamp;
  write_file_atomic(dir / "config.toml", head.config);

  // 1. The static bed.
  if (resumed_ramp) {
    // the bed, its ramp so far and their files came back with the checkpoint
  } else if (!plan.bed_file.empty()) {
    Box<D> box;
    box.length[0] = plan.lx;
    if constexpr (D == 3) box.length[1] = plan.ly;
    EngineParams params = plan.engine;
    params.threads = opt.threads;
    if (is_bed_state(plan.bed_file)) {
      // The whole state of the prepared bed: the ramp is the one it would have had.
      engine.emplace(build_engine<D>(plan, opt.threads));
      read_bed_state(plan.bed_file, *engine);
    } else {
      engine.emplace(read_bed_xyz<D>(plan.bed_file, plan), box, params);
      if (plan.engine.friction == Friction::kCundallStrack)
        oo.note =
            "the bed was read from extended XYZ: its tangential springs start unloaded (onset.bed = DIR/bed.ckpt "
            "keeps them)";
    }
    oo.bed_from_file = true;
  } else {
    // New seeds until a bed stops; a resumed preparation continues its own attempt.
    for (int k = attempt; k < plan.onset.prep_attempts; ++k) {
      attempt = k;
      if (!prep_run) {  // else: the attempt a checkpoint was taken in
        engine.emplace(build_engine<D>(prep_plan(k), opt.threads));
        prep_run.emplace(*engine, plan.cessation, prep_hooks);
      }
      if (opt.progress)
        log << fmt::format("\r  preparing a bed at Θ = {:g} (seed {}) ...   ", plan.onset.theta_prep, prep_plan(k).seed)
            << std::flush;
      out.result = prep_run->run();
      prep_run.reset();
      oo.prep_runs = k + 1;
      if (out.result.status == RunStatus::kInterrupted) {
        oo.ramp.status = OnsetStatus::kInterrupted;
        oo.ramp.message = out.result.message + fmt::format(
                                                   "; {} holds a checkpoint: the same command with --resume "
                                                   "continues the preparation",
                                                   checkpoint_file.string());
        return finish(130);
      }
      if (out.result.status == RunStatus::kStopped) {
        oo.prep_seed = prep_plan(k).seed;
        oo.prep_t_stop = out.result.t_stop;
        break;
      }
    }
    if (oo.prep_t_stop < 0) {
      oo.ramp.status = OnsetStatus::kFailed;
      oo.ramp.message = fmt::format(
          "no static bed: {} preparation runs at onset.theta_prep = {:g} were still moving at t = {:g} (run.t_max, "
          "run.t_max_advective) "
          "(raise run.t_max or onset.prep_attempts, or lower onset.theta_prep)",
          oo.prep_runs, plan.onset.theta_prep, plan.cessation.t_max);
    }
  }
  if (oo.ramp.status != OnsetStatus::kFailed) {
    if (!resumed_ramp) {
      write_file_atomic(dir / "bed.xyz", xyz_frame(*engine));
      write_bed_state(dir / "bed.ckpt", *engine);
      steps0 = engine->steps();
    }
    // 2. The ramp.
    std::function<void(double, double)> on_level;
    if (opt.progress)
      on_level = [&](double theta, double t) {
        log << fmt::format("\r  ramp: Θ = {:.4g} at t = {:.1f} (static so far; top {:g})   ", theta, t,
                           plan.onset.theta_max)
            << std::flush;
      };
    std::function<void()> on_frame;
    if (frames) {
      on_frame = [&] { trajectory->stream() << xyz_frame(*engine); };
      if (!resumed_ramp) {
        trajectory.emplace(dir / "trajectory.xyz");
        on_frame();
      }
    }
    EngineBed<D> bed(*engine, plan, on_level, on_frame);
    RampHooks hooks;
    hooks.interrupt = opt.interrupt;
    hooks.stop_at = opt.stop_at;
    const long checkpoint_every =
        plan.checkpoint_interval > 0.0 ? std::max(1L, std::lround(plan.checkpoint_interval / plan.engine.dt)) : 0;
    long next_checkpoint = engine->steps() + checkpoint_every;
    double wall_checkpoint = wall();
    hooks.due = [&] {
      return (checkpoint_every && engine->steps() >= next_checkpoint) ||
             (plan.checkpoint_wall > 0.0 && wall() - wall_checkpoint >= plan.checkpoint_wall);
    };
    hooks.on_checkpoint = [&](const RampState& st) {
      CheckpointHead h = head;
      h.trajectory_bytes = trajectory ? trajectory->offset() : 0;
      double wall_now = wall();
      int ph = kRamp;
      StateWriter w;
      h.transfer(w);
      transfer_outcome(w, oo, steps0, wall_now);
      w.field("onset_run.phase", ph);
      w.field("onset_run.prep_attempt", attempt);
      engine->save(w);
      const_cast<RampState&>(st).transfer(w);  // the writer only reads what it is given
      write_checkpoint(checkpoint_file, w);
      next_checkpoint = engine->steps() + checkpoint_every;
      wall_checkpoint = wall_now;
    };
    oo.ramp = run_ramp(bed, plan.onset, hooks, resumed_ramp ? &saved_ramp : nullptr);
    if (trajectory) {
      // The last frame is the final state (frames fall on whole multiples of the interval).
      const long frame_every = std::max(1L, std::lround(plan.cessation.frame_interval / plan.engine.dt));
      if (engine->steps() != steps0 && engine->steps() % frame_every != 0) on_frame();
      trajectory->commit();
    }
    oo.steps = engine->steps() - steps0;
    if (opt.progress) log << "\n";
    write_file_atomic(dir / "ramp.csv", ramp_csv(oo.ramp));
    write_file_atomic(dir / "final.xyz", xyz_frame(*engine));
    oo.state_hash = hex64(state_hash(engine->grains()));
    if (oo.ramp.status == OnsetStatus::kInterrupted)
      oo.ramp.message += fmt::format("; {} holds a checkpoint: the same command with --resume continues the ramp",
                                     checkpoint_file.string());
  }
  const OnsetResult& r = oo.ramp;
  oo.wall_seconds = wall();

  nlohmann::ordered_json j;
  j["protocol"] = "onset";
  j["status"] = to_string(r.status);
  j["theta_f"] = number_or_null(r.theta_f);
  j["t_m"] = number_or_null(r.t_m);
  j["q_steady"] = number_or_null(r.q_steady);
  j["t_hold_start"] = number_or_null(r.t_hold_start);
  j["t_stop"] = nullptr;  // the record fields every study reads
  j["t_end"] = r.t_end;
  j["q_star"] = std::isfinite(r.q_steady) ? r.q_steady : 0.0;
  j["levels_climbed"] = r.levels.size();
  j["theta_last"] = r.levels.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.levels.back().theta);
  j["bed_from_file"] = oo.bed_from_file;
  if (oo.bed_from_file) j["bed_file"] = plan.bed_file;
  if (!oo.note.empty()) j["note"] = oo.note;
  j["prep_runs"] = oo.prep_runs;
  j["prep_seed"] = oo.prep_seed;
  j["prep_t_stop"] = oo.prep_t_stop >= 0 ? nlohmann::ordered_json(oo.prep_t_stop) : nlohmann::ordered_json(nullptr);
  j["theta_prep"] = plan.onset.theta_prep;
  add_run_fields(j, plan, oo.steps);
  j["message"] = r.message;
  if (!oo.state_hash.empty()) j["state_hash"] = oo.state_hash;
  j["wall_seconds"] = oo.wall_seconds;
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (const RampLevel& l : r.levels)
    levels.push_back({{"theta", l.theta},
                      {"t_start", l.t_start},
                      {"t_end", l.t_end},
                      {"moved", l.moved},
                      {"hold", l.hold},
                      {"failed", l.failed}});
  j["levels"] = std::move(levels);
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
  if (r.status != OnsetStatus::kInterrupted) remove_checkpoint(checkpoint_file);  // complete: nothing to resume

  switch (r.status) {
    case OnsetStatus::kFailed:
      return finish(3);
    case OnsetStatus::kInterrupted:
      return finish(130);
    default:
      return finish(0);
  }
}

}  // namespace

RunOutcome execute_onset(const RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  return plan.dim == 2 ? onset_dim<2>(plan, opt, log) : onset_dim<3>(plan, opt, log);
}

}  // namespace sedonset
